"""The URDF reader against yourdfpy (an independent parser) and trimesh, and its errors."""

from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from reachgrasp.errors import ModelError
from reachgrasp.robots.urdf import origin_matrix, parse_urdf

DATA = Path(__file__).parents[2] / "src" / "reachgrasp" / "robots" / "data"


def _urdfs() -> list[Path]:
    files = sorted(DATA.glob("*.urdf"))
    try:
        import pybullet_data
    except ImportError:
        return files
    root = Path(pybullet_data.getDataPath())
    return files + [root / p for p in ("franka_panda/panda.urdf", "kuka_iiwa/model.urdf",
                                       "xarm/xarm6_robot.urdf", "r2d2.urdf",
                                       "kuka_iiwa/model_free_base.urdf")]


def _same(a, b) -> bool:
    if a is None or b is None:
        return a is None and b is None
    a, b = np.asarray(a, float), np.asarray(b, float)
    return a.shape == b.shape and a.tobytes() == b.tobytes()


@pytest.mark.parametrize("path", _urdfs(), ids=lambda p: p.name)
def test_reads_what_yourdfpy_reads(path):
    yourdfpy = pytest.importorskip("yourdfpy")
    from lxml import etree

    text = path.read_text()
    ref = yourdfpy.URDF._parse_robot(xml_element=etree.fromstring(text.encode()))
    ours = parse_urdf(text)
    assert [lk.name for lk in ours.links] == [lk.name for lk in ref.links]
    for lo, lr in zip(ours.links, ref.links, strict=True):
        assert len(lo.collisions) == len(lr.collisions), lo.name
        for co, cr in zip(lo.collisions, lr.collisions, strict=True):
            assert _same(co.origin, cr.origin), lo.name
            g, h = co.geometry, cr.geometry
            if h.box is not None:
                assert _same(g.box, h.box.size)
            elif h.cylinder is not None:
                assert g.cylinder == (h.cylinder.radius, h.cylinder.length)
            elif h.sphere is not None:
                assert g.sphere == h.sphere.radius
            else:
                assert g.mesh.filename == h.mesh.filename and _same(g.mesh.scale, h.mesh.scale)
    for jo, jr in zip(ours.joints, ref.joints, strict=True):
        assert (jo.name, jo.type, jo.parent, jo.child) == (jr.name, jr.type, jr.parent, jr.child)
        assert _same(jo.origin, jr.origin) and _same(jo.axis, jr.axis), jo.name
        assert (jo.limit is None) == (jr.limit is None)
        if jo.limit is not None:
            assert (jo.limit.lower, jo.limit.upper) == (jr.limit.lower, jr.limit.upper)
        assert (jo.mimic is None) == (jr.mimic is None)
        if jo.mimic is not None:
            assert (jo.mimic.joint, jo.mimic.multiplier, jo.mimic.offset) == \
                (jr.mimic.joint, jr.mimic.multiplier, jr.mimic.offset)


_angle = st.floats(-7.0, 7.0, allow_nan=False)
_coord = st.floats(-5.0, 5.0, allow_nan=False)


@settings(max_examples=200, deadline=None)
@given(st.tuples(_coord, _coord, _coord), st.tuples(_angle, _angle, _angle))
def test_origin_is_fixed_axis_rpy_bit_for_bit(xyz, rpy):
    from trimesh.transformations import compose_matrix

    M = origin_matrix(np.array(xyz), np.array(rpy))
    ref = compose_matrix(translate=np.array(xyz), angles=np.array(rpy))
    assert M.tobytes() == ref.tobytes()
    r, p, y = rpy

    def rot(axis, a):
        c, s = np.cos(a), np.sin(a)
        i, j = [k for k in range(3) if k != axis]
        R = np.eye(3)
        R[i, i], R[i, j], R[j, i], R[j, j] = c, -s, s, c
        return R

    np.testing.assert_allclose(M[:3, :3], rot(2, y) @ rot(1, -p) @ rot(0, r), atol=1e-12)
    np.testing.assert_array_equal(M[:3, 3], xyz)


_LINK = "<link name='a'/><link name='b'/>"


@pytest.mark.parametrize("body,match", [
    ("<link/>", "a <link> has no 'name'"),
    ("<link name='a'><collision/></link>", "link 'a': <collision> has no <geometry>"),
    ("<link name='a'><collision><geometry><!-- x --></geometry></collision></link>",
     "<geometry> is empty"),
    ("<link name='a'><collision><geometry><cone/></geometry></collision></link>",
     "unknown geometry <cone>"),
    ("<link name='a'><collision><geometry><box size='1 x 1'/></geometry></collision></link>",
     "link 'a' box size: '1 x 1' is not a list of numbers"),
    ("<link name='a'><collision><geometry><cylinder radius='1'/></geometry></collision>"
     "</link>", "<cylinder> needs radius and length"),
    ("<link name='a'><collision><geometry><mesh/></geometry></collision></link>",
     "<mesh> has no 'filename'"),
    (_LINK + "<joint name='j' type='fixed'><child link='b'/></joint>",
     "joint 'j' has no <parent link=...>"),
    (_LINK + "<joint name='j' type='fixed'><parent link='a'/><child link='b'/>"
     "<origin rpy='0 1.5 0 0'/></joint>", "joint 'j': origin xyz and rpy need 3 numbers"),
    (_LINK + "<joint name='j' type='revolute'><parent link='a'/><child link='b'/>"
     "<limit lower='low' upper='1'/></joint>", "joint 'j': lower='low' is not a number"),
])
def test_malformed_elements_are_named_in_one_line(body, match):
    with pytest.raises(ModelError, match=match) as e:
        parse_urdf(f"<robot name='r'>{body}</robot>")
    assert "\n" not in str(e.value)


def test_defaults_of_absent_elements():
    r = parse_urdf("<robot name='r'><link name='a'/><link name='b'/><joint name='j' "
                   "type='revolute'><parent link='a'/><child link='b'/>"
                   "<mimic joint='k'/></joint></robot>")
    j = r.joints[0]
    assert j.origin is None and j.limit is None
    np.testing.assert_array_equal(j.axis, [1, 0, 0])
    assert (j.mimic.joint, j.mimic.multiplier, j.mimic.offset) == ("k", 1.0, 0.0)


def test_a_primitive_robot_loads_without_trimesh_or_yourdfpy():
    """The command line's start-up path: a URDF of primitives needs neither library."""
    import subprocess
    import sys

    code = ("import sys; from reachgrasp.robots.registry import load_robot; "
            "r = load_robot('fetch'); r.collision; "
            "print(sorted(m for m in ('trimesh', 'yourdfpy', 'scipy.spatial') "
            "if m in sys.modules))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True)
    assert out.stdout.strip() == "[]"
