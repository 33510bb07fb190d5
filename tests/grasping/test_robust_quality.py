"""Robust grasp quality: noise-free equals epsilon, margins of a parallel gripper, seeding, the
soft-finger wrench space."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from reachgrasp.errors import InputError
from reachgrasp.grasping.autograsp import autograsp
from reachgrasp.grasping.hands import load_hand
from reachgrasp.grasping.objects import load_object
from reachgrasp.grasping.planner import plan_grasps
from reachgrasp.grasping.quality import (
    contact_wrenches,
    epsilon_6d,
    soft_finger_wrenches,
    wrench_epsilon,
)
from reachgrasp.grasping.robust_quality import (
    RobustConfig,
    opening_fraction,
    robust_qualities,
    robust_quality,
    start_penetration,
)
from reachgrasp.grasping.world import CollisionWorld

NOISELESS = RobustConfig(samples=3, sigma_position_m=0.0, sigma_rotation_rad=0.0,
                         friction=None, friction_sigma=0.0, contact="point")


@pytest.fixture(scope="module")
def fetch():
    return load_hand("fetch_gripper")


def _centred(width: float) -> tuple:
    """A box ``width`` (m) across the Fetch gripper's jaws (y), the hand open, its pad centre
    at the box centre: the same grasp at any width."""
    return load_object(f"box:0.04:{width}:0.12"), np.eye(4), np.array([0.05])


@pytest.mark.parametrize("hand,obj,rel", [("barrett", "ycb:006_mustard_bottle", 1e-12),
                                          ("fetch_gripper", "cylinder:0.0375:0.25", 1e-4)])
def test_noise_free_robust_quality_is_the_plain_epsilon(hand, obj, rel):
    """No pose or friction noise, the contacts' own friction, point contacts: every sample
    is the grasp closed again where it was planned, and the expected epsilon is the
    planner's epsilon (GraspIt's closing, so the closing starts from the pre-grasp DOFs).
    The Fetch gripper closes again from its re-centred pose, where its jaws stop within the
    closing's bisection of where they stopped before: the same epsilon to 1e-4."""
    res = plan_grasps(hand, obj, steps=1500, seed=1, restarts=0)
    fc = [g for g in res.grasps if g.force_closure][:4]
    assert fc
    h, o = load_hand(hand), load_object(obj)
    rq = robust_qualities(h, o, [g.pose_object for g in fc], [g.pregrasp_dofs for g in fc],
                          NOISELESS)
    for g, r in zip(fc, rq, strict=True):
        assert r.expected_epsilon == pytest.approx(g.epsilon, rel=rel, abs=1e-12)
        assert r.nominal_epsilon == r.expected_epsilon
        assert r.force_closure_probability == 1.0


def test_noise_free_friction_samples_equal_epsilon_at_that_friction(fetch):
    obj, T, d = _centred(0.05)
    world = CollisionWorld(obj, [])
    ag = autograsp(fetch, world, T, d, max_points_per_link=2)
    eps = epsilon_6d(np.array([c.point for c in ag.contacts]),
                     np.array([c.normal for c in ag.contacts]), 0.5, obj.center_of_mass,
                     obj.max_radius, volume=False).epsilon
    assert eps > 0
    cfg = dataclasses.replace(NOISELESS, friction=0.5)
    assert robust_quality(fetch, obj, T, d, cfg).expected_epsilon == pytest.approx(eps)


def test_a_grasp_at_the_width_limit_ranks_below_the_same_grasp_at_mid_width(fetch):
    cfg = RobustConfig(samples=12, seed=3)
    mid_obj, T, d = _centred(0.05)     # each finger travels half its range
    wide_obj, _, _ = _centred(0.096)   # 96% open: 2 mm per side to the open limit
    mid = robust_quality(fetch, mid_obj, T, d, cfg)
    wide = robust_quality(fetch, wide_obj, T, d, cfg)
    assert mid.opening == pytest.approx(0.5, abs=0.03)
    assert wide.opening > 0.94
    assert mid.margin == 1.0 and wide.margin < 0.5
    assert mid.force_closure_probability > 0.5
    assert wide.score < mid.score
    assert wide.score < 0.5 * mid.score


def test_opening_fraction_runs_from_closed_to_open(fetch):
    assert opening_fraction(fetch, np.array([0.0])) == 0.0
    assert opening_fraction(fetch, np.array([0.05])) == 1.0
    assert opening_fraction(load_hand("barrett"), np.zeros(4)) is None


