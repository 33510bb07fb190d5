"""A third-party robot through the whole pipeline, as a user runs it: the Franka Panda of
pybullet_data (meshes unchanged) with the bundled panda_gripper hand. Robot file by
``robots init``, a small map by ``reach build``, grasps by ``plan --scene``; every returned
grasp is then checked by IK in the full scene."""

from __future__ import annotations

import json

import numpy as np
import yaml

from reachgrasp.cli import main
from reachgrasp.robots.kinematics import forward_kinematics
from reachgrasp.workspace.prepare import prepare
from reachgrasp.workspace.scene import load_scene

COARSE = {"x": {"min": 0.2, "max": 0.9, "step": 0.1}, "y": {"min": -0.4, "max": 0.4, "step": 0.1},
          "z": {"min": 0.2, "max": 0.9, "step": 0.1}, "roll": {"periodic": True, "steps": 2},
          "pitch": {"periodic": True, "steps": 4}, "yaw": {"periodic": True, "steps": 4}}


def test_panda_end_to_end(tmp_path, panda_path, capsys):
    robot = tmp_path / "panda.yaml"
    assert main(["robots", "init", panda_path, "--base", "panda_link0", "--tip", "panda_link8",
                 "--hand", "panda_gripper", "--hand-link", "panda_hand", "-o",
                 str(robot)]) == 0
    d = yaml.safe_load(robot.read_text())
    d["fixtures"] = [{"type": "box", "name": "floor", "size": [2, 2, 0.1],
                      "xyz": [0, 0, -0.05]}]
    robot.write_text(yaml.safe_dump(d))
    (tmp_path / "coarse.yaml").write_text(yaml.safe_dump(COARSE))
    capsys.readouterr()
    assert main(["robots", "check", str(robot), "--json"]) == 0
    check = json.loads(capsys.readouterr().out)
    assert check["dof"] == 7 and check["hand"]["link"] == "panda_hand"
    assert check["ready"]["collision_free"]

    reach = tmp_path / "panda.reach"
    assert main(["reach", "build", "--robot", str(robot), "--grid", str(tmp_path / "coarse.yaml"),
                 "-o", str(reach), "--no-progress", "--json"]) == 0
    built = json.loads(capsys.readouterr().out)
    assert built["robot"] == "panda" and built["cells"] == 7 * 8 * 7 * 2 * 4 * 4
    assert 0.3 < built["reachable"] / built["cells"] < 0.95

    scene = tmp_path / "scene.yaml"
    scene.write_text(yaml.safe_dump({
        "name": "panda/table", "robot": "panda.yaml", "reachability": "panda.reach",
        "object": {"spec": "cylinder:0.03:0.2", "xyz": [0.55, 0.0, 0.3]},
        "table": {"type": "box", "size": [0.4, 0.6, 0.3], "xyz": [0.6, 0.0, 0.15]},
        "obstacles": [{"type": "box", "name": "box0", "size": [0.06, 0.06, 0.2],
                       "xyz": [0.55, 0.18, 0.4]}]}))
    out = tmp_path / "grasps.json"
    assert main(["plan", "--scene", str(scene), "--steps", "3000", "--best", "5",
                 "--restarts", "1", "--seed", "0", "-o", str(out), "--quiet"]) == 0
    res = json.loads(out.read_text())
    assert res["robot"] == "panda" and res["hand"] == "panda_gripper"
    assert res["useful_fraction"] > 0

    # every returned grasp, checked by IK in the full scene (arm against table, obstacle and
    # object, self-collision, the floor fixture)
    ps = prepare(load_scene(str(scene)))
    m = ps.robot.model
    assert res["grasps"][0]["joint_names"] == m.joint_names
    poses = np.array([g["pose_robot"] for g in res["grasps"]])
    again = ps.solver().solve(poses, seed=7)
    for i, g in enumerate(res["grasps"]):
        assert bool(again.success[i]) == g["ik_reachable"]
        if not g["ik_reachable"]:
            continue
        for q in (np.array(g["q"]), again.q[i]):
            assert m.within_limits(q) and not ps.collision.in_collision(q)
            np.testing.assert_allclose(forward_kinematics(m, q)[:3, 3], poses[i][:3, 3],
                                       atol=2e-3)
        # the hand sits where the robot file mounts it: on panda_hand
        hand = forward_kinematics(m, np.array(g["q"]), link="panda_hand")
        np.testing.assert_allclose(hand[:3, 3], np.array(g["pose_world"])[:3, 3], atol=3e-3)
