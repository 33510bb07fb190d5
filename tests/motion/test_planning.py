"""Motion planning end to end on a small Fetch scene, checked independently of the planner."""

from __future__ import annotations

import json

import numpy as np
import pytest

from reachgrasp.geometry.shapes import Mesh
from reachgrasp.motion import GraspRecord, MotionConfig, Outcome, motion_scene, plan_attempts
from reachgrasp.motion.context import hand_links
from reachgrasp.motion.planning import plan_grasp
from reachgrasp.motion.rrt import connect, straight
from reachgrasp.robots.kinematics import forward_kinematics
from reachgrasp.transforms import invert, rotation_angle


def _dense(path: np.ndarray, step: float) -> tuple[np.ndarray, np.ndarray]:
    """States at most ``step`` apart along ``path``, and the segment index of each."""
    out, seg = [path[:1]], [np.zeros(1, int)]
    for i in range(len(path) - 1):
        a, b = path[i], path[i + 1]
        n = max(1, int(np.ceil(np.linalg.norm(b - a) / step)))
        out.append(a + (np.arange(1, n + 1) / n)[:, None] * (b - a))
        seg.append(np.full(n, i))
    return np.vstack(out), np.concatenate(seg)


def _hand_clearance(ps, Q: np.ndarray, dofs: np.ndarray) -> np.ndarray:
    """Smallest signed distance (m) from the hand description's surface points at ``dofs``
    to the object, per configuration (FK, hand kinematics and the object SDF directly)."""
    hand = ps.loaded_hand()
    T_root = forward_kinematics(ps.robot.model, Q, link=ps.scene.hand_link)
    inv = invert(ps.scene.object_pose)
    out = []
    for T in T_root:
        poses = hand.link_poses(inv @ T, hand.joint_values(dofs))
        pts = np.vstack([lk.points @ P[:3, :3].T + P[:3, 3]
                         for lk, P in zip(hand.links, poses, strict=True)])
        out.append(float(ps.obj.signed_distance(pts).min()))
    return np.array(out)


@pytest.fixture(scope="module")
def plan(ms, good):
    return plan_grasp(ms, good)


def test_path_is_found_and_valid_by_our_model(prepared, ms, good, plan):
    cfg = ms.config
    assert plan.success and plan.outcome is Outcome.PLANNED and plan.reason == ""
    P = plan.path
    model = prepared.robot.model
    assert P.shape[1] == model.dof and plan.joint_names == model.joint_names
    np.testing.assert_array_equal(P[0], prepared.robot.ready_configuration())
    assert plan.length == pytest.approx(np.linalg.norm(np.diff(P, axis=0), axis=1).sum())
    # every waypoint and every segment at the check resolution: the robot's collision model
    # with all scene shapes (the target object too, for every link but the hand's)
    obj = Mesh.from_trimesh(prepared.obj.mesh, pose=prepared.scene.object_pose, name="object")
    ignore = {frozenset((ln, "fixture:object")) for ln in hand_links(model)}
    col = prepared.robot.collision.with_fixtures(prepared.scene.world_shapes() + [obj],
                                                 ignore=ignore)
    Q, seg = _dense(P, cfg.check_step)
    assert not col.in_collision(Q).any()
    # the hand against the exact object: clear before the approach, untouched on it, a touch
    # of at most end_penetration over its last step
    c = _hand_clearance(prepared, Q, plan.hand_dofs)
    k = plan.approach_index
    assert (c[seg < k] >= cfg.object_clearance - 1e-9).all()
    assert (c[(seg >= k) & (seg < len(P) - 2)] >= -1e-9).all()
    assert (c >= -cfg.end_penetration - 1e-9).all()


def test_path_ends_at_the_grasp_after_a_straight_approach(prepared, ms, good, plan):
    model = prepared.robot.model
    T_grasp = good.pose_world @ prepared.hand_to_link
    F = forward_kinematics(model, plan.path)
    assert np.linalg.norm(F[-1, :3, 3] - T_grasp[:3, 3]) <= 1e-3
    assert rotation_angle(F[-1, :3, :3], T_grasp[:3, :3]) <= 1e-2
    # the pre-grasp: the grasp pulled back 0.10 m along the hand's approach (+x of the gripper)
    a = good.pose_world[:3, :3] @ ms.approach_dir
    k = plan.approach_index
    np.testing.assert_allclose(F[k, :3, 3], T_grasp[:3, 3] - 0.10 * a, atol=1e-3)
    # approach waypoints on the line, at most approach_step apart, orientation held
    line = F[k:, :3, 3] - F[k, :3, 3]
    off = line - (line @ a)[:, None] * a
    assert np.abs(off).max() <= 2e-3
    assert np.diff(line @ a).max() <= ms.config.approach_step + 2e-3
    assert np.diff(line @ a).min() > 0
    assert max(rotation_angle(R, T_grasp[:3, :3]) for R in F[k:, :3, :3]) <= 1e-2
    # continuity: no joint jumps along the approach
    assert np.abs(np.diff(plan.path[k:], axis=0)).max() <= ms.config.max_joint_step


