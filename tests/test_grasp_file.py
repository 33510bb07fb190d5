"""The one grasp file reader: format tag, old files, field-by-field checks, the schemas."""

from __future__ import annotations

import json

import jsonschema
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from reachgrasp.errors import FileFormatError, InputError
from reachgrasp.grasp_file import (
    FORMAT,
    VERSION,
    GraspFileError,
    parse_grasps,
    pose_mismatch,
    read_grasp_file,
    schema_path,
)
from reachgrasp.grasping.contacts import Contact
from reachgrasp.grasping.results import Grasp, PlanResult
from reachgrasp.transforms import rpy_to_matrix
from reachgrasp.workspace.results import ScenePlanResult
from reachgrasp.workspace.verify import GraspCheck

NAMES = ["j1", "j2"]


def _pose(xyz=(0.1, 0.2, 0.3), rpy=(0.3, -0.2, 1.0)) -> np.ndarray:
    T = np.eye(4)
    T[:3, :3] = rpy_to_matrix(np.array(rpy))
    T[:3, 3] = xyz
    return T


def _scene_result(n: int = 3) -> ScenePlanResult:
    """A scene planning result as the planner builds it (poses agree with the object)."""
    obj = _pose((0.6, 0.1, 0.7), (0.0, 0.0, 0.4))
    grasps, checks = [], []
    for i in range(n):
        Po = _pose((0.01 * i, 0.0, 0.1), (0.1 * i, 0.2, -0.3))
        grasps.append(Grasp(Po, obj @ Po, np.array([0.04]), np.array([0.03]), np.zeros(2),
                            -1.5 + i, 0.1 * i - 0.05, float("nan"),
                            [Contact(np.zeros(3), np.array([0.0, 0, 1]), "l_finger", 1.0)],
                            terms={"contact": 0.5}))
        checks.append(GraspCheck(_pose(), 1.5 - i, i % 2 == 0,
                                 np.array([0.1, 0.2]) if i % 2 == 0 else None))
    plan = PlanResult(grasps, "fetch_gripper", {"name": "mug"}, 0, 10, 12, 2, 30, 0.1, 0.05, 2,
                      "reachability", {"T0": 1.0}, np.array([np.inf, 1.0]), np.array([1.0]),
                      hand_joint_names=["a", "b"], hand_dof_names=["d"], friction={"x": 1.0})
    return ScenePlanResult(plan, checks, scene="s/one", robot="fetch", reachability_link="w",
                           joint_names=NAMES, object_pose_robot=obj, selection="useful",
                           embedded=True, arm_rule=True, verify_seconds=0.1, embed_seconds=0.2)


def _entry(**over) -> dict:
    d = {"pose_object": np.eye(4).tolist(), "pose_world": np.eye(4).tolist(), "q": [0.1, 0.2],
         "joint_names": NAMES, "pregrasp_dofs": [0.04], "dofs": [0.03], "epsilon": 0.1}
    d.update(over)
    return d


def test_the_writer_stamps_format_and_version_and_the_reader_reads_it_back():
    res = _scene_result()
    d = json.loads(json.dumps(res.to_dict(traces=True), allow_nan=False))
    assert (d["format"], d["format_version"]) == (FORMAT, VERSION) == ("reachgrasp-grasps", 1)
    gf = parse_grasps(d)
    assert gf.format_version == 1 and gf.scene == "s/one" and gf.hand == "fetch_gripper"
    assert gf.object_name == "mug" and gf.joint_names == NAMES
    for g, src, c in zip(gf.grasps, res.grasps, res.checks, strict=True):
        np.testing.assert_array_equal(g.pose_object, src.pose_object)  # bit-identical
        np.testing.assert_array_equal(g.pose_world, src.pose_world)
        np.testing.assert_array_equal(g.pregrasp_dofs, src.pregrasp_dofs)
        assert g.epsilon == src.epsilon and g.volume is None and g.ik_reachable == c.ik_reachable
        assert (g.q is None) == (c.q is None)
    assert pose_mismatch(gf, res.object_pose_robot) is None


