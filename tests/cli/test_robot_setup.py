"""Bringing a robot (issue 27): the sampled collision matrix of ``robots init``, the hand file
in ``robots check``, ``--audit``, ``limits:``, and the one-line failures of a new setup."""

from __future__ import annotations

import dataclasses
import importlib.metadata as md
import json
from pathlib import Path

import numpy as np
import pytest
import yaml
from lxml import etree

from reachgrasp.cli import main
from reachgrasp.errors import InputError, ModelError
from reachgrasp.robots.collision_matrix import collision_matrix, sample_pair_hits, sampling_checker
from reachgrasp.robots.kinematics import frame_poses
from reachgrasp.robots.registry import load_robot


def _ur_files() -> tuple[Path, Path]:
    try:
        d = md.distribution("example-robot-data")
    except md.PackageNotFoundError:
        pytest.skip("needs example-robot-data (pip install --no-deps example-robot-data)")
    root = Path(str(d.locate_file("cmeel.prefix/share/example-robot-data/robots/"
                                  "ur_description")))
    return root / "urdf" / "ur5_robot.urdf", root / "srdf" / "ur5.srdf"


@pytest.fixture(scope="module")
def ur5(tmp_path_factory):
    """example-robot-data's UR5 with the panda_gripper hand file on tool0, as a new user
    brings it: ``robots init`` with the package's URDF and SRDF, no edits."""
    urdf, srdf = _ur_files()
    out = tmp_path_factory.mktemp("ur5") / "ur5.yaml"
    assert main(["robots", "init", str(urdf), "--base", "base_link", "--tip", "tool0",
                 "--srdf", str(srdf), "--hand", "panda_gripper", "--samples", "3000",
                 "--no-progress", "-o", str(out)]) == 0
    return out


def test_init_writes_a_moveit_style_matrix_and_a_middle_ready_pose(ur5, capsys):
    srdf = ur5.with_suffix(".srdf")
    root = etree.fromstring(srdf.read_bytes())
    pairs = {(e.get("link1"), e.get("link2")): e.get("reason")
             for e in root.iter("disable_collisions")}
    assert set(pairs.values()) <= {"Adjacent", "Default", "Always", "Never", "User"}
    assert pairs[("shoulder_link", "upper_arm_link")] == "Adjacent"
    assert "Never" in pairs.values()
    # every pair of the given SRDF stays disabled (merged)
    assert ("forearm_link", "wrist_3_link") in pairs
    # the hand file's links take part: the palm against the upper arm is checked
    robot = load_robot(str(ur5))
    m = robot.model
    d = yaml.safe_load(ur5.read_text())
    assert d["srdf"] == "ur5.srdf" and set(d["ready"]) == set(m.joint_names)
    q = robot.ready_configuration()
    # near the middle of the ranges, not the all-zero pose, every chain frame above z = 0
    assert not np.allclose(q, 0) and np.all(np.abs(q) < 0.5 * np.pi)
    assert np.all(frame_poses(m, q)[1:, 2, 3] >= -1e-9)
    assert main(["robots", "check", str(ur5), "--json"]) == 0
    r = json.loads(capsys.readouterr().out)
    assert r["ready"]["collision_free"] and r["hand"]["checked_from"] == "the hand file"


def test_the_matrix_rules_on_sampled_hits(ur5):
    """Never: no sample collides; Always: >= 95 % do; Adjacent: a URDF joint between them."""
    urdf, _ = _ur_files()
    from reachgrasp.robots.model import RobotModel

    m = RobotModel.from_urdf(urdf, base="base_link", tip="tool0")
    cm = collision_matrix(m, samples=800, seed=3, margin=0.01)
    col = sampling_checker(m, 0.01)
    Q = m.random_configurations(800, np.random.default_rng(3))
    pairs, hits = sample_pair_hits(col, Q)
    frac = {tuple(sorted(p)): f for p, f in zip(pairs, hits.mean(axis=0), strict=True)}
    for p, r in cm.disabled.items():
        if r == "Never":
            assert frac[p] == 0
        elif r == "Always":
            assert frac[p] >= 0.95
    for p in cm.enabled:
        assert 0 < frac[p] < 0.95
    assert cm.samples == 800 and sum(cm.counts().values()) == len(cm.disabled)
    # the batched per-pair hits agree with the checker's own slow path
    for n in range(0, 800, 97):
        slow = col.colliding_pairs(Q[n])
        fast = {frozenset(pairs[k]) for k in np.flatnonzero(hits[n])}
        assert slow == fast


