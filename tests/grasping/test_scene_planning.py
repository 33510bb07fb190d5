"""Scenes, the reachability-aware energy, truth IK, ranking and `plan --scene`."""

from __future__ import annotations

import json

import numpy as np
import pytest
import yaml
from hypothesis import given, settings
from hypothesis import strategies as st

from reachgrasp.cli import main
from reachgrasp.errors import FileFormatError, InputError
from reachgrasp.grasping.contacts import VirtualContactGeometry
from reachgrasp.grasping.energies.reachability import ReachabilityEnergy
from reachgrasp.grasping.ranking import rank_grasps
from reachgrasp.grasping.scene import bundled_scenes, load_scene
from reachgrasp.grasping.scene_planning import hand_to_link, plan_scene, prepare, verify
from reachgrasp.grasping.search_state import PlanningContext, SearchState
from reachgrasp.reachability.build import build_map
from reachgrasp.reachability.grid import preset
from reachgrasp.reachability.storage import save
from reachgrasp.robots.kinematics import forward_kinematics
from reachgrasp.robots.registry import load_robot
from reachgrasp.transforms import pose_from_xyz_rpy, rotation_angle


@pytest.fixture(scope="module")
def coarse_reach(tmp_path_factory, fetch):
    path = tmp_path_factory.mktemp("maps") / "fetch-coarse.reach"
    save(build_map(fetch, preset("test-coarse"), progress=False), path)
    return path


def _scene_file(tmp_path, reach, **over):
    d = {"name": "test/one", "robot": "fetch", "reachability": str(reach),
         "object": {"spec": "cylinder:0.0375:0.25", "xyz": [0.65, 0.1, 0.6]},
         "table": {"type": "box", "size": [0.5, 0.8, 0.6], "xyz": [0.8, 0.1, 0.3]},
         "obstacles": [{"type": "box", "name": "b", "size": [0.06, 0.06, 0.2],
                        "xyz": [0.62, 0.3, 0.7]}]}
    d.update(over)
    p = tmp_path / "scene.yaml"
    p.write_text(yaml.safe_dump(d))
    return p


@pytest.fixture(scope="module")
def prepared(tmp_path_factory, coarse_reach):
    return prepare(load_scene(str(_scene_file(tmp_path_factory.mktemp("s"), coarse_reach))))


def test_bundled_scene_set():
    names = bundled_scenes()
    for robot in ("fetch", "staubli_barrett"):
        mine = [n for n in names if n.startswith(robot + "/")]
        assert len(mine) == 37 and f"{robot}/crowded" in mine
        sc = load_scene(mine[0])
        assert len(sc.obstacles) == 2 and sc.robot == robot
    assert len(load_scene("fetch/crowded").obstacles) == 6


def test_scene_errors(tmp_path, coarse_reach):
    with pytest.raises(InputError, match="inside obstacle 'b'"):
        load_scene(str(_scene_file(tmp_path, coarse_reach, obstacles=[
            {"type": "box", "name": "b", "size": [0.3, 0.3, 0.3], "xyz": [0.65, 0.1, 0.6]}])))
    with pytest.raises(InputError, match="not a bundled robot"):
        load_scene(str(_scene_file(tmp_path, coarse_reach, robot="r2d2")))
    with pytest.raises(InputError, match="neither a file nor a bundled scene"):
        load_scene("fetch/nowhere")
    bad = tmp_path / "bad.yaml"
    bad.write_text("robot: [fetch\n")
    with pytest.raises(InputError, match="cannot parse"):
        load_scene(str(bad))


def test_map_of_another_robot_is_refused(tmp_path, coarse_reach):
    staubli = load_robot("staubli_barrett", tip="link_6")
    spec = preset("test-coarse")
    from dataclasses import replace

    m = build_map(staubli, replace(spec, link="link_6", x_max=0.4, y_max=-0.2), progress=False)
    p = tmp_path / "staubli.reach"
    save(m, p)
    with pytest.raises(FileFormatError, match="built for robot 'staubli_barrett'"):
        prepare(load_scene(str(_scene_file(tmp_path, p))))


