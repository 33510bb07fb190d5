"""Covering spheres contain their primitive."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from reachgrasp.geometry.covering import covering_spheres
from reachgrasp.geometry.kernels import BOX, CAPSULE, CYLINDER


def _inside_points(kind, prm, rng, n=4000):
    u = rng.uniform(-1, 1, (n, 3))
    if kind == BOX:
        return u * prm
    r, hl = prm[0], prm[1]
    ang = u[:, 0] * np.pi
    rad = r * np.sqrt(np.abs(u[:, 1]))
    pts = np.stack([rad * np.cos(ang), rad * np.sin(ang), u[:, 2] * hl], axis=1)
    if kind == CAPSULE:
        pts[:, 2] *= (hl + r) / hl
        zc = np.clip(pts[:, 2], -hl, hl)
        keep = np.hypot(np.hypot(pts[:, 0], pts[:, 1]), pts[:, 2] - zc) <= r
        pts = pts[keep]
    return pts


@settings(max_examples=60, deadline=None)
@given(st.sampled_from([BOX, CYLINDER, CAPSULE]),
       st.tuples(*[st.floats(0.005, 0.5)] * 3), st.integers(0, 1000))
def test_covering_spheres_contain_the_shape(kind, dims, seed):
    prm = np.array(dims)
    c, r = covering_spheres(kind, prm)
    pts = _inside_points(kind, prm, np.random.default_rng(seed))
    d = np.linalg.norm(pts[:, None, :] - c[None], axis=2) - r[None]
    assert np.all(d.min(axis=1) <= 1e-9)
    assert len(c) <= 64
