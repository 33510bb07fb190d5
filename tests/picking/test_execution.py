"""Plan attempts and the lift of the first valid grasp (picking.execution), on a small Fetch
scene with hand-made grasps whose outcome is known: a centred side grasp of the cylinder
(plans, holds), the same 5 cm back along its approach (plans, cannot hold), one below the
table top (no arm path)."""

from __future__ import annotations

import json
from dataclasses import replace

import numpy as np
import pytest
from execution_helpers import grasps_file

from reachgrasp.errors import FileFormatError, InputError, ReachgraspError
from reachgrasp.motion import MotionConfig
from reachgrasp.physics.params import ContactModel
from reachgrasp.picking.execution import (
    FORMAT,
    FORMAT_VERSION,
    ExecutionConfig,
    Picker,
    execute_grasps,
)
from reachgrasp.robots.kinematics import forward_kinematics
from reachgrasp.workspace.prepare import prepare
from reachgrasp.workspace.scene import load_scene


@pytest.fixture(scope="module")
def picker(exec_prepared):
    return Picker(exec_prepared, ExecutionConfig(motion=MotionConfig(time_limit=2.0)))


def test_grasps_are_tried_in_order_and_the_first_valid_one_is_lifted(
        picker, exec_prepared, table_entry, good_entry, tmp_path):
    res = picker.run(grasps_file(exec_prepared, [table_entry, good_entry, good_entry]))
    assert res.grasps == 3 and res.attempts == 2 and res.first_valid == 1
    bad, ok = res.tried
    assert (bad.attempt, bad.grasp_index, bad.planned) == (1, 0, False)
    assert bad.lift is None and bad.lift_success is None and bad.object_drop_m is None
    assert ok.planned and ok.lift is not None and ok.lift.level == "hand"
    assert res.lift_success is True and res.success and ok.object_drop_m < 0.02
    # the path runs from the ready pose to the grasp: FK of its last row is the grasp pose
    model = exec_prepared.robot.model
    np.testing.assert_allclose(ok.plan.path[0], exec_prepared.robot.ready_configuration())
    T = forward_kinematics(model, ok.plan.path[-1], link=exec_prepared.scene.hand_link)
    np.testing.assert_allclose(T[:3, 3], np.asarray(good_entry["pose_world"])[:3, 3],
                               atol=2e-3)
    assert res.plan_seconds == pytest.approx(sum(t.plan.seconds for t in res.tried))
    out = res.write_json(tmp_path / "run.json")
    d = json.loads(out.read_text())
    assert d["format"] == FORMAT and d["format_version"] == FORMAT_VERSION
    assert (d["attempts"], d["first_valid"], d["lift_success"]) == (2, 1, True)
    assert [t["attempt"] for t in d["tried"]] == [1, 2]
    for t in d["tried"]:
        assert {"attempt", "planned", "plan_seconds", "path", "joint_names", "lift_success",
                "object_drop_m"} <= set(t)
    assert d["tried"][0]["path"] == [] and d["tried"][0]["lift_success"] is None
    assert len(d["tried"][1]["path"][0]) == len(d["tried"][1]["joint_names"]) == model.dof
    assert not list(tmp_path.glob(".*.tmp"))


def test_a_grasp_that_fails_its_proof_is_tried_after_the_proven_ones(exec_prepared, back_entry,
                                                                    good_entry):
    """With a proof, the grasp 5 cm back (which drops the object) is passed over before any
    motion planning, and the good one behind it is the first valid; alone, the failed
    grasp is still tried after the proofs (a pick is never refused for want of proof)."""
    cfg = ExecutionConfig(motion=MotionConfig(time_limit=2.0), prove=True)
    proving = Picker(exec_prepared, cfg)
    assert proving.proof_contact == ContactModel("soft", 0.5)  # the parameter file's proof
    res = proving.run(grasps_file(exec_prepared, [back_entry, good_entry]))
    assert [(p.grasp_index, p.success) for p in res.proofs] == [(0, False), (1, True)]
    assert res.attempts == 1 and res.first_valid == 1 and res.lift_success is True
    assert res.proofs[0].lift.contact_model == "soft" and res.proofs[0].lift.friction == 0.5
    d = json.loads(json.dumps(res.to_dict()))
    assert [p["success"] for p in d["proofs"]] == [False, True] and d["proof_seconds"] > 0
    alone = proving.run(grasps_file(exec_prepared, [back_entry]))
    assert len(alone.proofs) == 1 and alone.attempts == 1 and alone.first_valid == 0
    assert alone.lift_success is False
    capped = Picker(exec_prepared, replace(cfg, max_proofs=0)).run(
        grasps_file(exec_prepared, [back_entry, good_entry]))
    assert capped.proofs == [] and capped.first_valid == 0