def test_arm_rule_leaves_only_collision_free_stored_configurations(prepared, coarse_reach,
                                                                     tmp_path):
    """Rule (c): every cell left reachable keeps an arm configuration that misses the table
    and the obstacles; the removed cells are ones whose stored configuration hit them."""
    emb, plain = prepared.rmap_embedded, prepared.rmap
    rec = emb.build["embedded_obstacles"][-1]
    assert rec["cells_removed_by_arm"] > 0
    live = emb.reachable.ravel()[emb.joint_indices]
    q = emb.joint_values[live].astype(float)
    scene = prepared.collision.against_fixtures([s.name for s in prepared.scene.world_shapes()])
    assert not scene.in_collision(q).any()
    # the same cells through FK: the stored solutions reach their cells
    from reachgrasp.robots.kinematics import forward_kinematics

    T = forward_kinematics(prepared.robot.model, q[:200])
    C = emb.spec.matrices_of(emb.joint_indices[live][:200])
    np.testing.assert_allclose(T[:, :3, 3], C[:, :3, 3], atol=2e-3)
    lost = plain.reachable & ~emb.reachable
    off = prepare(load_scene(str(_scene_file(tmp_path, coarse_reach))), arm_rule=False)
    assert rec["cells_removed_by_arm"] == int(np.count_nonzero(
        off.rmap_embedded.reachable & ~emb.reachable))
    assert np.count_nonzero(lost) >= rec["cells_removed_by_arm"]
    by_index = {k: i for i, k in enumerate(plain.joint_indices.tolist())}
    gone = np.flatnonzero((off.rmap_embedded.reachable & ~emb.reachable).ravel())
    q_gone = plain.joint_values[[by_index[k] for k in gone]].astype(float)
    assert scene.in_collision(q_gone).all()


def test_hand_to_link_comes_from_the_model(fetch):
    H = hand_to_link(fetch, "gripper_link")
    np.testing.assert_allclose(H[:3, 3], [-0.16645, 0, 0], atol=1e-12)
    with pytest.raises(InputError, match="does not move rigidly"):
        hand_to_link(fetch, "shoulder_lift_link")


def _state(pose_world, P, C):
    ctx = PlanningContext(hand=None, obj=None, world=None, object_pose_world=pose_world)
    return SearchState(np.zeros(7), np.eye(4), np.zeros(1), np.zeros(1), None, ctx,
                       terms={"potential": P, "contact": C})


@settings(max_examples=40, deadline=None)
@given(st.floats(0.1, 1.1), st.floats(-0.6, 0.6), st.floats(0.1, 1.0),
       st.floats(-1.5, 0.5), st.floats(10, 200))
def test_energy_is_the_papers_piecewise_rule(prepared, x, y, z, P, C):
    e = ReachabilityEnergy(prepared.field(), prepared.hand_to_link, offset=0.0)
    T = pose_from_xyz_rpy(np.array([x, y, z]), np.array([0.3, 0.2, -0.4]))
    R = float(prepared.field().value((T @ prepared.hand_to_link)[None])[0])
    shifted = ReachabilityEnergy(prepared.field(), prepared.hand_to_link, offset=0.5)
    assert shifted.reachability(T @ prepared.hand_to_link) == pytest.approx(R - 0.5)
    E = e.evaluate(_state(T, P, C))
    if R > 0 and P < 0:
        expected = P - 0.1 * R
    else:
        expected = C - 10 * R
    assert E == pytest.approx(expected, rel=1e-9, abs=1e-9)


@settings(max_examples=40, deadline=None)
@given(st.floats(0.1, 1.1), st.floats(-0.6, 0.6), st.floats(0.1, 1.0), st.floats(-3, 3),
       st.integers(0, 10**6))
