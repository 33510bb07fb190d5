"""`reachgrasp plan --scene` and `reachgrasp rank`."""

from __future__ import annotations

import json

import numpy as np
from scene_helpers import scene_file

from reachgrasp.cli import main


def test_plan_and_rank_cli(tmp_path, coarse_reach, capsys):
    scene = scene_file(tmp_path, coarse_reach)
    out = tmp_path / "grasps.json"
    assert main(["plan", "--scene", str(scene), "--steps", "1500", "--seed", "0",
                 "-o", str(out), "--quiet"]) == 0
    d = json.loads(out.read_text())
    assert d["energy"] == "reachability" and d["scene"] == "test/one"
    assert d["selection"] == "useful"
    useful = [g["ik_reachable"] and g["epsilon"] > 0 for g in d["grasps"]]
    assert useful == sorted(useful, reverse=True)  # useful grasps first
    assert d["first_useful_rank"] == (useful.index(True) + 1 if any(useful) else None)
    assert d["hand_joint_names"][0] == "r_gripper_finger_joint"
    assert d["hand_dof_names"] == ["fingers"] and d["object"]["surface"] == "shape"
    assert d["friction"]["r_gripper_finger_link"] == 1.0
    g = d["grasps"][0]
    for key in ("pose_robot", "sdf", "ik_reachable", "q", "joint_names", "pose_object",
                "closing", "surface"):
        assert key in g
    assert len(g["joints"]) == len(d["hand_joint_names"])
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


def test_cli_plan_writes_json(tmp_path):
    out = tmp_path / "g.json"
    png = tmp_path / "e.png"
    rc = main(["plan", "--hand", "fetch_gripper", "--object", "cylinder:0.03:0.15",
               "--steps", "600", "--seed", "2", "-o", str(out), "--plot-energy", str(png),
               "--quiet"])
    assert rc == 0 and png.stat().st_size > 1000
    d = json.loads(out.read_text())
    assert d["steps"] == 600 and d["seed"] == 2 and d["hand"] == "fetch_gripper"
    assert set(d["object"]) >= {"name", "center_of_mass", "max_radius"}
    assert d["seconds"] > 0
    g = d["grasps"][0]
    assert np.array(g["pose_object"]).shape == (4, 4)
    assert {"dofs", "energy", "epsilon", "volume", "contacts"} <= set(g)
    for c in g["contacts"]:
        assert set(c) >= {"point", "normal", "link", "mu"}
    assert not list(tmp_path.glob(".*.tmp"))  # atomic write leaves no temp file


def test_cli_errors_are_one_line(capsys):
    assert main(["plan", "--hand", "nope", "--object", "mug", "-o", "/tmp/x.json"]) == 2
    err = capsys.readouterr().err
    assert err.startswith("reachgrasp: error:") and err.count("\n") == 1
    assert main(["plan", "--object", "cylinder:x:1", "-o", "/tmp/x.json"]) == 2
    assert main(["plan", "--object", "mug", "--steps", "0"]) == 2


def test_cli_rejects_negative_restarts(capsys):
    assert main(["plan", "--object", "mug", "--restarts", "-3"]) == 2
    assert "must not be negative" in capsys.readouterr().err
