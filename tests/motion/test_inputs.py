"""Grasp inputs (plan results, grasps.json, lists) and the one-line errors of bad input."""

from __future__ import annotations

import numpy as np
import pytest

from reachgrasp.errors import FileFormatError, InputError, ReachgraspError
from reachgrasp.grasping.results import Grasp, PlanResult
from reachgrasp.motion import (
    GraspRecord,
    MotionConfig,
    grasp_targets,
    motion_scene,
    plan_attempts,
)
from reachgrasp.robots.kinematics import forward_kinematics
from reachgrasp.workspace.prepare import prepare
from reachgrasp.workspace.results import ScenePlanResult
from reachgrasp.workspace.scene import load_scene
from reachgrasp.workspace.verify import GraspCheck


def _file(prepared, grasps, **over) -> dict:
    d = {"robot": "fetch", "scene": prepared.scene.name, "hand": prepared.scene.hand,
         "joint_names": prepared.robot.model.joint_names, "grasps": grasps}
    d.update(over)
    return d


def _entry(t: GraspRecord) -> dict:
    return {"pose_world": t.pose_world.tolist(), "pregrasp_dofs": t.pregrasp_dofs.tolist(),
            "q": None}


def test_grasps_json_plans_in_order(prepared, ms, good):
    res = plan_attempts(prepared, _file(prepared, [_entry(good)]), scene=ms)
    assert res.attempts == 1 and res.first_valid == 0
    F = forward_kinematics(prepared.robot.model, res.plan.path[-1])
    np.testing.assert_allclose(F[:3, 3], (good.pose_world @ prepared.hand_to_link)[:3, 3],
                               atol=1e-3)


def test_plan_result_input_uses_truth_q_and_pregrasp_dofs(prepared, good):
    model = prepared.robot.model
    q = np.linspace(0.1, 0.2, model.dof)
    g = Grasp(pose_object=np.eye(4), pose_world=good.pose_world, pregrasp_dofs=np.array([0.03]),
              dofs=np.array([0.02]), joints=np.zeros(2), energy=-1.0, epsilon=0.1, volume=0.01,
              contacts=[])
    plan = PlanResult([g, g], "fetch_gripper", {}, 0, 10, 10, 0, 10, 0.1, 0.1, 1,
                      "reachability", {}, np.zeros(1), np.zeros(1))
    checks = [GraspCheck(np.eye(4), 1.0, True, q), GraspCheck(np.eye(4), -1.0, False, None)]
    res = ScenePlanResult(plan, checks, scene=prepared.scene.name, robot=prepared.robot.name,
                          reachability_link=model.tip, joint_names=model.joint_names,
                          object_pose_robot=np.eye(4), selection="energy", embedded=True,
                          arm_rule=True, verify_seconds=0.0, embed_seconds=0.0)
    t = grasp_targets(res, prepared)
    assert [x.index for x in t] == [0, 1]
    np.testing.assert_array_equal(t[0].q, q)
    assert t[1].q is None and t[0].pregrasp_dofs.tolist() == [0.03]
    assert grasp_targets([g], prepared)[0].q is None  # planner grasps without the truth


@pytest.mark.parametrize("grasps, error, match", [
    ([{"q": None}], InputError, "grasp 0 has no pose"),
    ([{"pose_world": [[1, 0], [0, 1]]}], InputError, "must be a 4x4 matrix"),
    ([{"pose_world": (2 * np.eye(4)).tolist()}], InputError, "bottom row must be 0 0 0 1"),
    ([{"pose_world": np.eye(4).tolist(), "q": [0.0, 1.0]}], InputError, "q needs 8"),
    ([{"pose_world": np.eye(4).tolist(), "joint_names": ["a"]}], FileFormatError,
     "joint_names"),
    ([3], InputError, "grasp 0 is a int"),
    ([{"pose_world": np.eye(4).tolist(), "pregrasp_dofs": [0.1, 0.2]}], InputError,
     "pregrasp_dofs needs 1 values"),
])
def test_bad_grasps_are_one_line_errors(prepared, grasps, error, match):
    with pytest.raises(error, match=match) as e:
        grasp_targets(_file(prepared, grasps), prepared)
    assert "\n" not in str(e.value)


@pytest.mark.parametrize("field, value", [("robot", "staubli_barrett"),
                                          ("scene", "fetch/crowded"), ("hand", "barrett")])
def test_grasps_from_another_robot_or_scene_are_refused(prepared, good, field, value):
    with pytest.raises(FileFormatError, match=f"planned for {field} '{value}'"):
        plan_attempts(prepared, _file(prepared, [_entry(good)], **{field: value}))


def test_grasps_file_without_a_list(prepared):
    with pytest.raises(FileFormatError, match="no 'grasps' list"):
        grasp_targets({"robot": "fetch"}, prepared)
    with pytest.raises(InputError, match="cannot read grasps"):
        grasp_targets(3.0, prepared)


def test_start_configuration_checks(prepared):
    model = prepared.robot.model
    with pytest.raises(InputError, match="needs 8 finite joint values"):
        motion_scene(prepared, start=np.zeros(3))
    with pytest.raises(InputError, match="outside the joint limits"):
        motion_scene(prepared, start=model.upper + 1.0)
    with pytest.raises(InputError, match="time_limit must be positive"):
        MotionConfig(time_limit=0)
    with pytest.raises(ReachgraspError, match="approach_openings"):
        MotionConfig(approach_openings=(1.5,))


def test_scene_where_the_ready_pose_collides(tmp_path, coarse_reach, fetch):
    import yaml

    from reachgrasp.robots.kinematics import forward_kinematics as fk

    q = fetch.ready_configuration()
    p = fk(fetch.model, q, link="gripper_link")[:3, 3]
    d = {"name": "test/blocked", "robot": "fetch", "reachability": str(coarse_reach),
         "object": {"spec": "cylinder:0.0375:0.25", "xyz": [0.65, 0.1, 0.6]},
         "obstacles": [{"type": "box", "name": "blocker", "size": [0.1, 0.1, 0.1],
                        "xyz": p.tolist()}]}
    f = tmp_path / "blocked.yaml"
    f.write_text(yaml.safe_dump(d))
    ps = prepare(load_scene(str(f)), arm_rule=False)
    with pytest.raises(InputError, match=r"ready start configuration of 'fetch' is in "
                       r"collision in scene 'test/blocked': .*fixture:blocker") as e:
        motion_scene(ps)
    assert "\n" not in str(e.value)