def test_compiled_reachability_energy_equals_evaluate(prepared, x, y, z, yaw, seed):
    rng = np.random.default_rng(seed)
    n = 6
    normals = rng.normal(size=(n, 3))
    normals /= np.linalg.norm(normals, axis=1, keepdims=True)
    vc = VirtualContactGeometry(rng.uniform(0, 0.03, n), rng.uniform(0.6, 1.0, n),
                                rng.uniform(-0.1, 0.1, (n, 3)), normals, np.full(n, 0.5))
    Tw = pose_from_xyz_rpy(np.array([x, y, z]), np.array([0.0, 0.0, yaw]))
    ctx = PlanningContext(hand=None, obj=None, world=None, object_pose_world=Tw)
    T = pose_from_xyz_rpy(rng.uniform(-0.1, 0.1, 3), rng.uniform(-3, 3, 3))
    s = SearchState(np.zeros(7), T, np.zeros(1), np.zeros(1), vc, ctx)
    e = ReachabilityEnergy(prepared.field(), prepared.hand_to_link)
    e.bind(ctx)
    k = e.kernel()
    terms = np.full(len(k.terms), np.nan)
    k_e = k.fn(k.fp, k.tab, k.ip, T, s.dofs, vc.distance, vc.cos, vc.points, vc.normals,
               vc.mu, terms)
    k_terms = {n: float(v) for n, v in zip(k.terms, terms, strict=True) if np.isfinite(v)}
    assert k_e == pytest.approx(e.evaluate(s), rel=1e-9, abs=1e-9)
    assert k_terms.keys() == s.terms.keys()
    for name, v in k_terms.items():
        assert v == pytest.approx(s.terms[name], rel=1e-9, abs=1e-9)


@settings(max_examples=30, deadline=None)
@given(st.floats(0.1, 1.1), st.floats(-0.6, 0.6), st.floats(0.1, 1.0), st.floats(-3, 3),
       st.floats(-0.05, 0.05))
def test_rescore_recomputes_reachability_at_the_moved_pose(prepared, x, y, z, yaw, dz):
    """The approach retry moves the hand; ``rescore`` gives the moved pose's SDF term and
    keeps the other terms."""
    Tw = pose_from_xyz_rpy(np.array([x, y, z]), np.array([0.0, 0.0, yaw]))
    e = ReachabilityEnergy(prepared.field(), prepared.hand_to_link)
    e.bind(PlanningContext(hand=None, obj=None, world=None, object_pose_world=Tw))
    T = pose_from_xyz_rpy(np.array([0.0, 0.0, 0.1 + dz]), np.array([0.2, -0.3, 0.5]))
    out = e.rescore({"reachability": 123.0, "potential": -0.5}, T)
    assert out["potential"] == -0.5
    assert out["reachability"] == pytest.approx(
        e.reachability(Tw @ T @ prepared.hand_to_link), abs=1e-9)


def test_sa_ours_finds_reachable_grasps_and_truth_is_real(prepared):
    ours = plan_scene(prepared, energy="reachability", steps=3000, seed=1)
    cp = plan_scene(prepared, energy="contact_potential", steps=3000, seed=1)
    sdf_ours = np.mean([t["sdf"] for t in ours.extras["truth"]])
    sdf_cp = np.mean([t["sdf"] for t in cp.extras["truth"]])
    assert sdf_ours > sdf_cp
    assert ours.extras["reachable_fraction"] >= cp.extras["reachable_fraction"]
    R = [g.terms["reachability"] > 0 for g in ours.grasps]
    assert R == sorted(R, reverse=True)  # inside the map's reachable region first
    model = prepared.robot.model
    for g, t in zip(ours.grasps, ours.extras["truth"], strict=True):
        Tl = np.array(t["pose_robot"])
        np.testing.assert_allclose(Tl, prepared.scene.object_pose @ g.pose_object
                                   @ prepared.hand_to_link, atol=1e-9)
        if t["ik_reachable"]:
            F = forward_kinematics(model, np.array(t["q"]))
            assert np.linalg.norm(F[:3, 3] - Tl[:3, 3]) <= 1e-3
            assert rotation_angle(F[:3, :3], Tl[:3, :3]) <= 1e-2
            assert not prepared.collision.in_collision(np.array(t["q"]))


