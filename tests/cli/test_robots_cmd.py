"""`reachgrasp robots` and `reachgrasp ik` as a user calls them."""

from __future__ import annotations

import json

import numpy as np

from reachgrasp.cli import main
from reachgrasp.robots.kinematics import forward_kinematics
from reachgrasp.transforms import pose_to_xyz_rpy


def test_robots_lists_bundled_with_frames(capsys):
    assert main(["robots", "--json"]) == 0
    rows = {r["name"]: r for r in json.loads(capsys.readouterr().out)}
    assert rows["fetch"]["reach_link"] == "wrist_roll_link"
    assert rows["staubli_barrett"]["base"] == "base_link"


def test_ik_json_round_trip(capsys, fetch):
    assert main(["ik", "--robot", "fetch", "--link", "wrist_roll_link", "--xyz", "0.7", "0.1",
                 "0.9", "--rpy", "0", "0.3", "0", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["reachable"] is True
    assert out["joint_names"] == fetch.model.joint_names
    T = forward_kinematics(fetch.model, np.array(out["q"]))
    np.testing.assert_allclose(pose_to_xyz_rpy(T), [0.7, 0.1, 0.9, 0, 0.3, 0], atol=2e-3)
    assert out["position_error_m"] <= 1e-3 and out["rotation_error_rad"] <= 1e-2


def test_ik_unreachable_and_errors(capsys, panda_path):
    assert main(["ik", "--robot", "fetch", "--xyz", "4", "0", "1", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["reachable"] is False
    assert main(["ik", "--robot", "fetch", "--link", "nose", "--xyz", "1", "0", "1"]) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("reachgrasp: error: unknown tip link 'nose'") and "\n" not in err
    assert main(["ik", "--robot", "fetch", "--xyz", "nan", "0", "1"]) == 2
    assert "finite" in capsys.readouterr().err
    assert main(["ik", "--robot", panda_path, "--base", "panda_link0", "--tip", "panda_hand",
                 "--xyz", "0.4", "0.0", "0.5", "--rpy", "3.14159", "0", "0", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["reachable"] is True