def test_a_grasp_5cm_back_plans_but_does_not_lift(picker, exec_prepared, back_entry):
    res = picker.run(grasps_file(exec_prepared, [back_entry]))
    assert res.first_valid == 0 and res.tried[0].planned
    assert res.lift_success is False and not res.success
    assert res.tried[0].object_drop_m > 0.02


def test_arm_level_follows_the_planned_path_and_lifts(picker, exec_prepared, good_entry):
    res = picker.run(grasps_file(exec_prepared, [good_entry]), lift="arm")
    lift = res.tried[0].lift
    assert res.lift_level == "arm" and lift is not None and lift.level == "arm"
    assert lift.success and res.lift_success is True
    assert lift.hand_position_error_m < 0.01  # the arm arrived at the grasp


def test_no_valid_grasp_is_a_failed_run_not_an_error(picker, exec_prepared, table_entry):
    res = picker.run(grasps_file(exec_prepared, [table_entry, table_entry]))
    assert res.attempts == 2 and res.first_valid is None
    assert res.lift_success is False and not res.success
    assert all(t.lift is None for t in res.tried)
    none = picker.run(grasps_file(exec_prepared, [table_entry]), lift="none")
    assert none.lift_success is None and not none.success


def test_an_attempt_that_times_out_is_a_failed_attempt(exec_prepared, good_entry):
    cfg = ExecutionConfig(motion=MotionConfig(time_limit=1e-4), max_attempts=1)
    res = execute_grasps(exec_prepared, grasps_file(exec_prepared, [good_entry, good_entry]),
                         cfg)
    assert res.attempts == 1 and res.first_valid is None and not res.success
    assert res.tried[0].plan.outcome == "timeout"
    assert json.loads(json.dumps(res.to_dict()))["tried"][0]["outcome"] == "timeout"


@pytest.mark.parametrize("field, value", [("scene", "fetch/crowded"),
                                          ("robot", "staubli_barrett"), ("hand", "barrett")])
def test_grasps_of_another_scene_robot_or_hand_are_refused(picker, exec_prepared, good_entry,
                                                           field, value):
    with pytest.raises(FileFormatError, match=f"planned for {field} '{value}'") as e:
        picker.run(grasps_file(exec_prepared, [good_entry], **{field: value}))
    assert "\n" not in str(e.value)


def test_a_grasp_without_q_is_refused(picker, exec_prepared, good_entry):
    entry = {k: v for k, v in good_entry.items() if k != "q"}
    with pytest.raises(InputError, match="grasp 1 has no 'q'") as e:
        picker.run(grasps_file(exec_prepared, [good_entry, entry]))
    assert "\n" not in str(e.value)


def test_a_start_configuration_in_collision_is_refused(exec_scene, exec_prepared, tmp_path):
    import yaml

    ready = exec_prepared.robot.ready_configuration()
    T = forward_kinematics(exec_prepared.robot.model, ready, link="gripper_link")
    d = yaml.safe_load(exec_scene.read_text())
    d["obstacles"].append({"type": "box", "name": "at_ready", "size": [0.2, 0.2, 0.2],
                           "xyz": T[:3, 3].tolist()})
    p = tmp_path / "blocked.yaml"
    p.write_text(yaml.safe_dump(d))
    ps = prepare(load_scene(str(p)), arm_rule=False)
    with pytest.raises(ReachgraspError, match="start configuration .* is in collision") as e:
        Picker(ps)
    assert "\n" not in str(e.value) and "at_ready" in str(e.value)


def test_bad_proof_cap_is_refused():
    with pytest.raises(InputError, match="max_proofs"):
        ExecutionConfig(max_proofs=-1)


def test_bad_lift_level_is_refused():
    with pytest.raises(InputError, match="lift level"):
        ExecutionConfig(lift="foot")


def test_arm_paths_past_pi_on_continuous_joints_are_executed(picker, exec_prepared,
                                                             good_entry):
    """Continuous joints have no limits: a planned path may pass +-pi there (it did in the
    study), while a limited joint outside its range is still bad input."""
    from reachgrasp.physics.inputs import grasp_spec

    model = exec_prepared.robot.model
    c = int(np.flatnonzero(model.continuous)[0])
    q0 = exec_prepared.robot.ready_configuration()
    q1 = q0.copy()
    q1[c] = model.upper[c] + 0.3
    ex = picker.lift_test("arm")
    spec = grasp_spec(good_entry, exec_prepared.loaded_hand())
    r = ex.run(np.array([q0, q1]), spec)
    assert r.level == "arm" and r.path_seconds > 0
    k = int(np.flatnonzero(~model.continuous)[-1])
    q1 = q0.copy()
    q1[k] = model.upper[k] + 0.3
    with pytest.raises(InputError, match="outside the joint limits"):
        ex.run(np.array([q0, q1]), spec)
