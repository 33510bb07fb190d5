"""`reachgrasp execute` and `reachgrasp plan --scene --execute`."""

from __future__ import annotations

import json

import numpy as np
import pytest
from execution_helpers import grasp_entry, grasps_file, side_pose
from scene_helpers import scene_file

from reachgrasp.cli import main
from reachgrasp.workspace.prepare import prepare
from reachgrasp.workspace.scene import load_scene


@pytest.fixture(scope="module")
def setup(tmp_path_factory, coarse_reach):
    d = tmp_path_factory.mktemp("cli-exec")
    scene = scene_file(d, coarse_reach)
    ps = prepare(load_scene(str(scene)), arm_rule=False)
    return d, scene, ps


def _schema(name: str):
    import jsonschema

    from reachgrasp.grasp_file import schema_path

    return jsonschema.Draft202012Validator(json.loads(schema_path(name).read_text()))


def _write(path, data) -> str:
    path.write_text(json.dumps(data))
    return str(path)


def test_execute_writes_tried_and_summary(setup, capsys):
    d, scene, ps = setup
    g = _write(d / "g.json", grasps_file(ps, [grasp_entry(ps, side_pose(dz=-0.08)),
                                              grasp_entry(ps, side_pose())]))
    out = d / "run.json"
    assert main(["execute", "--scene", str(scene), "--grasps", g, "--time-limit", "2",
                 "-o", str(out), "--json"]) == 0
    printed = json.loads(capsys.readouterr().out)
    r = json.loads(out.read_text())
    assert printed == r
    _schema("run").validate(r)
    assert (r["attempts"], r["first_valid"], r["lift_success"]) == (2, 1, True)
    assert r["scene"] == "test/one" and r["lift_level"] == "hand"
    assert [t["planned"] for t in r["tried"]] == [False, True]
    assert r["tried"][1]["object_drop_m"] < 0.02 and r["tried"][0]["lift_success"] is None
    # the scene defaults to the one named in the grasps file only when it can be loaded
    assert main(["execute", "--grasps", g, "-o", str(out)]) == 2
    assert "test/one" in capsys.readouterr().err


def _one_line_error(capsys, *pieces: str) -> None:
    err = capsys.readouterr().err
    assert err.startswith("reachgrasp: error:") and err.count("\n") == 1, err
    for p in pieces:
        assert p in err


def test_execute_bad_input_is_a_one_line_error(setup, capsys):
    d, scene, ps = setup
    good = grasp_entry(ps, side_pose())
    cases = [(grasps_file(ps, [good], scene="fetch/crowded"), ["scene 'fetch/crowded'"]),
             (grasps_file(ps, [good], robot="staubli_barrett"), ["robot 'staubli_barrett'"]),
             (grasps_file(ps, [{k: v for k, v in good.items() if k != "q"}]),
              ["grasp 0 has no 'q'"])]
    for k, (data, pieces) in enumerate(cases):
        g = _write(d / f"bad{k}.json", data)
        assert main(["execute", "--scene", str(scene), "--grasps", g,
                     "-o", str(d / "x.json")]) == 2
        _one_line_error(capsys, *pieces)
    (d / "junk.json").write_text("{not json")
    assert main(["execute", "--scene", str(scene), "--grasps", str(d / "junk.json")]) == 2
    _one_line_error(capsys, "is not valid JSON")
    assert main(["execute", "--scene", str(scene), "--grasps", str(d / "none.json")]) == 2
    _one_line_error(capsys, "not found")
    assert not (d / "x.json").exists()


def test_plan_execute_adds_the_execution(setup, capsys):
    d, scene, ps = setup
    out = d / "planned.json"
    assert main(["plan", "--scene", str(scene), "--steps", "1500", "--seed", "0",
                 "--execute", "--lift", "hand", "--max-attempts", "4", "-o", str(out)]) == 0
    printed = capsys.readouterr().out
    r = json.loads(out.read_text())
    ex = r["execution"]
    _schema("grasps").validate(r)  # what the writer writes, with a real plan
    _schema("run").validate(ex)
    assert (r["format"], r["format_version"]) == ("reachgrasp-grasps", 1)
    assert len(r["grasps"]) >= 1 and 1 <= ex["attempts"] <= 4
    assert ex["scene"] == r["scene"] == "test/one"
    tried = ex["tried"]
    assert [t["attempt"] for t in tried] == list(range(1, len(tried) + 1))
    assert [t["grasp_index"] for t in tried] == list(range(len(tried)))
    assert all(not t["planned"] for t in tried[:-1])
    if ex["first_valid"] is None:
        assert not tried[-1]["planned"] and ex["lift_success"] is False
    else:
        assert ex["first_valid"] == len(tried) - 1 and tried[-1]["planned"]
        assert ex["lift_success"] == tried[-1]["lift_success"]
        assert len(tried[-1]["path"][0]) == len(r["joint_names"])
    assert f"{ex['attempts']} attempt" in printed
    assert main(["plan", "--object", "mug", "--execute"]) == 2
    _one_line_error(capsys, "only apply with --scene")