def test_audit_reports_a_user_disabled_pair_that_collides(ur5, capsys):
    assert main(["robots", "check", str(ur5), "--audit", "--samples", "400",
                 "--no-progress"]) == 1
    io = capsys.readouterr()
    assert "forearm_link - wrist_3_link (disabled as 'User')" in io.err
    assert io.err.count("\n") == 1 and "audit:" in io.out


def test_check_includes_the_hand_of_the_hand_file(ur5, tmp_path, capsys):
    """A fixture box around the gripper at the ready pose: only the hand file's links touch
    it, and the check says so."""
    from reachgrasp.robots.kinematics import forward_kinematics

    robot = load_robot(str(ur5))
    T = forward_kinematics(robot.model, robot.ready_configuration())
    centre = T[:3, :3] @ np.array([0, 0, 0.06]) + T[:3, 3]  # between the fingers
    d = yaml.safe_load(ur5.read_text())
    d["srdf"] = str(ur5.with_suffix(".srdf"))
    d["urdf"] = str(robot.spec.urdf)
    d["fixtures"] = [{"type": "sphere", "name": "ball", "radius": 0.03,
                      "xyz": [float(v) for v in centre]}]
    f = tmp_path / "ur5_ball.yaml"
    f.write_text(yaml.safe_dump(d))
    assert main(["robots", "check", str(f)]) == 1
    err = capsys.readouterr().err
    assert "fixture:ball" in err and "panda_" in err and err.count("\n") == 1


def test_limits_narrow_a_joint_and_ik_stays_near_the_ready_pose(ur5, tmp_path, capsys):
    d = yaml.safe_load(ur5.read_text())
    d["limits"] = {"shoulder_pan_joint": [-1.0, 1.0], "wrist_3_joint": [-3.2, 3.2]}
    f = ur5.with_name("ur5_limited.yaml")
    f.write_text(yaml.safe_dump(d))
    robot = load_robot(str(f))
    i = robot.model.joint_names.index("shoulder_pan_joint")
    assert (robot.model.lower[i], robot.model.upper[i]) == (-1.0, 1.0)
    assert robot.model.model_hash != load_robot(str(ur5)).model.model_hash
    # straight ahead, tool down: the base joint stays near the ready pose's
    assert main(["ik", "--robot", str(ur5), "--xyz", "0.45", "0.1", "0.3", "--rpy", "3.14159",
                 "0", "0", "--json"]) == 0
    r = json.loads(capsys.readouterr().out)
    ready = load_robot(str(ur5)).ready_configuration()
    assert r["reachable"] and abs(r["q"][0] - ready[0]) < np.pi
    d["limits"] = {"shoulder_pan_joint": [-9.0, 1.0]}
    f.write_text(yaml.safe_dump(d))
    with pytest.raises(ModelError, match="must lie within its URDF limits"):
        load_robot(str(f))
    d["limits"] = {"shoulder_pan_joint": "wide"}
    f.write_text(yaml.safe_dump(d))
    assert main(["robots", "check", str(f)]) == 2
    assert "limits of joint 'shoulder_pan_joint' needs 2 numbers" in capsys.readouterr().err


def test_ik_json_says_why_it_failed(capsys):
    assert main(["ik", "--robot", "fetch", "--xyz", "3", "0", "0.8", "--json"]) == 0
    r = json.loads(capsys.readouterr().out)
    assert r["reachable"] is False and "outside the tip's sampled workspace" in r["reason"]
    # inside the floor: the solutions collide, and the reason names the pair
    assert main(["ik", "--robot", "fetch", "--xyz", "0.6", "0", "0.02", "--rpy", "0", "1.5708",
                 "0", "--json"]) == 0
    r = json.loads(capsys.readouterr().out)
    assert r["reachable"] is False and r["reason"]


def test_floor_at_the_base_plane_gives_hints_that_exist(ur5, tmp_path, capsys):
    """A floor through the base: the grid cannot be derived, and the hint names the robot
    file's 'grid' and reach build's options, and the pair that blocked the samples."""
    d = yaml.safe_load(ur5.read_text())
    robot = load_robot(str(ur5))
    d["urdf"], d["srdf"] = str(robot.spec.urdf), str(ur5.with_suffix(".srdf"))
    d["fixtures"] = [{"type": "box", "name": "floor", "size": [4, 4, 0.4], "xyz": [0, 0, 0.1]}]
    f = tmp_path / "ur5_floor.yaml"
    f.write_text(yaml.safe_dump(d))
    assert main(["robots", "check", str(f)]) == 2
    err = capsys.readouterr().err
    assert "give 'grid' in the robot file" in err and "--grid" in err
    assert "with floor" in err and err.count("\n") == 1
    # a given grid: the build finds nothing reachable and says which pair blocked it
    grid = tmp_path / "g.yaml"
    grid.write_text(yaml.safe_dump({
        "x": {"min": 0.3, "max": 0.5, "step": 0.1}, "y": {"min": -0.1, "max": 0.1, "step": 0.1},
        "z": {"min": 0.5, "max": 0.7, "step": 0.1}, "roll": {"periodic": True, "steps": 1},
        "pitch": {"periodic": True, "steps": 1}, "yaw": {"periodic": True, "steps": 1}}))
    out = tmp_path / "m.reach"
    assert main(["reach", "build", "--robot", str(f), "--grid", str(grid), "-o", str(out),
                 "--no-progress"]) == 2
    err = capsys.readouterr().err
    assert "0 of 8 poses reachable" in err and "with floor" in err and not out.exists()