def test_a_start_inside_the_object_is_penalised(fetch):
    obj, T, d = _centred(0.05)
    inside = T.copy()
    inside[0, 3] += 0.015  # the palm's front face (x = -0.032) 3 mm into the box
    pen = start_penetration(fetch, obj, inside, fetch.joint_values(d))
    assert pen == pytest.approx(0.003, abs=0.001)
    assert start_penetration(fetch, obj, T, fetch.joint_values(d)) < 1e-3
    cfg = RobustConfig(samples=2, seed=0)
    assert robust_quality(fetch, obj, inside, d, cfg).margin < 0.9
    deep = T.copy()
    deep[0, 3] += 0.022  # 10 mm in
    assert robust_quality(fetch, obj, deep, d, cfg).score == 0.0


def test_seeded_runs_are_deterministic_and_the_seed_matters(fetch):
    obj, T, d = _centred(0.07)
    poses = [T, T @ np.array([[1, 0, 0, 0.004], [0, 1, 0, 0.002], [0, 0, 1, 0.01],
                              [0, 0, 0, 1.0]])]
    a = robust_qualities(fetch, obj, poses, [d, d], RobustConfig(samples=8, seed=5))
    b = robust_qualities(fetch, obj, poses, [d, d], RobustConfig(samples=8, seed=5,
                                                                 threads=1))
    c = robust_qualities(fetch, obj, poses, [d, d], RobustConfig(samples=8, seed=6))
    assert a == b
    assert [r.expected_epsilon for r in a] != [r.expected_epsilon for r in c]


@settings(max_examples=25, deadline=None)
@given(st.integers(0, 2**31 - 1), st.integers(2, 5), st.floats(0.2, 1.0))
def test_soft_fingers_hold_at_least_what_point_contacts_hold(seed, n, mu):
    """Torsion edges add wrenches to the hull: epsilon never falls; with a zero patch they
    lie inside the cones' hull and epsilon stays as it is."""
    rng = np.random.default_rng(seed)
    p = rng.normal(size=(n, 3))
    p /= np.linalg.norm(p, axis=1, keepdims=True)
    normals = -p + 0.3 * rng.normal(size=(n, 3))  # roughly into the object
    com, rho = np.zeros(3), 1.0
    point = wrench_epsilon(contact_wrenches(p, normals, mu, com, rho), volume=False).epsilon
    soft = wrench_epsilon(soft_finger_wrenches(p, normals, mu, com, rho, 0.02),
                          volume=False).epsilon
    zero = wrench_epsilon(soft_finger_wrenches(p, normals, mu, com, rho, 0.0),
                          volume=False).epsilon
    if point > 0:
        assert soft >= point - 1e-9
    assert zero == pytest.approx(point, abs=1e-9)


def test_two_opposed_points_need_the_soft_patch_for_closure():
    """Two antipodal point contacts cannot resist torsion about the line between them; a
    soft-finger patch can."""
    p = np.array([[0.0, -0.03, 0.0], [0.0, 0.03, 0.0]])
    n = np.array([[0.0, 1.0, 0.0], [0.0, -1.0, 0.0]])
    assert wrench_epsilon(contact_wrenches(p, n, 0.5, np.zeros(3), 0.05),
                          volume=False).epsilon < 0
    assert wrench_epsilon(soft_finger_wrenches(p, n, 0.5, np.zeros(3), 0.05, 0.01),
                          volume=False).epsilon > 0


@pytest.mark.parametrize("bad", [{"samples": 0}, {"samples": 1.5}, {"sigma_position_m": -1},
                                 {"friction": 0.0}, {"contact": "sticky"},
                                 {"opening_margin": 0.6}, {"sigma_rotation_rad": float("nan")},
                                 {"penetration_scale_m": 0.0}, {"samples": 10_001},
                                 {"seed": -1}, {"n_edges": 2}])
def test_bad_settings_are_refused(bad):
    with pytest.raises(InputError):
        RobustConfig(**bad)


def test_poses_and_dofs_must_pair(fetch):
    obj, T, d = _centred(0.05)
    with pytest.raises(InputError, match="DOF"):
        robust_qualities(fetch, obj, [T, T], [d])
    assert robust_qualities(fetch, obj, [], []) == []
