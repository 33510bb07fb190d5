"""Properties of the compiled checks: the same answers as the collision model and as a
brute-force hand-object distance; segments visit every state at the step."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from reachgrasp.geometry.packing import primitive_distance
from reachgrasp.geometry.shapes import Box
from reachgrasp.motion.goals import pregrasp_pose
from reachgrasp.motion.results import interpolate_path
from reachgrasp.motion.validity import Checker
from reachgrasp.robots.kinematics import frame_poses
from reachgrasp.transforms import invert, pose_from_xyz_rpy


def _near_scene(ms, rng, n):
    """Random configurations, half of them near the ready pose (mostly valid)."""
    m = ms.model
    Q = m.random_configurations(n, rng)
    Q[: n // 2] = np.clip(ms.start + rng.normal(0, 0.6, (n // 2, m.dof)), m.lower, m.upper)
    return Q


@settings(max_examples=25, deadline=None)
@given(st.integers(0, 2**31))
def test_grouped_check_equals_the_collision_model(ms, seed):
    Q = _near_scene(ms, np.random.default_rng(seed), 64)
    robot_only = Checker(ms.collision)
    np.testing.assert_array_equal(robot_only.valid(Q), ~ms.collision.in_collision(Q))


@settings(max_examples=25, deadline=None)
@given(st.integers(0, 2**31), st.floats(-0.01, 0.03))
def test_hand_check_equals_brute_force(prepared, ms, good, seed, clearance):
    rng = np.random.default_rng(seed)
    ch = ms.checkers(good.pregrasp_dofs)
    surf = ch.approach.hand
    # configurations around the grasp, where the hand is near the object
    res = ms.goal_ik.solve((good.pose_world @ prepared.hand_to_link)[None], seed=seed % 1000)
    base = res.q[0] if res.success[0] else ms.start
    m = ms.model
    Q = np.clip(base + rng.normal(0, 0.05, (32, m.dof)), m.lower, m.upper)
    chk = ch.approach.with_hand(surf, clearance)
    F = frame_poses(m, Q)[:, -1]
    inv = invert(prepared.scene.object_pose)
    d = np.array([prepared.obj.signed_distance(surf.points @ (inv @ f)[:3, :3].T
                                               + (inv @ f)[:3, 3]).min() for f in F])
    # and every obstacle (the table and the box here) at least the obstacle clearance away
    assert len(surf.obstacles) >= 2 and surf.obstacle_clearance > 0
    o = np.array([min(primitive_distance(s, surf.points @ f[:3, :3].T + f[:3, 3]).min()
                      for s in surf.obstacles) for f in F])
    want = ~ms.collision.in_collision(Q) & (d >= clearance) & (o >= surf.obstacle_clearance)
    np.testing.assert_array_equal(chk.valid(Q), want)


def test_hand_description_is_checked_against_obstacles(prepared, ms, good):
    """The hand at the grasp's opening must keep the obstacle clearance from an obstacle
    that the robot's own (open) hand links might miss."""
    res = ms.goal_ik.solve((good.pose_world @ prepared.hand_to_link)[None], seed=0)
    assert res.success[0]
    q = res.q[0]
    arrive = ms.checkers(good.pregrasp_dofs).arrive
    surf = arrive.hand
    assert arrive.valid(q)
    F = frame_poses(ms.model, q[None])[0, -1]
    tip = surf.points @ F[:3, :3].T + F[:3, 3]
    p = tip[np.argmax(tip[:, 2])]  # the hand's highest point: nothing else above it
    clear = surf.obstacle_clearance

    def with_box(dz: float) -> bool:
        box = Box(pose_from_xyz_rpy(p + [0, 0, dz + 0.01], [0, 0, 0]), size=[0.02] * 3)
        return bool(arrive.with_hand(replace(surf, obstacles=(box,)), -0.005).valid(q))

    assert not with_box(-0.001)  # the point is inside the box
    assert not with_box(0.6 * clear)  # closer than the clearance
    assert with_box(clear + 0.002)
    assert with_box(1.0)


@settings(max_examples=30, deadline=None)
@given(st.integers(0, 2**31), st.floats(0.01, 0.3))
def test_segment_check_visits_every_state(ms, seed, step):
    rng = np.random.default_rng(seed)
    free = ms.checkers().free
    q0 = ms.start
    q1 = _near_scene(ms, rng, 2)[0]
    n = max(1, int(np.ceil(np.linalg.norm(q1 - q0) / step - 1e-9)))
    states = q0 + (np.arange(1, n + 1) / n)[:, None] * (q1 - q0)
    ok = free.valid(states)
    assert free.segment_valid(q0, q1, step) == bool(ok.all())
    assert free.segment_valid(q0, q1, step, include_end=False) == bool(ok[:-1].all())


@settings(max_examples=50, deadline=None)
@given(st.lists(st.floats(-3, 3), min_size=6, max_size=6), st.floats(0.0, 0.3))
def test_pregrasp_is_the_grasp_moved_back_along_the_approach(v, dist):
    T = pose_from_xyz_rpy(np.array(v[:3]), np.array(v[3:]))
    a = np.array([1.0, 0.0, 0.0])
    P = pregrasp_pose(T, a, dist)
    np.testing.assert_allclose(P[:3, :3], T[:3, :3])
    np.testing.assert_allclose(P[:3, 3], T[:3, 3] - dist * T[:3, 0], atol=1e-12)
    assert abs(np.linalg.norm(P[:3, 3] - T[:3, 3]) - dist) < 1e-12


@settings(max_examples=50, deadline=None)
@given(st.integers(2, 6), st.floats(0.005, 0.5), st.integers(0, 2**31))
def test_interpolated_path_keeps_vertices_and_spacing(m, step, seed):
    P = np.random.default_rng(seed).normal(0, 1, (m, 3))
    D = interpolate_path(P, step)
    assert np.linalg.norm(np.diff(D, axis=0), axis=1).max() <= step + 1e-9
    for p in P:
        assert np.min(np.linalg.norm(D - p, axis=1)) < 1e-12
    np.testing.assert_array_equal(D[0], P[0])
    np.testing.assert_array_equal(D[-1], P[-1])
