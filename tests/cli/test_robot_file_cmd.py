"""`reachgrasp robots init / check` and `reach build` with a robot file, as a user calls them."""

from __future__ import annotations

import json

import yaml

from reachgrasp.cli import main
from reachgrasp.reachability.storage import load
from reachgrasp.robots.registry import load_robot


def test_init_then_check_then_ik(tmp_path, panda_path, capsys):
    out = tmp_path / "panda.yaml"
    args = ["robots", "init", panda_path, "--base", "panda_link0", "--tip", "panda_link8",
            "--hand", "panda_gripper", "--hand-link", "panda_hand", "-o", str(out)]
    assert main(args) == 0
    assert main(args) == 2 and "exists" in capsys.readouterr().err  # no silent overwrite
    d = yaml.safe_load(out.read_text())
    assert d["format"] == "reachgrasp-robot" and d["reach_link"] == "panda_link8"
    robot = load_robot(str(out))
    assert robot.model.tip == "panda_link8" and robot.spec.hand.hand == "panda_gripper"
    assert main(["robots", "check", str(out), "--json"]) == 0
    r = json.loads(capsys.readouterr().out)
    assert r["chain"][0] == "panda_link0" and r["chain"][-1] == "panda_link8"
    assert [j["name"] for j in r["joints"]] == robot.model.joint_names
    assert r["collision_pairs"]["checked"] == len(robot.collision.link_pairs)
    assert r["grid"]["source"] == "derived from reach" and r["grid"]["cells"] > 0
    assert main(["ik", "--robot", str(out), "--xyz", "0.4", "0.0", "0.5", "--rpy", "3.14159",
                 "0", "0", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["reachable"] is True


def test_bad_files_are_one_line_errors(tmp_path, panda_path, capsys):
    bad = tmp_path / "bad.yaml"
    for text, match in ((f"urdf: {panda_path}\nbase: panda_link0\nreach_link: nose\n",
                         "unknown tip link 'nose'"),
                        ("urdf: none.urdf\nbase: a\nreach_link: b\n", "urdf file not found"),
                        ("urdf: [1\n", "not valid YAML")):
        bad.write_text(text)
        assert main(["robots", "check", str(bad)]) == 2
        err = capsys.readouterr().err.strip()
        assert match in err and "\n" not in err
    assert main(["robots", "init", panda_path, "--base", "panda_link0", "--tip", "nose",
                 "-o", str(tmp_path / "x.yaml")]) == 2
    assert "unknown tip link 'nose'" in capsys.readouterr().err


def test_reach_build_with_robot_file_and_command_line_grid(tmp_path, panda_path, capsys):
    robot = tmp_path / "panda.yaml"
    assert main(["robots", "init", panda_path, "--base", "panda_link0", "--tip", "panda_link8",
                 "-o", str(robot)]) == 0
    capsys.readouterr()
    out, grid = tmp_path / "tiny.reach", tmp_path / "tiny-grid.yaml"
    assert main(["reach", "build", "--robot", str(robot), "--bounds", "0.3", "0.5", "-0.1",
                 "0.1", "0.3", "0.5", "--step", "0.1", "--angles", "1", "2", "2",
                 "--save-grid", str(grid), "-o", str(out), "--no-progress", "--json"]) == 0
    s = json.loads(capsys.readouterr().out)
    assert s["cells"] == 2 * 2 * 2 * 1 * 2 * 2 and s["grid"].startswith("grid-")
    m = load(out)
    assert (m.spec.frame, m.spec.link) == ("panda_link0", "panda_link8")
    assert m.model_hash == load_robot(str(robot)).model.model_hash
    assert yaml.safe_load(grid.read_text())["x"] == {"min": 0.3, "max": 0.5, "step": 0.1}
    # the same URDF without a robot file: --tip, --srdf and the saved grid file
    srdf = tmp_path / "p.srdf"
    srdf.write_text('<robot name="p"><disable_collisions link1="panda_link5" '
                    'link2="panda_link7"/></robot>')
    assert main(["reach", "build", "--robot", panda_path, "--base", "panda_link0", "--tip",
                 "panda_link8", "--srdf", str(srdf), "--grid", str(grid), "-o",
                 str(tmp_path / "b.reach"), "--no-progress", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["grid"] == s["grid"]
    # a preset is bounds and steps only: it works for the Panda (it used to fix Fetch's links)
    assert main(["reach", "build", "--robot", str(robot), "--grid", "test-coarse",
                 "--bounds", "0.2", "0.4", "0", "0.2", "0.4", "0.6", "-o",
                 str(tmp_path / "c.reach"), "--no-progress", "--json"]) == 0
    assert "grid" in json.loads(capsys.readouterr().out)


def test_a_ready_pose_in_collision_fails_the_check(tmp_path, panda_path, capsys):
    """A small fixture box at the elbow of the ready pose: the check reports the pair and
    exits 1, in text and in JSON."""
    from reachgrasp.robots.kinematics import forward_kinematics

    out = tmp_path / "panda.yaml"
    assert main(["robots", "init", panda_path, "--base", "panda_link0", "--tip", "panda_link8",
                 "--samples", "500", "--no-progress", "-o", str(out)]) == 0
    robot = load_robot(str(out))
    elbow = forward_kinematics(robot.model, robot.ready_configuration(), link="panda_link4")
    d = yaml.safe_load(out.read_text())
    d["fixtures"] = [{"type": "box", "name": "crate", "size": [0.1, 0.1, 0.1],
                      "xyz": [float(v) for v in elbow[:3, 3]]}]  # where the arm's elbow is
    out.write_text(yaml.safe_dump(d))
    capsys.readouterr()
    assert main(["robots", "check", str(out), "--json"]) == 1
    io = capsys.readouterr()
    r = json.loads(io.out)
    assert not r["ready"]["collision_free"]
    assert any("fixture:crate" in p for p in r["ready"]["colliding_pairs"])
    assert "ready pose of 'panda' is in collision" in io.err and io.err.count("\n") == 1
    assert main(["robots", "check", str(out)]) == 1
    io = capsys.readouterr()
    assert "IN COLLISION" in io.out and "fixture:crate" in io.err


def test_files_that_are_not_text_are_one_line_errors(tmp_path, capsys):
    bad = tmp_path / "bad.yaml"
    bad.write_bytes(b"\xff\xfe\x00\x81 binary")
    for argv in (["robots", "check", str(bad)],
                 ["reach", "build", "--grid", str(bad), "-o", str(tmp_path / "m.reach")]):
        assert main(argv) == 2
        err = capsys.readouterr().err.strip()
        assert "not valid YAML" in err and str(bad) in err and "\n" not in err
