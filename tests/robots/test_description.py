"""Robot description files: the bundled robots as files, round trips, one-line errors."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from reachgrasp.errors import ModelError
from reachgrasp.robots.description import (
    HandMount,
    description_text,
    load_description,
    parse_group_states,
)
from reachgrasp.robots.registry import BUNDLED, load_robot
from reachgrasp.transforms import pose_from_xyz_rpy, pose_to_xyz_rpy


def test_bundled_robots_are_files_with_unchanged_model_hashes():
    # the cached fetch-paper / staubli maps are keyed by these hashes: they must not move
    assert set(BUNDLED) == {"fetch", "staubli_barrett"}
    for name, prefix in (("fetch", "bad03f9682cb"), ("staubli_barrett", "771718e53d3d")):
        spec = BUNDLED[name]
        assert spec.source.endswith(f"{name}.yaml") and Path(spec.urdf).is_file()
        assert load_robot(name).model.model_hash.startswith(prefix)
    assert BUNDLED["fetch"].hand == HandMount("fetch_gripper", "gripper_link")
    assert BUNDLED["staubli_barrett"].hand.link == "bh_palm_face"
    assert [f["name"] for f in BUNDLED["staubli_barrett"].fixtures][0] == "table"


def test_a_copied_bundled_file_loads_the_same_robot(tmp_path):
    src = Path(BUNDLED["fetch"].source)
    d = yaml.safe_load(src.read_text())
    d["urdf"], d["srdf"] = str(src.parent / d["urdf"]), str(src.parent / d["srdf"])
    (tmp_path / "fetch.yaml").write_text(yaml.safe_dump(d))
    r = load_robot(str(tmp_path / "fetch.yaml"))
    assert r.model.model_hash == load_robot("fetch").model.model_hash
    np.testing.assert_array_equal(r.ready_configuration(),
                                  load_robot("fetch").ready_configuration())


_name = st.text("abcdefghij_", min_size=1, max_size=8)
_num = st.floats(-3.0, 3.0, allow_nan=False).map(lambda v: round(v, 6))
_vec3 = st.lists(_num, min_size=3, max_size=3)


@settings(max_examples=25, deadline=None,
          suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(name=_name, xyz=_vec3, rpy=st.lists(st.floats(-1.5, 1.5).map(lambda v: round(v, 6)),
                                           min_size=3, max_size=3),
       ready=st.dictionaries(st.sampled_from(["panda_joint1", "panda_joint2", "panda_joint7"]),
                             st.floats(-1.0, 1.0).map(lambda v: round(v, 6))),
       margin=st.sampled_from([0.0, 0.005, 0.01, 0.02]), grid=st.sampled_from(
           [None, "test-coarse", {"x": {"min": 0, "max": 1, "step": 0.5},
                                  "y": {"min": 0, "max": 1, "step": 0.5},
                                  "z": {"min": 0, "max": 1, "step": 0.5}}]))
def test_written_file_round_trips_through_load(tmp_path, panda_path, name, xyz, rpy, ready,
                                               margin, grid):
    spec = replace(load_description(_panda_file(tmp_path, panda_path)), name=name,
                   hand=HandMount("panda_gripper", "panda_hand", pose_from_xyz_rpy(xyz, rpy)),
                   tool_offset=pose_from_xyz_rpy(xyz, [0, 0, 0]), ready=ready, margin=margin,
                   grid=grid)
    out = tmp_path / "sub" / "again.yaml"
    out.parent.mkdir(exist_ok=True)
    out.write_text(description_text(spec, out.parent, "a header"))
    back = load_description(out)
    assert replace(back, source=spec.source) == spec  # every compared field
    np.testing.assert_allclose(back.hand.pose, spec.hand.pose, atol=1e-8)
    np.testing.assert_allclose(back.tool_offset, spec.tool_offset, atol=1e-8)
    np.testing.assert_allclose(pose_to_xyz_rpy(back.hand.pose)[:3], xyz, atol=1e-8)


def _panda_file(tmp_path, panda_path, **over) -> Path:
    d = {"name": "panda", "urdf": panda_path, "base": "panda_link0",
         "reach_link": "panda_link8", "tool": "panda_hand",
         "hand": {"name": "panda_gripper", "link": "panda_hand"}}
    d.update(over)
    d = {k: v for k, v in d.items() if v is not None}
    p = tmp_path / "panda.yaml"
    p.write_text(yaml.safe_dump(d))
    return p


@pytest.mark.parametrize(("over", "match"), [
    ({"urdf": "nowhere.urdf"}, "urdf file not found"),
    ({"base": None}, "missing 'base'"),
    ({"reach_link": 3}, "'reach_link' must be a non-empty string"),
    ({"colour": "red"}, "unknown keys: colour"),
    ({"hand": {"name": "panda_gripper", "link": "panda_hand", "xyz": [0, 0]}},
     "hand mount xyz needs 3 numbers"),
    ({"ready": {"panda_joint1": "up"}}, "joint 'panda_joint1' needs a finite number"),
    ({"ready": "home"}, "names an SRDF group_state, but there is no 'srdf'"),
    ({"margin": -1}, "'margin' must be a number"),
    ({"version": 7}, "version 7 is not supported"),
    ({"fixtures": {"type": "box"}}, "'fixtures' must be a list"),
])
def test_bad_files_give_one_line_errors(tmp_path, panda_path, over, match):
    with pytest.raises(ModelError, match=match) as e:
        load_description(_panda_file(tmp_path, panda_path, **over))
    assert "\n" not in str(e.value) and str(e.value).startswith("robot file ")


@pytest.mark.parametrize(("over", "match"), [
    ({"reach_link": "panda_nose"}, "unknown tip link 'panda_nose'"),
    ({"base": "world"}, "unknown base link 'world'"),
    ({"tool": "tcp"}, "unknown tool link 'tcp'"),
    ({"hand": {"name": "panda_gripper", "link": "flange"}}, "unknown hand link 'flange'"),
    ({"ready": {"elbow": 0.1}}, "ready pose names unknown joint 'elbow'"),
    ({"fixtures": [{"type": "cube"}]}, "fixture: unknown shape type 'cube'"),
])
def test_links_and_joints_are_checked_on_load(tmp_path, panda_path, over, match):
    p = _panda_file(tmp_path, panda_path, **over)
    with pytest.raises(ModelError, match=match) as e:
        load_robot(str(p))
    assert "\n" not in str(e.value) and str(p) in str(e.value)


def test_ready_pose_from_srdf_group_state(tmp_path, panda_path):
    srdf = tmp_path / "panda.srdf"
    srdf.write_text('<robot name="panda"><group_state name="ready" group="arm">'
                    '<joint name="panda_joint4" value="-2.0"/>'
                    '<joint name="panda_joint6" value="1.9"/></group_state>'
                    '<disable_collisions link1="panda_link5" link2="panda_link7"/></robot>')
    assert parse_group_states(srdf.read_text()) == {"ready": {"panda_joint4": -2.0,
                                                             "panda_joint6": 1.9}}
    r = load_robot(str(_panda_file(tmp_path, panda_path, srdf="panda.srdf", ready="ready")))
    q = r.ready_configuration()
    assert q[3] == -2.0 and q[5] == 1.9 and q[0] == 0.0
    assert frozenset(("panda_link5", "panda_link7")) in r.model.disabled_pairs
    with pytest.raises(ModelError, match="SRDF has no group_state 'home'"):
        load_description(_panda_file(tmp_path, panda_path, srdf="panda.srdf", ready="home"))
