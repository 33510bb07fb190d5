"""Arm-level execution (level b): the robot follows a path to the grasp, closes and lifts."""

from __future__ import annotations

import numpy as np
import pytest
from physics_helpers import CYLINDER, frame

from reachgrasp.errors import ReachgraspError
from reachgrasp.geometry.shapes import Box
from reachgrasp.physics.execute import ArmExecution, time_path
from reachgrasp.robots.ik import IKSettings, IKSolver
from reachgrasp.robots.registry import load_robot
from reachgrasp.transforms import pose_from_xyz_rpy


def grasp_configuration(robot, hand_link, T_hand_world, static):
    """Collision-aware IK of the hand pose (empty scene but the fixtures and ``static``),
    refined to 1e-7 on the simulated model."""
    from reachgrasp.workspace.prepare import hand_to_link

    col = robot.collision.with_fixtures(static) if static else robot.collision
    ik = IKSolver(robot.model, col, IKSettings(workspace_prefilter=False))
    res = ik.solve((T_hand_world @ hand_to_link(robot, hand_link))[None], seed=0)
    assert res.success[0]
    return res.q[0]


@pytest.fixture(scope="module")
def fetch_case(side_grasp):
    """Fetch, a 0.6 m table, the cylinder on it 0.7 m ahead, the side grasp of conftest."""
    robot = load_robot("fetch")
    table = Box(pose=pose_from_xyz_rpy([0.9, 0, 0.3], [0, 0, 0]), size=np.array([0.5, 1, 0.6]),
                name="table")
    T_obj = pose_from_xyz_rpy([0.7, 0.0, 0.6], [0, 0, 0])
    ex = ArmExecution(robot, "fetch_gripper", CYLINDER, T_obj, "gripper_link",
                      list(robot.fixtures) + [table])
    q = grasp_configuration(robot, "gripper_link", T_obj @ side_grasp["pose_object"], [table])
    q = ex.cartesian_path(q, [0, 0, 0], 1)[0][-1]
    return ex, q


def test_fetch_follows_the_path_grasps_and_lifts(fetch_case, side_grasp):
    ex, q = fetch_case
    path = ex.straight_approach(q)  # 10 cm along the approach, ending at the grasp
    r = ex.run(path, side_grasp)
    assert r.level == "arm" and r.success and r.object_drop_m < 0.005
    assert r.object_lift_m == pytest.approx(0.2, abs=0.01)
    assert r.placement_shift_m < 5e-4  # the approach did not push the object
    assert r.hand_position_error_m < 0.003  # the arm got to the grasp
    assert [p.name for p in r.phases] == ["rest", "approach", "settle", "close", "squeeze",
                                          "lift", "hold"]
    assert r.phase("approach").hand_links_in_contact == ()
    assert r.phase("approach").seconds == pytest.approx(r.path_seconds, abs=0.004)


def test_fetch_stopping_5_cm_short_of_the_grasp_fails(fetch_case, side_grasp):
    ex, q = fetch_case
    path = ex.straight_approach(q)[:6]  # ends halfway: 5 cm before the grasp
    r = ex.run(path, side_grasp)
    assert not r.success and r.object_lift_m < 0.05


def test_staubli_barrett_executes_a_wrapping_grasp():
    """Barrett palm 5 mm from the cylinder's side, fingers spread 0 (F3 opposing F1 and F2)."""
    robot = load_robot("staubli_barrett")
    grasp = {"pose_object": frame([0, 0, -1], [0, 1, 0], [-0.0425, 0, 0.12]),
             "dofs": [0, 0, 0, 0]}
    T_obj = pose_from_xyz_rpy([0.5, 0.0, 0.0], [0, 0, 0])
    ex = ArmExecution(robot, "barrett", CYLINDER, T_obj, "bh_palm_face")
    assert ex.supported  # the cell's table holds the object up
    q = grasp_configuration(robot, "bh_palm_face", T_obj @ grasp["pose_object"], [])
    r = ex.run(ex.straight_approach(q), grasp)
    assert r.success and r.object_lift_m == pytest.approx(0.2, abs=0.015)
    assert {"f1_distal", "f2_distal", "f3_distal"} <= set(r.phase("hold").hand_links_in_contact)


def test_time_path_respects_the_speed_limit():
    P = np.array([[0.0, 0.0], [0.5, -0.2], [0.5, -0.2], [0.0, 1.0]])
    t = time_path(P, 0.5, 0.002)
    assert np.allclose(np.diff(t), [1.0, 0.002, 2.4])


@pytest.mark.parametrize("path, needle", [
    ([[0.0] * 7], "configurations of 8"),
    ([], "configurations of 8"),
    ([[float("nan")] * 8], "NaN"),
    ([[5.0] * 8], "outside the joint limits"),
    ("abc", "not a list"),
])
def test_bad_paths_get_one_line_errors(fetch_case, side_grasp, path, needle):
    ex, _ = fetch_case
    with pytest.raises(ReachgraspError) as e:
        ex.run(path, side_grasp)
    assert needle in str(e.value) and "\n" not in str(e.value)


def test_the_hand_can_approach_open_or_at_its_pregrasp_opening():
    from reachgrasp.physics.params import load_params

    robot = load_robot("staubli_barrett")
    T_obj = pose_from_xyz_rpy([0.5, 0.0, 0.0], [0, 0, 0])
    pre = np.array([0.3, 1.0, 1.1, 1.2])
    as_planned = ArmExecution(robot, "barrett", CYLINDER, T_obj, "bh_palm_face")
    opened = ArmExecution(robot, "barrett", CYLINDER, T_obj, "bh_palm_face",
                          params=load_params(arm={"approach_opening": "open"}))
    assert np.array_equal(as_planned._approach_dofs(pre), pre)
    assert np.array_equal(opened._approach_dofs(pre), [0.3, 0.0, 0.0, 0.0])  # spread kept


def test_a_hand_that_approached_open_preshapes_before_closing():
    """Given the opening the path was planned with, the hand holds it along the path, then
    moves to the grasp's pre-grasp DOFs in ``arm.preshape_s`` and closes from there."""
    robot = load_robot("staubli_barrett")
    grasp = {"pose_object": frame([0, 0, -1], [0, 1, 0], [-0.0425, 0, 0.12]),
             "dofs": [0, 0.5, 0.5, 0.5]}
    T_obj = pose_from_xyz_rpy([0.5, 0.0, 0.0], [0, 0, 0])
    ex = ArmExecution(robot, "barrett", CYLINDER, T_obj, "bh_palm_face")
    q = grasp_configuration(robot, "bh_palm_face", T_obj @ grasp["pose_object"], [])
    path = ex.straight_approach(q)
    r = ex.run(path, grasp, approach_dofs=[0, 0, 0, 0])
    names = [p.name for p in r.phases]
    assert names == ["rest", "approach", "settle", "preshape", "close", "squeeze", "lift",
                     "hold"]
    assert r.phase("preshape").seconds == pytest.approx(ex.params.arm.preshape_s, abs=0.004)
    assert r.phase("approach").hand_links_in_contact == ()
    assert r.success
    # approached at the pre-grasp opening itself: nothing to preshape
    same = ex.run(path, grasp, approach_dofs=grasp["dofs"])
    assert "preshape" not in [p.name for p in same.phases]
    with pytest.raises(ReachgraspError, match=r"approach DOFs has shape \(2,\), expected \(4,\)"):
        ex.run(path, grasp, approach_dofs=[0, 0])
    with pytest.raises(ReachgraspError, match="approach DOFs has NaN"):
        ex.run(path, grasp, approach_dofs=[0, float("nan"), 0, 0])