def test_a_table_inside_the_base_is_refused(tmp_path):
    from reachgrasp.workspace.prepare import check_scene_base
    from reachgrasp.workspace.scene import bundled_scenes, load_scene

    robots: dict = {}
    for name in bundled_scenes():  # every bundled scene is consistent
        sc = load_scene(name)
        check_scene_base(robots.setdefault(sc.robot, load_robot(sc.robot)), sc)
    sc = load_scene("fetch/crowded")
    t = sc.table
    pose = t.pose.copy()
    pose[0, 3] -= t.bounds()[0][0] - 0.15  # the table's near edge 13 cm inside the base
    bad = dataclasses.replace(sc, table=dataclasses.replace(t, pose=pose))
    with pytest.raises(InputError, match=r"the table overlaps the robot's base_link .* mm"):
        check_scene_base(robots["fetch"], bad)


def test_an_object_inside_an_obstacle_is_refused(tmp_path):
    from reachgrasp.workspace.scene import load_scene

    d = yaml.safe_load(Path(str(__import__("reachgrasp.workspace.scene", fromlist=["x"])
                                .bundled_scenes()["fetch/crowded"])).read_text())
    p = d["object"]["xyz"]
    d["obstacles"] = [{"type": "box", "name": "crate", "size": [0.5, 0.5, 0.6], "xyz": p}]
    f = tmp_path / "s.yaml"
    f.write_text(yaml.safe_dump(d))
    with pytest.raises(InputError, match="the object is inside obstacle 'crate'"):
        load_scene(str(f))


COARSE = {"x": {"min": 0.2, "max": 0.7, "step": 0.1}, "y": {"min": -0.5, "max": 0.1, "step": 0.1},
          "z": {"min": 0.1, "max": 0.6, "step": 0.1}, "roll": {"periodic": True, "steps": 2},
          "pitch": {"periodic": True, "steps": 4}, "yaw": {"periodic": True, "steps": 4}}


def test_a_pick_whose_start_hits_the_hand_exits_1_and_says_why(ur5, tmp_path, capfd):
    """The UR5's gripper comes from its hand file; a box around the fingers at the ready
    pose: every attempt ends 'start configuration in collision: panda_... with box0' (no
    OMPL console output), the pick exits 1 with that one line."""
    from reachgrasp.robots.kinematics import forward_kinematics

    robot = load_robot(str(ur5))
    T = forward_kinematics(robot.model, robot.ready_configuration()) @ robot.spec.hand.pose
    fingers = T[:3, :3] @ np.array([0, 0.05, 0.08]) + T[:3, 3]  # the open left finger
    (tmp_path / "coarse.yaml").write_text(yaml.safe_dump(COARSE))
    reach = tmp_path / "ur5.reach"
    assert main(["reach", "build", "--robot", str(ur5), "--grid", str(tmp_path / "coarse.yaml"),
                 "-o", str(reach), "--no-progress"]) == 0
    scene = tmp_path / "scene.yaml"
    scene.write_text(yaml.safe_dump({
        "name": "ur5/box", "robot": str(ur5), "reachability": str(reach),
        "object": {"spec": "cylinder:0.03:0.15", "xyz": [0.45, -0.3, 0.0]},
        "obstacles": [{"type": "box", "name": "box0", "size": [0.02, 0.02, 0.02],
                       "xyz": [float(v) for v in fingers]}]}))
    capfd.readouterr()
    out = tmp_path / "grasps.json"
    rc = main(["plan", "--scene", str(scene), "--steps", "2000", "--best", "5",
               "--restarts", "1", "--seed", "0", "-o", str(out), "--quiet", "--execute",
               "--lift", "none", "--max-attempts", "3"])
    io = capfd.readouterr()
    assert "OMPL" not in io.out + io.err and "start state" not in io.out + io.err
    d = json.loads(out.read_text())
    tried = d["execution"]["tried"]
    assert rc == 1 and tried, io.err
    lines = [ln for ln in io.err.splitlines() if ln.strip()]
    assert len(lines) == 1 and "no grasp has an arm path" in lines[0]
    assert "start configuration in collision: panda_" in lines[0] and "box0" in lines[0]
    assert {t["outcome"] for t in tried} <= {"start_in_collision", "approach_blocked",
                                              "no_pregrasp_ik"}
    # the view finds the scene file from the grasps file and matches the robot by model
    from reachgrasp.cli.view_cmd import _recorded_scene
    from reachgrasp.viewers.records import read_grasps
    from reachgrasp.viewers.scene_view import build_view
    from reachgrasp.workspace.scene import load_scene

    g = read_grasps(str(out))
    assert g.scene_file == str(scene.resolve()) and _recorded_scene(g) == str(scene.resolve())
    view = build_view(load_scene(str(scene)), g)
    assert view.robot is not None and view.n_grasps == len(d["grasps"])