def test_old_files_without_a_format_are_read_as_version_0():
    d = _scene_result().to_dict()
    del d["format"], d["format_version"]
    gf = parse_grasps(d)
    assert gf.format_version == 0 and len(gf.grasps) == 3
    assert parse_grasps([np.eye(4).tolist()]).grasps[0].pose_object.shape == (4, 4)


@pytest.mark.parametrize("over, match", [
    ({"format": "reachgrasp-execution"}, "not a grasp file"),
    ({"format_version": 2}, "format_version 2; this reachgrasp reads up to 1"),
    ({"format_version": "1"}, "must be a positive integer"),
    ({"format_version": True}, "must be a positive integer"),
])
def test_other_formats_and_newer_versions_are_refused(over, match):
    d = _scene_result(1).to_dict()
    d.update(over)
    with pytest.raises(FileFormatError, match=match):
        parse_grasps(d)
    with pytest.raises(FileFormatError, match="'format_version' but no 'format'"):
        parse_grasps({"format_version": 1, "grasps": []})


BAD_FIELDS = [
    ("q", "0.1 0.2", "q must be a list of numbers, got a string"),
    ("q", {"j1": 0.1}, "q must be a list of numbers, got a mapping"),
    ("q", [0.1, [0.2, 0.3]], "q must be a list of numbers"),
    ("q", [[0.1, 0.2]], "q must be a list of numbers, got 2 levels"),
    ("q", [[[0.1]], [[0.2]]], "q must be a list of numbers"),
    ("q", [0.1, float("nan")], "q has NaN or infinite values"),
    ("q", [0.1, None], "q must be a list of numbers: it holds non-numbers"),
    ("q", [0.1, 0.2, 0.3], "q: 3 joint values for 2 names"),
    ("q", [True, False], "q must be a list of numbers: it holds non-numbers"),
    ("pregrasp_dofs", {"a": 1}, "pregrasp_dofs must be a list of numbers, got a mapping"),
    ("pregrasp_dofs", [[0.04], 0.03], "pregrasp_dofs must be a list of numbers"),
    ("pregrasp_dofs", [0.04, 0.01], "pregrasp_dofs has 2 values, dofs 1"),
    ("dofs", "0.03", "dofs must be a list of numbers, got a string"),
    ("joint_names", [1, 2], "joint_names must be a list of strings: item 0 is a int"),
    ("joint_names", "j1 j2", "joint_names must be a list of joint names, got a string"),
    ("pose_world", np.diag([1.0, 1, -1, 1]).tolist(), "rigid transform: the rotation is a mirror"),
    ("pose_world", (np.eye(4) * [1.0, 1, 1.01, 1]).tolist(), "the rotation is not orthonormal"),
    ("pose_object", [[1, 0, 0], [0, 1, 0], [0, 0, 1]], "pose_object must be a 4x4 matrix"),
    ("pose_object", [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0]],
     "pose_object must be a matrix (a list of rows of numbers): its rows have different"),
    ("pose_object", {"xyz": [0, 0, 0]}, "pose_object must be a matrix"),
    ("pose_robot", np.where(np.eye(4) > 0, np.nan, 0).tolist(), "has NaN or infinite values"),
    ("pose_world", [[1, 0, 0, 2e3], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]],
     "not a rigid transform: the translation is beyond"),
    ("epsilon", True, "epsilon must be a number, got a boolean"),
    ("epsilon", "0.2", "epsilon must be a number, got a string"),
    ("energy", float("inf"), "energy must be finite"),
    ("ik_reachable", "yes", "ik_reachable must be true, false or null"),
]


@pytest.mark.parametrize("key, value, match", BAD_FIELDS)
def test_every_bad_field_is_one_line_naming_the_grasp_and_the_field(key, value, match):
    d = {"format": FORMAT, "format_version": 1,
         "grasps": [_entry(), _entry(), _entry(**{key: value})]}
    with pytest.raises(GraspFileError) as e:
        parse_grasps(d)
    msg = str(e.value)
    assert msg.startswith(f"grasp 2 {key}") and match in msg and "\n" not in msg, msg
    assert isinstance(e.value, InputError) and isinstance(e.value, FileFormatError)


