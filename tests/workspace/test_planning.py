"""Planning in a scene: SA-Ours against SA-C&P, the truth check, typed results."""

from __future__ import annotations

import numpy as np
import pytest

from reachgrasp.grasping.planner import PlannerConfig
from reachgrasp.robots.kinematics import forward_kinematics
from reachgrasp.transforms import rotation_angle
from reachgrasp.workspace.planning import plan_scene


def test_sa_ours_finds_reachable_grasps_and_truth_is_real(prepared):
    # three seeds: one short annealing run of either energy can end in a poor basin
    runs = {e: [plan_scene(prepared, energy=e, steps=3000, seed=s) for s in (1, 2, 3)]
            for e in ("reachability", "contact_potential")}
    ours = runs["reachability"][0]
    sdf = {e: np.mean([c.sdf for r in rs for c in r.checks]) for e, rs in runs.items()}
    frac = {e: np.mean([r.reachable_fraction for r in rs]) for e, rs in runs.items()}
    assert sdf["reachability"] > sdf["contact_potential"]
    assert frac["reachability"] >= frac["contact_potential"]
    R = [g.terms["reachability"] > 0 for g in ours.grasps]
    assert R == sorted(R, reverse=True)  # inside the map's reachable region first
    model = prepared.robot.model
    for g, c in zip(ours.grasps, ours.checks, strict=True):
        Tl = c.pose_robot
        np.testing.assert_allclose(Tl, prepared.scene.object_pose @ g.pose_object
                                   @ prepared.hand_to_link, atol=1e-9)
        if c.ik_reachable:
            F = forward_kinematics(model, c.q)
            assert np.linalg.norm(F[:3, 3] - Tl[:3, 3]) <= 1e-3
            assert rotation_angle(F[:3, :3], Tl[:3, :3]) <= 1e-2
            assert not prepared.collision.in_collision(c.q)
        else:
            assert c.q is None


def test_verified_selection_puts_reachable_first(prepared):
    res = plan_scene(prepared, energy="reachability", steps=2000, seed=2, select="verified")
    ok = [c.ik_reachable for c in res.checks]
    assert ok == sorted(ok, reverse=True)


def test_an_explicit_config_wins(prepared):
    """``config`` gives the steps and seed unless they are passed explicitly."""
    res = plan_scene(prepared, config=PlannerConfig(steps=300, seed=5, restarts=0))
    assert res.plan.steps == 300 and res.plan.seed == 5
    over = plan_scene(prepared, config=PlannerConfig(steps=300, seed=5, restarts=0), steps=200)
    assert over.plan.steps == 200 and over.plan.seed == 5
    d = over.to_dict()
    assert d["steps"] == 200 and len(d["grasps"]) == len(over.checks)
    assert d["useful_fraction"] == pytest.approx(np.mean(
        [g.force_closure and c.ik_reachable for g, c in zip(over.grasps, over.checks,
                                                             strict=True)]))
