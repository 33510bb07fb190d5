"""``reachgrasp base-map`` and ``plan --scene`` on a scene with a free base, and POST /base."""

from __future__ import annotations

import json

import numpy as np
import pytest
import yaml
from room_helpers import nook

from reachgrasp.cli import main


@pytest.fixture(scope="module")
def room(tmp_path_factory, coarse_reach):
    p = tmp_path_factory.mktemp("room") / "room.yaml"
    p.write_text(yaml.safe_dump(nook(coarse_reach)))
    return p


def test_base_map_writes_a_picture(room, tmp_path, capsys):
    out = tmp_path / "base.png"
    assert main(["base-map", str(room), "-o", str(out), "--step", "0.1"]) == 0
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert "best base" in capsys.readouterr().out


def test_plan_on_a_free_base_scene_gives_world_grasps(room, tmp_path):
    out = tmp_path / "g.json"
    assert main(["plan", "--scene", str(room), "--steps", "1500", "--best", "4",
                 "--candidates", "30", "--quiet", "-o", str(out)]) == 0
    d = json.loads(out.read_text())
    B = np.array(d["base_pose_world"])
    assert d["frame"] == "world" and d["base_poses"][0]["planned"]
    assert B[0, 3] < 2.0 - 0.25  # the nook's free side
    g = d["grasps"][0]
    np.testing.assert_allclose(B @ np.array(g["pose_base"]), g["pose_world"], atol=1e-9)
    assert {"base_pose_world", "pose_world", "pose_robot", "q", "joint_names"} <= set(g)


@pytest.mark.parametrize("over, msg", [
    ({"base": {"region": {"x": [1.85, 2.15], "y": [0.7, 1.3]}}}, "lies inside the table"),
    ({"base": {"region": {"x": [-3.0, -2.0], "y": [-3.0, -2.0]}}}, "out of reach from every"),
    ({"robot": "staubli_barrett"}, "is fixed-base"),
    ({"extra": 1}, "unknown keys: extra"),
])
def test_bad_free_base_scenes_get_one_line(coarse_reach, tmp_path, capsys, over, msg):
    d = nook(coarse_reach)
    d.update(over)
    if over.get("robot") == "staubli_barrett":
        d.pop("reachability")
    p = tmp_path / "bad.yaml"
    p.write_text(yaml.safe_dump(d))
    for argv in (["base-map", str(p), "-o", str(tmp_path / "b.png")],
                 ["plan", "--scene", str(p), "-o", str(tmp_path / "g.json")]):
        assert main(argv) == 2
        err = capsys.readouterr().err
        assert msg in err and err.count("\n") == 1


def test_base_map_refuses_a_fixed_base_scene(tmp_path, capsys):
    assert main(["base-map", "fetch/crowded", "-o", str(tmp_path / "b.png")]) == 2
    assert "has a fixed base" in capsys.readouterr().err


def test_the_service_answers_post_base(room, coarse_reach):
    from reachgrasp.service.client import ServiceError, request
    from reachgrasp.service.server import Background, make_service

    app, _ = make_service("fetch", workers=1, queue=2, warm=False,
                          data_dirs=[room.parent, coarse_reach.parent])
    bg = Background(app)
    t = bg.token
    try:
        d = request(bg.url, "/base", {"scene": str(room), "steps": 1500, "best": 4,
                                      "candidates": 30, "grid_step": 0.1}, token=t)
        assert d["frame"] == "world" and len(d["base_poses"]) >= 1
        assert np.array(d["base_pose_world"])[0, 3] < 2.0 - 0.25
        assert d["service"]["seconds"] > 0
        with pytest.raises(ServiceError, match="has a fixed base"):
            request(bg.url, "/base", {"scene": "fetch/crowded"}, token=t)
        with pytest.raises(ServiceError, match="'grid_step' must be"):
            request(bg.url, "/base", {"scene": str(room), "grid_step": 0}, token=t)
        with pytest.raises(ServiceError, match="'poses' must be an integer"):  # not cut to 2
            request(bg.url, "/base", {"scene": str(room), "poses": 2.5}, token=t)
        with pytest.raises(ServiceError, match="has a free base"):
            request(bg.url, "/plan", {"scene": str(room), "steps": 100}, token=t)
        with pytest.raises(ServiceError, match="401"):  # the front door guards /base too
            request(bg.url, "/base", {"scene": str(room)})
    finally:
        bg.stop()
    # a room outside the allowed folders is refused before it is read
    app, _ = make_service("fetch", workers=1, queue=2, warm=False)
    bg = Background(app)
    try:
        with pytest.raises(ServiceError, match="403"):
            request(bg.url, "/base", {"scene": str(room)}, token=bg.token)
    finally:
        bg.stop()


def test_view_shows_the_scene_from_the_chosen_base(room, tmp_path):
    import argparse

    from reachgrasp.cli.view_cmd import _load
    from reachgrasp.transforms import invert
    from reachgrasp.workspace.scene import load_scene

    out = tmp_path / "g.json"
    assert main(["plan", "--scene", str(room), "--steps", "1000", "--best", "2",
                 "--candidates", "20", "--quiet", "-o", str(out)]) == 0
    d = json.loads(out.read_text())
    B = np.array(d["base_pose_world"])
    args = argparse.Namespace(scene=str(room), grasps=str(out), object=None, execution=None,
                              map=None, select=0)
    view = _load(args)
    obj_world = load_scene(str(room)).object_pose
    np.testing.assert_allclose(view.grasp_poses[0], np.array(d["grasps"][0]["pose_base"]))
    want = (invert(B) @ obj_world)[:3, 3]
    assert np.linalg.norm(view.target - want) < 0.2  # the object's centre, base frame
    with pytest.raises(Exception, match="view it with --grasps"):
        _load(argparse.Namespace(scene=str(room), grasps=None, object=None, execution=None,
                                 map=None, select=0))
