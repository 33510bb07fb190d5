"""The approach check: what a plan attempt asks before its transit stage, asked alone."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest

from reachgrasp.motion import GraspRecord, Outcome
from reachgrasp.motion.planning import approach_clear, plan_grasp
from reachgrasp.motion.precheck import ApproachCheck


def _targets(prepared, make_grasp) -> list[GraspRecord]:
    box = prepared.scene.obstacles[0]
    beside = np.eye(4)
    beside[:3, 3] = box.pose[:3, 3] + [-0.03 - 0.005 + 0.032, 0, 0]
    out = [make_grasp(dz, i) for i, dz in enumerate((0.125, 0.06, 0.19, -0.05))]
    out.append(GraspRecord(len(out), box.pose.copy(), None, np.array([0.04])))
    out.append(GraspRecord(len(out), beside, None, np.array([0.05])))
    return out


def test_approach_clear_agrees_with_the_attempt(prepared, ms, make_grasp):
    """A grasp passes exactly when its plan attempt gets past the pre-grasp and approach
    stages (it plans, or only the transit could fail)."""
    seen = set()
    for t in _targets(prepared, make_grasp):
        ok, why = approach_clear(ms, t)
        plan = plan_grasp(ms, t)
        blocked = plan.outcome in (Outcome.NO_PREGRASP_IK, Outcome.APPROACH_BLOCKED)
        assert ok is (not blocked), (t.index, why, plan.reason)
        assert (why == "") is ok and "\n" not in why
        seen.add(ok)
    assert seen == {True, False}  # the set holds grasps of both kinds


def test_approach_check_as_an_acceptance_test(prepared, ms, make_grasp):
    ts = _targets(prepared, make_grasp)
    grasps = [SimpleNamespace(pose_world=t.pose_world, pregrasp_dofs=t.pregrasp_dofs) for t in ts]
    q = np.repeat(prepared.robot.ready_configuration()[None], len(ts), axis=0)
    check = ApproachCheck(ms)
    got = check(grasps, q)
    want = [approach_clear(ms, t)[0] for t in ts]
    assert got == want
    assert got[0] and not got[4]  # the side grasp; the grasp inside the obstacle
    assert check.checked == len(ts) and check.rejected == got.count(False)
    assert set(check.reasons) == {id(g) for g, ok in zip(grasps, got, strict=True) if not ok}
    assert "the hand collides" in check.reasons[id(grasps[4])]
    with pytest.raises(ValueError):
        check(grasps, q[:2])  # one configuration per grasp
