"""Origin-to-boundary distance of an n-D hull by nearest-facet expansion, against qhull."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from reachgrasp.grasping.hull_nd import hull_epsilon_nd
from reachgrasp.grasping.quality import contact_wrenches, epsilon_6d, hull_epsilon_volume


def _agree(P):
    """Our answer equals qhull's (both clipped at 0: "not strictly inside" is -1 in both,
    and qhull's joggle may leave 1e-11 where the origin sits on a facet)."""
    got = hull_epsilon_nd(np.ascontiguousarray(P))
    ref = hull_epsilon_volume(P, check_rank=False).epsilon
    assert not np.isnan(got)
    assert max(got, 0.0) == pytest.approx(max(ref, 0.0), rel=1e-9, abs=1e-9)


@settings(max_examples=80, deadline=None)
@given(seed=st.integers(0, 10**6), d=st.integers(2, 6), extra=st.integers(1, 80),
       offset=st.floats(0, 1.5), grid=st.booleans())
def test_random_point_sets_match_qhull(seed, d, extra, offset, grid):
    """Gaussian clouds, shifted so the origin is inside, near the boundary or outside;
    ``grid`` rounds them to a lattice (many coplanar points, the degenerate case)."""
    rng = np.random.default_rng(seed)
    P = rng.normal(size=(d + extra, d)) + offset * rng.normal(size=d)
    if grid:
        P = np.round(2 * P) / 2
    _agree(P)


@settings(max_examples=60, deadline=None)
@given(seed=st.integers(0, 10**6), n=st.integers(2, 12), mu=st.floats(0.2, 1.2))
def test_grasp_wrench_sets_match_qhull(seed, n, mu):
    """Edge wrenches of frictional contacts on a sphere: 8 coplanar points per contact."""
    rng = np.random.default_rng(seed)
    nrm = rng.normal(size=(n, 3))
    nrm /= np.linalg.norm(nrm, axis=1, keepdims=True)
    pts = -0.05 * nrm + rng.normal(0, 0.005, size=(n, 3))
    _agree(contact_wrenches(pts, nrm, mu, np.zeros(3), 0.05))


def test_flat_sets_and_the_origin_on_a_vertex_are_not_closure():
    cube = np.array([[x, y, z, w] for x in (0, 1) for y in (0, 1) for z in (0, 1)
                     for w in (0, 1)], float)
    assert hull_epsilon_nd(cube) == -1.0  # the origin is a vertex
    flat = np.c_[np.random.default_rng(0).normal(size=(30, 5)), np.zeros(30)]
    assert hull_epsilon_nd(flat) == -1.0
    box = np.array([[x, y] for x in (-1, 2) for y in (-3, 1)], float)
    assert hull_epsilon_nd(box) == pytest.approx(1.0)  # nearest edge x = -1


def test_epsilon_without_volume_is_the_hull_epsilon():
    """Four contacts around a sphere's equator and poles: the same epsilon either way; the
    volume is NaN unless asked for."""
    nrm = np.array([[1, 0, 0], [-1, 0, 0], [0, 1, 0], [0, -1, 0], [0, 0, 1.0]])
    pts = -0.05 * nrm
    full = epsilon_6d(pts, nrm, 0.5, np.zeros(3), 0.05)
    fast = epsilon_6d(pts, nrm, 0.5, np.zeros(3), 0.05, volume=False)
    assert full.epsilon > 0 and full.volume > 0
    assert fast.epsilon == pytest.approx(full.epsilon, rel=1e-9) and np.isnan(fast.volume)
