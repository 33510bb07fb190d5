"""Incremental SDF: after random changes it equals a full recompute cell for cell."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from reachgrasp.reachability.grid import GridSpec
from reachgrasp.reachability.sdf import compute_sdf
from reachgrasp.reachability.sdf_update import IncrementalSdf

# 14 x 12 x 10 positions x 2 x 4 x 4 orientations
SPEC = GridSpec(0.0, 1.4, 0.1, 0.0, 1.2, 0.1, 0.0, 1.0, 0.1,
                -np.pi, np.pi, np.pi, -np.pi, np.pi, np.pi / 2, -np.pi, np.pi, np.pi / 2)


def _blob_map(rng) -> np.ndarray:
    """A random reachable region: a union of balls in position, thinned by orientation."""
    ax = SPEC.axes()
    X, Y, Z = np.meshgrid(*ax[:3], indexing="ij")
    reach = np.zeros(SPEC.shape[:3], bool)
    for _ in range(4):
        c = rng.uniform([0.2, 0.2, 0.2], [1.2, 1.0, 0.8])
        reach |= (X - c[0]) ** 2 + (Y - c[1]) ** 2 + (Z - c[2]) ** 2 < rng.uniform(0.04, 0.12)
    rot = rng.random(SPEC.shape[3:]) < 0.8
    return reach[..., None, None, None] & rot


def _flip_boxes(rng, reach, n):
    new = reach.copy()
    for _ in range(n):  # an obstacle added or removed: a small box of positions changes
        lo = rng.integers(0, [12, 10, 8])
        hi = lo + rng.integers(1, 4, size=3)
        sl = new[lo[0]:hi[0], lo[1]:hi[1], lo[2]:hi[2]]
        sl[...] = rng.random() < 0.5 if rng.random() < 0.5 else ~sl
    return new


@settings(max_examples=20, deadline=None)
@given(seed=st.integers(0, 10_000), steps=st.integers(1, 4),
       ratio=st.sampled_from([1.0, 2.0, 0.7]))
def test_updates_equal_a_full_recompute(seed, steps, ratio):
    rng = np.random.default_rng(seed)
    reach = _blob_map(rng)
    inc = IncrementalSdf(reach, SPEC, ratio=ratio)
    full, info = compute_sdf(reach, SPEC, ratio=ratio)
    assert np.array_equal(inc.sdf, full)
    assert {k: v for k, v in inc.info.items() if k != "seconds"} == \
        {k: v for k, v in info.items() if k != "seconds"}
    for _ in range(steps):
        reach = _flip_boxes(rng, reach, int(rng.integers(1, 3)))
        inc.update(reach)
        assert np.array_equal(inc.sdf, compute_sdf(reach, SPEC, ratio=ratio)[0])


def test_a_local_change_reruns_only_its_columns():
    rng = np.random.default_rng(3)
    reach = _blob_map(rng)
    inc = IncrementalSdf(reach, SPEC)
    before = inc.copy()
    new = reach.copy()
    new[6:8, 5:7, 4:6] = ~new[6:8, 5:7, 4:6]
    up = inc.update(new)
    assert (up.columns_recomputed, up.columns) == (4, 14 * 12)
    assert np.array_equal(inc.sdf, compute_sdf(new, SPEC)[0])
    assert np.array_equal(before.sdf, compute_sdf(reach, SPEC)[0])  # the copy is independent
    assert inc.update(new.copy()).columns_recomputed == 0


def test_degenerate_maps_match_compute_sdf():
    for reach in (np.zeros(SPEC.shape, bool), np.ones(SPEC.shape, bool)):
        inc = IncrementalSdf(~reach, SPEC)
        inc.update(reach)
        assert np.array_equal(inc.sdf, compute_sdf(reach, SPEC)[0])
