"""The viser app without a browser: the served nodes, selection and path playback."""

from __future__ import annotations

import time
import urllib.request

import numpy as np
import pytest

from reachgrasp.errors import InputError
from reachgrasp.viewers.records import read_execution, read_grasps
from reachgrasp.viewers.scene_view import build_view
from reachgrasp.viewers.viser_app import ViewApp, served_nodes
from reachgrasp.workspace.scene import load_scene


@pytest.fixture()
def app(make_grasps, make_execution):
    data = make_grasps(n=5, reachable=[1, 1, 0, 1, 1])
    ex = read_execution(make_execution(data, [True, False]))
    view = build_view(load_scene("fetch/crowded"), read_grasps(data), ex)
    a = ViewApp(view, host="127.0.0.1", port=0, select=0)
    yield a
    a.close()


def _robot_positions(app):
    return np.array([h.position for h in app._robot])


def test_served_scene_nodes_and_local_binding(app):
    nodes = served_nodes(app.server)
    view = app.view
    robot = {n for n in nodes if n.startswith("/robot/")}
    assert robot == {p.name for p in view.robot.links} and len(robot) == 12
    assert nodes["/object"] == "MeshMessage"
    assert {"/world/table", "/world/obstacles/box0", "/world/obstacles/can1"} <= set(nodes)
    assert sorted(n for n in nodes if n.startswith("/grasps/")) == [
        f"/grasps/{k:03d}" for k in range(5)]
    assert "/selected/approach" in nodes and "/selected/path" in nodes
    assert app.server.get_host() == "127.0.0.1"
    html = urllib.request.urlopen(app.url, timeout=10).read().decode()
    assert "<html" in html.lower()


def test_selection_moves_the_arm(app):
    view = app.view
    at0 = _robot_positions(app)
    np.testing.assert_allclose(at0, view.robot.link_poses(view.arm_q(0)[0])[:, :3, 3],
                               atol=1e-6)
    app.select(3)
    at3 = _robot_positions(app)
    np.testing.assert_allclose(at3, view.robot.link_poses(view.arm_q(3)[0])[:, :3, 3],
                               atol=1e-6)
    assert np.abs(at3 - at0).max() > 0.01
    assert app._grasps[3].opacity is None and app._grasps[0].opacity is not None
    app.select(2)  # unreachable: the arm rests
    np.testing.assert_allclose(_robot_positions(app),
                               view.robot.link_poses(view.robot.rest)[:, :3, 3], atol=1e-6)
    assert "/selected/path" not in served_nodes(app.server)
    with pytest.raises(InputError, match="out of range"):
        app.select(5)


def test_playback_follows_the_planned_path(app):
    view = app.view
    app.select(2)
    assert not app.play()  # no path for this grasp
    app.select(0)
    assert app.play(seconds=0.3)
    app._player.join(timeout=10)
    end = view.robot.link_poses(view.arm_path(0)[-1])[:, :3, 3]
    np.testing.assert_allclose(_robot_positions(app), end, atol=1e-6)
    app.select(1)
    app.play(seconds=5.0)
    time.sleep(0.2)
    app.select(3)  # a new selection stops the playback
    assert app._player is None
    np.testing.assert_allclose(_robot_positions(app),
                               view.robot.link_poses(view.arm_q(3)[0])[:, :3, 3], atol=1e-6)


def test_reload_replaces_the_scene(app, tmp_path):
    from reachgrasp.grasping.hands import load_hand

    hand = load_hand("barrett")
    bare = {"hand": "barrett", "object": {"name": "sphere_r0.05"}, "grasps": [
        {"pose_world": np.eye(4).tolist(), "joints": hand.joint_values(hand.dof_default).tolist(),
         "epsilon": 0.1, "energy": -1.0}]}
    app.load(build_view(None, read_grasps(bare)), 0)
    nodes = served_nodes(app.server)
    assert not any(n.startswith(("/robot", "/world")) for n in nodes)
    assert [n for n in nodes if n.startswith("/grasps/")] == ["/grasps/000"]
    assert "/selected/path" not in nodes
