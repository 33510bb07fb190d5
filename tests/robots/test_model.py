"""URDF parsing: chains, joint kinds, mimic joints, SRDF, and one-line errors."""

from __future__ import annotations

import numpy as np
import pytest

from reachgrasp.errors import ModelError
from reachgrasp.robots.kinematics import forward_kinematics
from reachgrasp.robots.model import RobotModel, parse_srdf
from reachgrasp.robots.registry import bundled_names, load_robot

MIMIC_URDF = """<?xml version="1.0"?>
<robot name="toy">
  <link name="base"/><link name="a"/><link name="b"/><link name="c"/><link name="tool"/>
  <joint name="j1" type="revolute"><parent link="base"/><child link="a"/>
    <origin xyz="0 0 0.1"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/>
  </joint>
  <joint name="j2" type="prismatic"><parent link="a"/><child link="b"/>
    <origin xyz="0.2 0 0"/><axis xyz="1 0 0"/><limit lower="0" upper="0.5" effort="1" velocity="1"/>
  </joint>
  <joint name="j3" type="revolute"><parent link="b"/><child link="c"/>
    <origin xyz="0.1 0 0"/><axis xyz="0 1 0"/><limit lower="-2" upper="2" effort="1" velocity="1"/>
    <mimic joint="j1" multiplier="2.0" offset="0.1"/>
  </joint>
  <joint name="jt" type="fixed"><parent link="c"/><child link="tool"/>
    <origin xyz="0 0 0.3"/></joint>
</robot>
"""


def _write(tmp_path, text, name="r.urdf"):
    p = tmp_path / name
    p.write_text(text)
    return p


def test_bundled_robots_load_with_documented_frames():
    assert set(bundled_names()) == {"fetch", "staubli_barrett"}
    f = load_robot("fetch")
    assert f.model.dof == 8 and f.model.joint_names[0] == "torso_lift_joint"
    assert f.model.continuous.sum() == 3
    assert "gripper_link" in f.model.link_names()
    s = load_robot("staubli_barrett")
    assert s.model.dof == 6 and {x.name for x in s.fixtures} >= {"table", "wall_left"}


def test_mimic_and_prismatic_kinematics(tmp_path):
    m = RobotModel.from_urdf(_write(tmp_path, MIMIC_URDF), "base", "tool")
    assert m.joint_names == ["j1", "j2"]  # j3 follows j1
    q = np.array([0.3, 0.2])
    T = forward_kinematics(m, q)
    # Hand-computed: rotate 0.3 about z, move 0.2+0.2 along x, then j3 = 2*0.3+0.1 about y.
    a, b = 0.3, 0.7
    Rz = np.array([[np.cos(a), -np.sin(a), 0], [np.sin(a), np.cos(a), 0], [0, 0, 1]])
    Ry = np.array([[np.cos(b), 0, np.sin(b)], [0, 1, 0], [-np.sin(b), 0, np.cos(b)]])
    p = np.array([0, 0, 0.1]) + Rz @ np.array([0.2 + 0.2 + 0.1, 0, 0]) + Rz @ Ry @ [0, 0, 0.3]
    np.testing.assert_allclose(T[:3, 3], p, atol=1e-12)
    np.testing.assert_allclose(T[:3, :3], Rz @ Ry, atol=1e-12)


@pytest.mark.parametrize("text,match", [
    ("<robot name='x'><link name='a'", "malformed URDF XML"),
    ("<notrobot/>", "root element"),
])
def test_malformed_urdf(tmp_path, text, match):
    with pytest.raises(ModelError, match=match):
        RobotModel.from_urdf(_write(tmp_path, text), "base", "tool")


def test_missing_file_unknown_link_not_connected_no_movable(tmp_path):
    with pytest.raises(ModelError, match="not found"):
        RobotModel.from_urdf(tmp_path / "nope.urdf", "base", "tool")
    p = _write(tmp_path, MIMIC_URDF)
    with pytest.raises(ModelError, match="unknown tip link 'nose'"):
        RobotModel.from_urdf(p, "base", "nose")
    with pytest.raises(ModelError, match="not connected"):
        RobotModel.from_urdf(p, "tool", "base")
    with pytest.raises(ModelError, match="no movable joint"):
        RobotModel.from_urdf(p, "c", "tool")


def test_errors_are_one_line(tmp_path):
    with pytest.raises(ModelError) as e:
        RobotModel.from_urdf(_write(tmp_path, "<robot name='x'><link"), "a", "b")
    assert "\n" not in str(e.value)


def test_srdf_pairs(tmp_path):
    pairs = parse_srdf('<robot name="x"><disable_collisions link1="a" link2="b" reason="Adj"/>'
                       '</robot>')
    assert pairs == {frozenset(("a", "b"))}
    with pytest.raises(ModelError, match="SRDF"):
        parse_srdf("<robot><disable_collisions link1='a'/></robot>")


def test_fixed_joint_links_attach_to_chain_frames(fetch):
    k, off = fetch.model.frame_of("gripper_link")
    assert k == fetch.model.n_frames - 1
    np.testing.assert_allclose(off[:3, 3], [0.16645, 0, 0])
    with pytest.raises(ModelError, match="unknown link"):
        fetch.model.frame_of("nose")


def test_model_hash_changes_with_content(tmp_path):
    a = RobotModel.from_urdf(_write(tmp_path, MIMIC_URDF), "base", "tool")
    b = RobotModel.from_urdf(_write(tmp_path, MIMIC_URDF.replace("0.3", "0.31"), "s.urdf"),
                             "base", "tool")
    assert a.model_hash != b.model_hash
    assert a.model_hash == RobotModel.from_urdf(_write(tmp_path, MIMIC_URDF, "t.urdf"),
                                                "base", "tool").model_hash