def test_verified_selection_puts_reachable_first(prepared):
    res = plan_scene(prepared, energy="reachability", steps=2000, seed=2, select="verified")
    ok = [t["ik_reachable"] for t in res.extras["truth"]]
    assert ok == sorted(ok, reverse=True)


def test_truth_rejects_a_pose_inside_an_obstacle(prepared):
    box = prepared.scene.obstacles[0]
    T = box.pose.copy()
    T[:3, :3] = pose_from_xyz_rpy(np.zeros(3), np.array([0, 0.5, 0]))[:3, :3]
    # the wrist (not the hand) placed inside the obstacle: never reachable
    assert not verify(prepared, T[None]).success[0]


def test_ranking_fast_and_verified(prepared):
    rng = np.random.default_rng(0)
    P = pose_from_xyz_rpy(rng.uniform(-0.2, 0.2, (500, 3)) + [0, 0, 0.12],
                          rng.uniform(-3, 3, (500, 3)))
    grasps = [{"pose_object": p, "epsilon": float(e)} for p, e in
              zip(P, rng.uniform(-1, 0.3, 500), strict=True)]
    ranked, info = rank_grasps(prepared, grasps)
    kept = [r.kept for r in ranked]
    assert kept == sorted(kept, reverse=True) and info["kept"] == sum(kept)
    assert all(r.sdf > 0 for r in ranked if r.kept)
    scores = [r.score for r in ranked if r.kept]
    assert scores == sorted(scores, reverse=True)
    assert sorted(r.index for r in ranked) == list(range(500))
    ranked_v, _ = rank_grasps(prepared, grasps[:60], verify=True)
    flags = [bool(r.ik_reachable) for r in ranked_v]
    assert flags == sorted(flags, reverse=True)


def test_plan_and_rank_cli(tmp_path, coarse_reach, capsys):
    scene = _scene_file(tmp_path, coarse_reach)
    out = tmp_path / "grasps.json"
    assert main(["plan", "--scene", str(scene), "--steps", "1500", "--seed", "0",
                 "-o", str(out), "--quiet"]) == 0
    d = json.loads(out.read_text())
    assert d["energy"] == "reachability" and d["scene"] == "test/one"
    assert d["selection"] == "verified"
    flags = [g["ik_reachable"] for g in d["grasps"]]
    assert flags == sorted(flags, reverse=True)  # reachable grasps first
    g = d["grasps"][0]
    for key in ("pose_robot", "sdf", "ik_reachable", "q", "joint_names", "pose_object"):
        assert key in g
    ranked = tmp_path / "ranked.json"
    assert main(["rank", str(out), "--scene", str(scene), "--verify", "-o", str(ranked),
                 "--quiet"]) == 0
    r = json.loads(ranked.read_text())
    assert r["mode"] == "verified" and len(r["grasps"]) == len(d["grasps"])
    plain = tmp_path / "plain.json"
    assert d["arm_rule"] is True
    assert main(["plan", "--scene", str(scene), "--steps", "1500", "--select", "energy",
                 "--no-arm-rule", "-o", str(plain), "--quiet"]) == 0
    p = json.loads(plain.read_text())
    assert p["selection"] == "energy" and p["arm_rule"] is False
    assert main(["plan", "--scene", str(scene), "--object", "mug"]) == 2
    assert "either --scene or --object" in capsys.readouterr().err
    assert main(["plan", "--object", "mug", "--no-arm-rule"]) == 2
    assert "only apply with --scene" in capsys.readouterr().err
    assert main(["plan", "--scene", str(scene), "--table"]) == 2
    assert "do not apply with --scene" in capsys.readouterr().err
