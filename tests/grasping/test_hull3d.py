"""Origin-to-boundary distance of a 3-D hull: expanding search vs the full hull vs qhull."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from reachgrasp.grasping.hull3d import hull_epsilon_3d, hull_epsilon_3d_full, origin_in_hull
from reachgrasp.grasping.quality import contact_wrenches, friction_edges, hull_epsilon_volume


def cone_forces(rng, n, mu, spread):
    """Scaled friction-cone edges of ``n`` contacts: coplanar octagons, as the potential
    energy builds them (normals within ``spread`` of random directions)."""
    nrm = rng.normal(size=(n, 3)) + spread * rng.normal(size=3)
    nrm /= np.linalg.norm(nrm, axis=1, keepdims=True)
    scale = rng.uniform(0.2, 2.0, size=n)
    return (friction_edges(nrm, mu) * scale[:, None, None]).reshape(-1, 3)


@settings(max_examples=80, deadline=None)
@given(seed=st.integers(0, 10**6), n=st.integers(2, 19), mu=st.floats(0.05, 1.5),
       spread=st.floats(0, 3))
def test_cone_point_sets_match_qhull(seed, n, mu, spread):
    F = cone_forces(np.random.default_rng(seed), n, mu, spread)
    ref = hull_epsilon_volume(F, check_rank=False).epsilon
    assert hull_epsilon_3d(F) == pytest.approx(ref, rel=1e-7, abs=1e-9)


@settings(max_examples=60, deadline=None)
@given(seed=st.integers(0, 10**6), n=st.integers(4, 150), offset=st.floats(0, 2))
def test_expanding_search_equals_full_hull(seed, n, offset):
    rng = np.random.default_rng(seed)
    P = rng.normal(size=(n, 3)) + offset * rng.normal(size=3)
    assert hull_epsilon_3d(P) == pytest.approx(hull_epsilon_3d_full(P), rel=1e-9, abs=1e-12)


def test_origin_outside_or_on_the_boundary_is_not_closure():
    cube = np.array([[x, y, z] for x in (0, 1) for y in (0, 1) for z in (0, 1)], float)
    assert hull_epsilon_3d(cube) == -1.0  # origin is a vertex
    assert hull_epsilon_3d(cube + 0.5) == -1.0  # origin outside
    assert hull_epsilon_3d(cube - 0.5) == pytest.approx(0.5)
    assert hull_epsilon_3d(cube[:3]) == -1.0  # too few points


def test_scaling_the_points_scales_epsilon():
    F = cone_forces(np.random.default_rng(3), 6, 0.5, 0.0)
    e = hull_epsilon_3d(F)
    assert e > 0
    assert hull_epsilon_3d(3.0 * F) == pytest.approx(3.0 * e, rel=1e-9)


@settings(max_examples=80, deadline=None)
@given(seed=st.integers(0, 10**6), n=st.integers(7, 120), offset=st.floats(0, 3))
def test_origin_in_hull_agrees_with_qhull_in_6d(seed, n, offset):
    rng = np.random.default_rng(seed)
    P = rng.normal(size=(n, 6)) + offset * rng.normal(size=6)
    inside = hull_epsilon_volume(P, check_rank=False).epsilon > 0
    assert origin_in_hull(P) == inside


@settings(max_examples=60, deadline=None)
@given(seed=st.integers(0, 10**6), n=st.integers(2, 8), mu=st.floats(0.1, 1.0))
def test_origin_in_hull_never_rejects_a_force_closure_grasp(seed, n, mu):
    """Contact wrenches (coplanar cone edges, rank-deficient sets included): a False answer
    always means the 6-D hull excludes the origin."""
    rng = np.random.default_rng(seed)
    pts = rng.normal(size=(n, 3))
    pts /= np.linalg.norm(pts, axis=1, keepdims=True)
    pts *= 0.05
    W = contact_wrenches(pts, -pts / 0.05, mu, np.zeros(3), 0.05)
    if not origin_in_hull(np.ascontiguousarray(W)):
        assert hull_epsilon_volume(W).epsilon < 0