def test_goal_inside_an_obstacle_fails_cleanly(prepared, ms, good):
    box = prepared.scene.obstacles[0]
    bad = GraspRecord(0, box.pose.copy(), None, np.array([0.04]))
    res = plan_attempts(prepared, [bad, GraspRecord(1, good.pose_world, None, good.pregrasp_dofs)],
                        scene=ms)
    first = res.tried[0]
    assert not first.success and first.path.shape == (0, prepared.robot.model.dof)
    assert first.outcome in (Outcome.NO_PREGRASP_IK, Outcome.APPROACH_BLOCKED)
    assert first.reason and "\n" not in first.reason
    # the hand alone already collides there: rejected before any IK
    assert "the hand collides" in first.reason and first.goals == 0
    assert res.attempts == 2 and res.first_valid == 1 and res.plan is res.tried[1]
    d = json.loads(json.dumps(res.to_dict()))
    assert d["attempts"] == 2 and d["first_valid"] == 1
    assert [t["planned"] for t in d["tried"]] == [False, True]
    assert [t["attempt"] for t in d["tried"]] == [1, 2]
    assert len(d["tried"][1]["path"]) == len(res.plan.path)


def test_a_grasp_in_the_hand_of_an_obstacle_is_rejected_by_the_margin(prepared, ms):
    """The gripper palm 5 mm beside the obstacle (inside the model's 1 cm margin)."""
    box = prepared.scene.obstacles[0]
    T = np.eye(4)
    T[:3, 3] = box.pose[:3, 3] + [-0.03 - 0.005 + 0.032, 0, 0]
    p = plan_grasp(ms, GraspRecord(0, T, None, np.array([0.05])))
    assert not p.success and p.outcome in (Outcome.NO_PREGRASP_IK, Outcome.APPROACH_BLOCKED)


def test_same_seed_same_path(prepared, ms, good, plan):
    again = plan_grasp(ms, good)
    np.testing.assert_array_equal(again.path, plan.path)
    # with the gripper fully open the straight transit is blocked: RRT-Connect, seeded
    wide = motion_scene(prepared, MotionConfig(approach_openings=(1.0,)))
    a, b = plan_grasp(wide, good), plan_grasp(wide, good)
    assert a.success and a.approach_index > 1 and a.rrt_seconds > 0
    np.testing.assert_array_equal(a.path, b.path)


def _blocked_goal(ms):
    """A collision-free configuration the start cannot reach in a straight line."""
    rng = np.random.default_rng(0)
    model = ms.model
    Q = model.random_configurations(400, rng)
    free = ms.checkers().free
    for q in Q[free.valid(Q)]:
        if straight(free, ms.start, q[None], ms.config.check_step) < 0:
            return q
    raise AssertionError("no blocked goal found")


def test_rrt_connect_is_seeded(ms):
    q = _blocked_goal(ms)
    free, m, step = ms.checkers().free, ms.model, ms.config.check_step
    runs = {s: connect(free, m.lower, m.upper, ms.start, q[None], step, 5.0, s) for s in
            (3, 3, 4, 5)}
    a = connect(free, m.lower, m.upper, ms.start, q[None], step, 5.0, 3)
    assert a.path is not None and free.path_valid(a.path, step)
    np.testing.assert_array_equal(a.path, runs[3].path)
    assert any(not np.array_equal(a.path, runs[s].path) for s in (4, 5))


class _Slab:
    """A fake checker: joint 1 between 0.4 and 0.6 is invalid for every other value, so no
    path crosses from below to above."""

    def valid_one(self, q):
        return not 0.4 < q[1] < 0.6

    def segment_valid(self, a, b, step):
        return not ((a[1] <= 0.4 and b[1] >= 0.6) or (b[1] <= 0.4 and a[1] >= 0.6)
                    or not (self.valid_one(a) and self.valid_one(b)))


def test_rrt_timeout_is_a_failed_result(ms):
    m = ms.model
    start = np.clip(np.zeros(m.dof), m.lower, m.upper)
    goal = start.copy()
    start[1], goal[1] = 0.2, 0.8
    res = connect(_Slab(), m.lower, m.upper, start, goal[None], 0.05, 0.2, 0)
    assert res.path is None and res.goal_index == -1
    assert 0.19 <= res.solve_seconds <= 1.0


def test_attempt_time_limit_is_a_failed_attempt(prepared, good):
    ms = motion_scene(prepared, MotionConfig(time_limit=1e-4))
    p = plan_grasp(ms, good)
    assert not p.success and p.outcome is Outcome.TIMEOUT and "time limit" in p.reason
    res = plan_attempts(prepared, [good], scene=ms)
    assert res.attempts == 1 and res.first_valid is None and res.plan is None


def test_without_hand_dofs_the_robot_hand_is_checked(prepared, ms, good, make_grasp):
    p = plan_grasp(ms, GraspRecord(0, good.pose_world))
    assert p.success and p.hand_dofs is None
    # with pre-grasp DOF values the first clear opening is the grasp's own (0.04 m)
    assert plan_grasp(ms, make_grasp(dz=0.125)).hand_dofs[0] == pytest.approx(0.04)


def test_openings_are_tried_in_the_configured_order(prepared, make_grasp):
    wide = motion_scene(prepared, MotionConfig(approach_openings=(1.0, 0.0)))
    assert plan_grasp(wide, make_grasp(dz=0.125)).hand_dofs[0] == pytest.approx(0.05)  # open
