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
    runs = {e: [plan_scene(prepared, energy=e, steps=3000, seed=s,
                                  select="energy") for s in (1, 2, 3)]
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


def test_the_hand_misses_the_robots_fixtures(tmp_path, staubli):
    """A Staubli cell's table is a robot fixture, not a scene table: the planner's hand must
    miss it too (no returned grasp puts a hand sample inside it). The bundled scene, on a
    small map of its own."""
    import yaml

    from reachgrasp.grasping.world import hand_link_poses
    from reachgrasp.reachability.build import build_map
    from reachgrasp.reachability.grid import preset
    from reachgrasp.reachability.storage import save
    from reachgrasp.workspace.prepare import prepare
    from reachgrasp.workspace.scene import bundled_scenes, load_scene

    save(build_map(staubli, preset("test-coarse"), progress=False), tmp_path / "c.reach")
    sc = yaml.safe_load(bundled_scenes()["staubli_barrett/mustard_3"].read_text())
    sc.update(reachability=str(tmp_path / "c.reach"), name="test/staubli_mustard")
    (tmp_path / "scene.yaml").write_text(yaml.safe_dump(sc))
    ps = prepare(load_scene(str(tmp_path / "scene.yaml")))
    assert ps.scene.table is None
    table = next(f for f in ps.robot.fixtures if f.name == "table")
    res = plan_scene(ps, config=PlannerConfig(steps=1500, seed=0, restarts=0))
    hand = ps.loaded_hand()
    deepest = np.inf
    for g in res.grasps:
        poses = hand_link_poses(hand, g.pose_world, g.joints)
        for lk, T in zip(hand.links, poses, strict=True):
            if len(lk.points):
                P = lk.points @ T[:3, :3].T + T[:3, 3]
                deepest = min(deepest, float(table.signed_distance(P).min()))
    assert deepest > -0.002  # within the legality tolerance and contact slack


def test_useful_selection_checks_candidates_inside_the_planner(prepared):
    """The default selection: useful grasps (IK-reachable and in force closure) first, the
    IK answers real (FK reaches the link pose, no collision), the rank of the first useful
    grasp and each grasp's closing in the JSON form."""
    res = plan_scene(prepared, steps=2000, seed=3)
    assert res.selection == "useful"
    u = res.useful
    assert any(u) and u == sorted(u, reverse=True)
    assert res.first_useful_rank == 1
    model = prepared.robot.model
    for g, c in zip(res.grasps, res.checks, strict=True):
        np.testing.assert_allclose(c.pose_robot, prepared.scene.object_pose @ g.pose_object
                                   @ prepared.hand_to_link, atol=1e-9)
        if c.ik_reachable:
            F = forward_kinematics(model, c.q)
            assert np.linalg.norm(F[:3, 3] - c.pose_robot[:3, 3]) <= 1e-3
            assert not prepared.collision.in_collision(c.q)
    d = res.to_dict()
    assert d["first_useful_rank"] == 1 and d["selection"] == "useful"
    assert {g["closing"] for g in d["grasps"]} <= {"annealed", "approach", "open-approach"}


def test_an_acceptance_test_reorders_the_useful_selection(prepared):
    """``accept`` runs on the IK-reached candidates with their configurations; a grasp it
    rejects is no longer one of the planner's good grasps and comes after the accepted
    ones, while the truth IK (``checks``) is unchanged."""
    asked: list[tuple[object, np.ndarray]] = []

    answers: dict[int, bool] = {}

    def accept(grasps, q):  # every second grasp asked about
        asked.extend(zip(grasps, q, strict=True))
        out = [(len(answers) + i) % 2 == 0 for i in range(len(grasps))]
        answers.update((id(g), a) for g, a in zip(grasps, out, strict=True))
        return out

    res = plan_scene(prepared, steps=1500, seed=4, accept=accept)
    assert len(set(answers.values())) == 2  # both answers were given
    model = prepared.robot.model
    for g, q in asked:  # only IK-reached candidates, each with the configuration reaching it
        F = forward_kinematics(model, q)
        T = g.pose_world @ prepared.hand_to_link
        assert np.linalg.norm(F[:3, 3] - T[:3, 3]) <= 1e-3
    # good: useful, accepted and (the useful selection's rule) at the hand's epsilon floor
    floor = prepared.loaded_hand().min_epsilon
    good = [u and answers.get(id(g), False) and g.epsilon >= floor
            for u, g in zip(res.useful, res.grasps, strict=True)]
    assert good == sorted(good, reverse=True)
    # the truth IK is reported as it is: a rejected grasp can still be IK-reachable
    assert len(res.checks) == len(res.grasps)
    assert all(c.ik_reachable for u, c in zip(res.useful, res.checks, strict=True) if u)


def test_an_acceptance_test_needs_the_useful_selection(prepared):
    from reachgrasp.errors import InputError

    with pytest.raises(InputError, match="useful"):
        plan_scene(prepared, steps=100, select="energy", accept=lambda g, q: [True] * len(g))