def test_bad_grasp_fields_are_refused_before_any_work(setup, capsys):
    d, scene, ps = setup
    good = grasp_entry(ps, side_pose())
    mirrored = dict(good, pose_world=(ps.scene.object_pose @ side_pose()
                                      @ np.diag([1.0, -1.0, 1.0, 1.0])).tolist())
    cases = [({"q": "0 0 0"}, "grasp 1 q must be a list of numbers, got a string"),
             ({"q": {"a": 1}}, "grasp 1 q must be a list of numbers, got a mapping"),
             ({"q": [0.1, [0.2]]}, "grasp 1 q must be a list of numbers"),
             ({"pregrasp_dofs": {"a": 1}}, "grasp 1 pregrasp_dofs must be a list of numbers"),
             ({"pregrasp_dofs": [[0.05], 0.1]}, "grasp 1 pregrasp_dofs must be a list"),
             ({"joint_names": list(range(8))}, "grasp 1 joint_names must be a list of strings"),
             ({"q": [float("nan")] * 8}, "grasp 1 q has NaN"),
             ({"q": [0.0] * 3}, "grasp 1 q: 3 joint values for 8 names"),
             (mirrored, "grasp 1 pose_world is not a rigid transform: the rotation")]
    for k, (over, piece) in enumerate(cases):
        g = _write(d / f"field{k}.json", grasps_file(ps, [good, dict(good, **over)]))
        assert main(["execute", "--scene", str(scene), "--grasps", g,
                     "-o", str(d / "y.json")]) == 2
        _one_line_error(capsys, piece)
    assert not (d / "y.json").exists()


def test_a_swapped_pose_object_is_refused(setup, capsys):
    d, scene, ps = setup
    a, b = grasp_entry(ps, side_pose(dz=-0.08)), grasp_entry(ps, side_pose())
    a["pose_object"], b["pose_object"] = b["pose_object"], a["pose_object"]
    g = _write(d / "swapped.json", grasps_file(ps, [a, b]))
    assert main(["execute", "--scene", str(scene), "--grasps", g, "-o", str(d / "z.json")]) == 2
    _one_line_error(capsys, "grasp 0: pose_object and pose_world disagree with the object pose",
                    "scene 'test/one'")
    moved = grasps_file(ps, [grasp_entry(ps, side_pose())],
                        object_pose_robot=(ps.scene.object_pose + np.eye(4) * 0).tolist())
    moved["object_pose_robot"][0][3] += 0.05
    g = _write(d / "moved.json", moved)
    assert main(["execute", "--scene", str(scene), "--grasps", g, "-o", str(d / "z.json")]) == 2
    _one_line_error(capsys, "object_pose_robot is not the scene's object pose")


def test_the_output_folder_is_checked_first(setup, capsys):
    d, scene, _ = setup
    # a missing grasps file would fail too: the output is checked before anything is read
    assert main(["execute", "--scene", str(scene), "--grasps", str(d / "none.json"),
                 "-o", str(d / "no" / "such" / "run.json")]) == 2
    _one_line_error(capsys, "its folder", "does not exist")


def test_rank_refuses_grasps_of_another_scene_or_object_unless_forced(setup, capsys):
    d, scene, ps = setup
    entry = grasp_entry(ps, side_pose())
    out = d / "ranked.json"
    for k, (over, piece) in enumerate([({"scene": "fetch/crowded"}, "scene 'fetch/crowded'"),
                                       ({"object": {"name": "mug"}}, "object 'mug'"),
                                       ({"hand": "barrett"}, "hand 'barrett'")]):
        g = _write(d / f"other{k}.json", grasps_file(ps, [entry], **over))
        assert main(["rank", g, "--scene", str(scene), "-o", str(out), "--quiet"]) == 2
        _one_line_error(capsys, piece, "give --force to rank them anyway")
        assert not out.exists()
    assert main(["rank", g, "--scene", str(scene), "-o", str(out), "--quiet", "--force"]) == 0
    assert len(json.loads(out.read_text())["grasps"]) == 1
    same = _write(d / "same.json", grasps_file(ps, [entry], object={"name": ps.obj.name}))
    assert main(["rank", same, "--scene", str(scene), "-o", str(out), "--quiet"]) == 0
