"""Reading grasps.json and execution files for the viewer."""

from __future__ import annotations

import numpy as np
import pytest

from reachgrasp.errors import FileFormatError, InputError
from reachgrasp.viewers.records import infer_object_spec, read_execution, read_grasps


def test_scene_grasps_round_trip(make_grasps, write_json):
    data = make_grasps(n=3, reachable=[1, 0, 1])
    gs = read_grasps(write_json("g.json", data))
    assert gs.scene == "fetch/crowded" and gs.robot == "fetch" and gs.hand == "fetch_gripper"
    assert [g.ik_reachable for g in gs.grasps] == [True, False, True]
    assert gs.grasps[1].q is None and gs.grasps[0].q.shape == (8,)
    np.testing.assert_allclose(gs.grasps[2].pose_world, data["grasps"][2]["pose_world"])
    assert gs.grasps[0].joint_names == data["grasps"][0]["joint_names"]


def test_bad_grasp_files(write_json, tmp_path):
    with pytest.raises(InputError, match="not found"):
        read_grasps(tmp_path / "missing.json")
    p = tmp_path / "bad.json"
    p.write_text("{not json")
    with pytest.raises(FileFormatError, match="not valid JSON"):
        read_grasps(p)
    with pytest.raises(FileFormatError, match="no 'grasps' list"):
        read_grasps(write_json("a.json", {"hand": "barrett"}))
    with pytest.raises(FileFormatError, match="4x4"):
        read_grasps({"grasps": [{"pose_world": [[1, 0], [0, 1]]}]})
    with pytest.raises(FileFormatError, match="NaN"):
        read_grasps({"grasps": [{"pose_world": np.eye(4).tolist(), "q": [0.0, float("nan")]}]})
    with pytest.raises(FileFormatError, match="2 joint values for 3 names"):
        read_grasps({"grasps": [{"pose_world": np.eye(4).tolist(), "q": [0, 0],
                                 "joint_names": ["a", "b", "c"]}]})


def test_execution_file_forms(make_grasps, make_execution, write_json):
    data = make_grasps(n=3)
    run = make_execution(data, [None, True])
    ex = read_execution(write_json("run.json", run))
    assert [a.grasp for a in ex.attempts] == [0, 1]
    assert not ex.attempts[0].planned and ex.attempts[0].path is None
    assert ex.attempts[1].lift_success is True and ex.attempts[1].path.shape == (5, 8)
    assert ex.for_grasp(2) is None and ex.first_valid == 0
    nested = read_execution({"grasps": [], "execution": run})  # plan --execute
    assert len(nested.attempts) == 2
    run["tried"][0]["grasp"] = 2  # an entry naming its grasp
    assert read_execution(run).for_grasp(2).attempt == 1
    run["tried"][1]["path"] = [[0.0, 1.0]]
    with pytest.raises(FileFormatError, match="path has 2 joints for 8 names"):
        read_execution(run)
    with pytest.raises(FileFormatError, match="no 'tried' list"):
        read_execution({"attempts": 0})


def test_plan_result_is_read_with_its_truth():
    from reachgrasp.grasping.results import Grasp, PlanResult
    from reachgrasp.workspace.results import ScenePlanResult
    from reachgrasp.workspace.verify import GraspCheck

    g = Grasp(np.eye(4), np.eye(4), np.zeros(1), np.zeros(1), np.zeros(2), -1.0, 0.2, 0.1, [])
    plan = PlanResult([g], "barrett", {"name": "mug"}, 0, 10, 10, 0, 10, 0.1, 0.1, 1, "x", {},
                      np.zeros(1), np.zeros(1))
    res = ScenePlanResult(plan, [GraspCheck(np.eye(4), 2.0, True, np.array([0.1, 0.2]))],
                          scene="s", robot="r", reachability_link="l", joint_names=["j1", "j2"],
                          object_pose_robot=np.eye(4), selection="energy", embedded=True,
                          arm_rule=True, verify_seconds=0.0, embed_seconds=0.0)
    gs = read_grasps(res)
    assert gs.grasps[0].ik_reachable and gs.grasps[0].joint_names == ["j1", "j2"]
    np.testing.assert_allclose(gs.grasps[0].q, [0.1, 0.2])


@pytest.mark.parametrize("name, spec", [
    ("cylinder_r0.0375_h0.25", "cylinder:0.0375:0.25"), ("box_0.1x0.2x0.3", "box:0.1:0.2:0.3"),
    ("sphere_r0.05", "sphere:0.05"), ("bottle_r0.035_h0.22", "bottle:0.035:0.22"),
    ("mug", "mug"), ("006_mustard_bottle", "ycb:006_mustard_bottle"), ("my_scan", None)])
def test_object_spec_from_planner_names(name, spec):
    assert infer_object_spec(name) == spec
    if spec is not None:
        from reachgrasp.grasping.objects import load_object

        assert load_object(spec, pitch=0.02).name == name  # the planner's own name again
