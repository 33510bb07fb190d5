"""Ferrari-Canny epsilon: hand-computed cases and invariants."""

import numpy as np
import pytest
from hypothesis import example, given, settings
from hypothesis import strategies as st

from reachgrasp.grasping.quality import (
    epsilon_3d_forces,
    epsilon_6d,
    friction_edges,
    hull_epsilon_3d,
    hull_epsilon_volume,
    tangent_basis,
)
from reachgrasp.transforms import axis_angle_to_matrix


def antipodal(mu):
    pts = np.array([[0.05, 0, 0], [-0.05, 0, 0]])
    nrm = -pts / 0.05
    return pts, nrm


def test_antipodal_3d_force_epsilon_matches_hand_computation():
    # two opposite octagonal cones: lateral facets at the octagon apothem mu cos(22.5 deg),
    # end facets at distance 1
    for mu in (0.3, 0.5, 1.5):
        _, nrm = antipodal(mu)
        F = friction_edges(nrm, mu).reshape(-1, 3)
        assert epsilon_3d_forces(F) == pytest.approx(min(1.0, mu * np.cos(np.pi / 8)), rel=1e-6)


def test_antipodal_6d_is_not_force_closure():
    # point contacts cannot resist torque about the line joining them
    pts, nrm = antipodal(0.5)
    q = epsilon_6d(pts, nrm, 0.5, np.zeros(3), 0.05)
    assert q.epsilon == -1.0 and not q.force_closure


def test_single_contact_never_force_closure():
    for mu in (0.0, 0.5, 5.0):
        q = epsilon_6d(np.array([[0.05, 0, 0]]), np.array([[-1.0, 0, 0]]), mu, np.zeros(3), 0.05)
        assert q.epsilon == -1.0


def three_at_120(r=0.05):
    ang = np.deg2rad([0, 120, 240])
    pts = r * np.stack([np.cos(ang), np.sin(ang), np.zeros(3)], axis=1)
    return pts, -pts / r


def test_three_contacts_at_120_degrees_force_closure_and_frictionless_fails():
    pts, nrm = three_at_120()
    assert epsilon_6d(pts, nrm, 0.5, np.zeros(3), 0.05).epsilon > 0
    assert epsilon_6d(pts, nrm, 0.0, np.zeros(3), 0.05).epsilon == -1.0


def test_epsilon_grows_with_friction():
    pts, nrm = three_at_120()
    eps = [epsilon_6d(pts, nrm, mu, np.zeros(3), 0.05).epsilon for mu in (0.2, 0.4, 0.6, 1.0)]
    assert all(b > a for a, b in zip(eps, eps[1:], strict=False))
    vols = [epsilon_6d(pts, nrm, mu, np.zeros(3), 0.05).volume for mu in (0.2, 0.4, 0.6, 1.0)]
    assert all(b > a for a, b in zip(vols, vols[1:], strict=False))


unit = st.tuples(*[st.floats(-1, 1)] * 3).filter(lambda v: np.linalg.norm(v) > 0.1)


@settings(max_examples=25, deadline=None)
@given(axis=unit, angle=st.floats(0, np.pi), shift=st.tuples(*[st.floats(-0.1, 0.1)] * 3),
       mu=st.floats(0.2, 1.0))
@example(axis=(0.0, 1.0, 0.0), angle=0.0005, shift=(0.0, 0.0, 0.0), mu=0.5)  # once rejected
def test_epsilon_invariant_under_rigid_motion_of_the_whole_grasp(axis, angle, shift, mu):
    pts, nrm = three_at_120()
    pts = np.vstack([pts, [[0, 0, 0.05]]])
    nrm = np.vstack([nrm, [[0, 0, -1.0]]])
    com = np.zeros(3)
    tx, ty = tangent_basis(nrm)
    base = epsilon_6d(pts, nrm, mu, com, 0.05, tangents=(tx, ty))
    R = axis_angle_to_matrix(np.array(axis), angle)
    t = np.array(shift)
    moved = epsilon_6d(pts @ R.T + t, nrm @ R.T, mu, com @ R.T + t, 0.05,
                       tangents=(tx @ R.T, ty @ R.T))
    assert moved.epsilon == pytest.approx(base.epsilon, rel=1e-6, abs=1e-9)
    assert moved.volume == pytest.approx(base.volume, rel=1e-6)


@settings(max_examples=60, deadline=None)
@given(seed=st.integers(0, 10**6), n=st.integers(4, 120), offset=st.floats(0, 2))
def test_numba_3d_hull_matches_qhull(seed, n, offset):
    rng = np.random.default_rng(seed)
    P = rng.normal(size=(n, 3)) + offset * rng.normal(size=3)
    ours = hull_epsilon_3d(P)
    ref = hull_epsilon_volume(P, check_rank=False).epsilon
    assert ours == pytest.approx(ref, rel=1e-7, abs=1e-9)


def test_flat_point_sets_are_not_closure():
    P = np.random.default_rng(0).normal(size=(30, 3))
    P[:, 2] = 0
    assert hull_epsilon_3d(P) == -1.0
    assert epsilon_3d_forces(P) == -1.0


@settings(max_examples=40, deadline=None)
@given(seed=st.integers(0, 10**6), n=st.integers(2, 8), mu=st.floats(0.1, 1.0))
def test_projection_shortcut_never_changes_epsilon(seed, n, mu):
    from reachgrasp.grasping.quality import contact_wrenches

    rng = np.random.default_rng(seed)
    pts = rng.normal(size=(n, 3))
    pts /= np.linalg.norm(pts, axis=1, keepdims=True)
    nrm = -pts + 0.3 * rng.normal(size=(n, 3))
    nrm /= np.linalg.norm(nrm, axis=1, keepdims=True)
    fast = epsilon_6d(pts, nrm, mu, np.zeros(3), 1.0)
    full = hull_epsilon_volume(contact_wrenches(pts, nrm, mu, np.zeros(3), 1.0))
    assert fast.epsilon == pytest.approx(full.epsilon, rel=1e-9, abs=1e-12)