def test_bad_files_are_one_line_errors(tmp_path):
    p = tmp_path / "g.json"
    with pytest.raises(InputError, match="not found"):
        read_grasp_file(p)
    for text, match in [("[" * 100_000 + "]" * 100_000, "nested too deeply"),
                        ("{not json", "not valid JSON"), ('"grasps"', "expected a JSON object"),
                        ('{"grasps": 3}', "no 'grasps' list")]:
        p.write_text(text)
        with pytest.raises(FileFormatError, match=match) as e:
            read_grasp_file(p)
        assert "\n" not in str(e.value)
    p.write_bytes(b'{"grasps": ["\xff"]}')
    with pytest.raises(FileFormatError, match="not UTF-8"):
        read_grasp_file(p)
    p.write_text(json.dumps({"grasps": [3]}))
    with pytest.raises(GraspFileError, match="grasp 0 is a int, not a grasp"):
        read_grasp_file(p)


def test_a_swapped_pose_object_disagrees_with_the_object_pose():
    res = _scene_result(3)
    d = res.to_dict()
    assert pose_mismatch(parse_grasps(d), res.object_pose_robot) is None
    d["grasps"][0]["pose_object"], d["grasps"][2]["pose_object"] = \
        d["grasps"][2]["pose_object"], d["grasps"][0]["pose_object"]
    why = pose_mismatch(parse_grasps(d), res.object_pose_robot)
    assert why is not None and why.startswith("grasp 0: pose_object and pose_world disagree")
    moved = res.object_pose_robot.copy()
    moved[0, 3] += 0.01
    assert "object_pose_robot is not the scene's" in pose_mismatch(parse_grasps(res.to_dict()),
                                                                   moved)


def test_planned_for_another_scene_or_object_is_refused():
    gf = parse_grasps(_scene_result(1).to_dict())
    gf.check_planned_for(scene="s/one", object="mug", hand="fetch_gripper", robot="fetch")
    with pytest.raises(FileFormatError, match="planned for scene 's/one', not for this "
                                              "scene's 'other' .give --force"):
        gf.check_planned_for(" (give --force)", scene="other")
    with pytest.raises(FileFormatError, match="object 'mug'"):
        gf.check_planned_for(object="ycb:box")
    parse_grasps([np.eye(4).tolist()]).check_planned_for(scene="x", object="y")  # no fields


@settings(max_examples=60, deadline=None)
@given(st.lists(st.floats(-3.2, 3.2), min_size=3, max_size=3),
       st.lists(st.floats(-5, 5), min_size=3, max_size=3), st.booleans())
def test_rigid_poses_pass_bit_identical_and_mirrors_never(rpy, xyz, mirror):
    T = _pose(xyz, rpy)
    if mirror:
        T[:3, 0] *= -1
    d = {"grasps": [{"pose_world": T.tolist()}]}
    if mirror:
        with pytest.raises(GraspFileError,
                           match="grasp 0 pose_world is not a rigid transform: the rotation is"):
            parse_grasps(d)
    else:
        np.testing.assert_array_equal(parse_grasps(d).grasps[0].pose_world, T)


def _validator(name: str) -> jsonschema.Draft202012Validator:
    schema = json.loads(schema_path(name).read_text())
    jsonschema.Draft202012Validator.check_schema(schema)
    return jsonschema.Draft202012Validator(schema)


def test_the_grasps_schema_accepts_what_the_writer_writes_and_refuses_bad_files():
    v = _validator("grasps")
    res = _scene_result()
    for d in (res.to_dict(), res.to_dict(traces=True), res.plan.to_dict()):
        v.validate(json.loads(json.dumps(d, allow_nan=False)))
    d = json.loads(json.dumps(res.to_dict()))
    for bad in ({"format": "x"}, {"format_version": 2}, {"seed": "0"}):
        assert not v.is_valid({**d, **bad})
    d["grasps"][1]["q"] = "0.1"
    assert not v.is_valid(d)
    del d["grasps"][1]["pose_robot"]  # a scene file's grasp needs its check
    d["grasps"][1]["q"] = None
    assert not v.is_valid(d)
    with pytest.raises(InputError, match="no schema"):
        schema_path("scene")