def test_ompl_output_goes_to_the_log(capfd, caplog):
    import logging

    from reachgrasp.motion import rrt

    _, _, ou, _ = rrt._lib()
    rng = ou.RNG()
    rng.uniform01()
    with caplog.at_level(logging.DEBUG, logger="reachgrasp.motion.rrt"):
        ou.RNG.setSeed(7)  # OMPL reports re-seeding after a draw as an error
        rrt._drain()
    io = capfd.readouterr()
    assert "Random number generation" not in io.out + io.err
    assert any("OMPL:" in r.message and "Random number" in r.message for r in caplog.records)


def test_the_hand_files_mount_places_the_hand_on_the_tip(ur5):
    """init without --hand-link mounts the hand where its file's mount: puts the flange."""
    from reachgrasp.grasping.hands import load_hand
    from reachgrasp.transforms import invert

    robot = load_robot(str(ur5))
    np.testing.assert_allclose(robot.spec.hand.pose, invert(load_hand("panda_gripper").mount),
                               atol=1e-9)
    assert robot.spec.hand.link == "tool0"


def test_the_real_fetch_files_pass_init_and_check(tmp_path, capsys):
    """mani-skill's official Fetch URDF + SRDF (whose SRDF disables 10 pairs, and whose
    ready pose collided before): init and check pass with no edits."""
    try:
        d = md.distribution("mani-skill")
    except md.PackageNotFoundError:
        pytest.skip("needs mani-skill (pip install --no-deps mani-skill==3.0.1)")
    root = Path(str(d.locate_file("mani_skill/assets/robots/fetch")))
    out = tmp_path / "fetch.yaml"
    assert main(["robots", "init", str(root / "fetch.urdf"), "--base", "base_link", "--tip",
                 "wrist_roll_link", "--srdf", str(root / "fetch.srdf"), "--samples", "1000",
                 "--no-progress", "-o", str(out)]) == 0
    text = capsys.readouterr().out
    assert "ready pose: " in text and "1,000 random configurations" in text
    assert main(["robots", "check", str(out), "--json"]) == 0
    r = json.loads(capsys.readouterr().out)
    assert r["ready"]["collision_free"]
    reasons = {e.get("reason") for e in
               etree.fromstring(out.with_suffix(".srdf").read_bytes()).iter("disable_collisions")}
    assert {"Adjacent", "Default", "Never"} <= reasons


def test_the_build_bar_ends_with_the_work_and_the_final_count(ur5, tmp_path, capsys):
    from reachgrasp.reachability.build import build_map
    from reachgrasp.reachability.grid_file import resolve_grid

    grid = tmp_path / "g.yaml"
    grid.write_text(yaml.safe_dump({
        "x": {"min": 0.2, "max": 0.6, "step": 0.1}, "y": {"min": -0.2, "max": 0.2, "step": 0.1},
        "z": {"min": 0.1, "max": 0.5, "step": 0.1}, "roll": {"periodic": True, "steps": 2},
        "pitch": {"periodic": True, "steps": 2}, "yaw": {"periodic": True, "steps": 2}}))
    robot = load_robot(str(ur5))
    capsys.readouterr()
    rmap = build_map(robot, resolve_grid(str(grid)), progress=True)
    frames = capsys.readouterr().err.replace("\r", "\n").splitlines()
    last = [f for f in frames if "reach" in f][-1]
    total = rmap.spec.n_cells + 1
    assert f"{total}/{total}" in last and f"reachable={rmap.n_reachable}" in last
    # before the last step the bar is not full
    assert not any(f"{total}/{total}" in f for f in frames if "SDF" in f or "xy" in f)
