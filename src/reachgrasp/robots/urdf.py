"""A small URDF reader: the links' collision geometry and the joints, nothing else.

Reads what :class:`~reachgrasp.robots.model.RobotModel` needs from a URDF text (the
``<link>`` elements with their ``<collision>`` shapes and the ``<joint>`` elements with
origin, axis, limits and mimic) into plain dataclasses; visuals, inertia, materials and
transmissions are skipped. Origins are 4x4 poses in the parent frame (metres, radians;
``rpy`` is roll about x, then pitch about y, then yaw about z, in the fixed frame), built
with the same operations as trimesh's ``compose_matrix`` so that they agree bit for bit
with yourdfpy's reading of the same file. Every failure is a one-line
:class:`~reachgrasp.errors.ModelError` that names the element.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from reachgrasp.errors import ModelError

__all__ = ["UrdfRobot", "UrdfLink", "UrdfJoint", "UrdfCollision", "UrdfGeometry",
           "UrdfLimit", "UrdfMimic", "UrdfMeshRef", "parse_urdf", "origin_matrix"]


@dataclass(frozen=True)
class UrdfMeshRef:
    """A ``<mesh>``: its ``filename`` as written, and ``scale`` (None, a float or (3,))."""

    filename: str
    scale: float | np.ndarray | None = None


@dataclass(frozen=True)
class UrdfGeometry:
    """One ``<geometry>``: exactly one of the four fields is set (sizes in metres)."""

    box: np.ndarray | None = None  # full edge lengths (3,)
    cylinder: tuple[float, float] | None = None  # (radius, length)
    sphere: float | None = None  # radius
    mesh: UrdfMeshRef | None = None


@dataclass(frozen=True)
class UrdfCollision:
    """A ``<collision>``: geometry posed by ``origin`` (4x4 in the link frame, or None)."""

    geometry: UrdfGeometry
    origin: np.ndarray | None = None


@dataclass
class UrdfLink:
    """A ``<link>`` and its collision shapes."""

    name: str
    collisions: list[UrdfCollision] = field(default_factory=list)


@dataclass(frozen=True)
class UrdfLimit:
    """A ``<limit>`` (rad or m; None where the attribute is absent)."""

    lower: float | None = None
    upper: float | None = None


@dataclass(frozen=True)
class UrdfMimic:
    """A ``<mimic>``: value = ``multiplier`` * master + ``offset``."""

    joint: str
    multiplier: float = 1.0
    offset: float = 0.0


@dataclass
class UrdfJoint:
    """A ``<joint>``: ``origin`` is the child frame in the parent frame at zero (4x4 or
    None), ``axis`` (3,) in the child frame (default x)."""

    name: str
    type: str
    parent: str
    child: str
    origin: np.ndarray | None = None
    axis: np.ndarray = field(default_factory=lambda: np.array([1.0, 0.0, 0.0]))
    limit: UrdfLimit | None = None
    mimic: UrdfMimic | None = None


@dataclass
class UrdfRobot:
    """The links and joints of a URDF, in file order."""

    name: str
    links: list[UrdfLink]
    joints: list[UrdfJoint]


def _numbers(text: str, what: str) -> np.ndarray:
    try:
        return np.array([float(v) for v in text.replace(",", " ").split()], dtype=np.float64)
    except ValueError:
        raise ModelError(f"{what}: '{text}' is not a list of numbers") from None


def _number(el, key: str, what: str) -> float | None:
    v = el.get(key)
    if v is None:
        return None
    try:
        return float(v)
    except ValueError:
        raise ModelError(f"{what}: {key}='{v}' is not a number") from None


def origin_matrix(xyz: np.ndarray, rpy: np.ndarray) -> np.ndarray:
    """4x4 pose of translation ``xyz`` (m) and fixed-axis roll, pitch, yaw ``rpy`` (rad):
    ``T(xyz) @ Rz(yaw) @ Ry(pitch) @ Rx(roll)``."""
    r, p, y = np.float64(rpy[0]), np.float64(rpy[1]), np.float64(rpy[2])
    si, sj, sk = np.sin(r), np.sin(p), np.sin(y)
    ci, cj, ck = np.cos(r), np.cos(p), np.cos(y)
    cc, cs = ci * ck, ci * sk
    sc, ss = si * ck, si * sk
    R = np.eye(4)
    R[0, 0], R[0, 1], R[0, 2] = cj * ck, sj * sc - cs, sj * cc + ss
    R[1, 0], R[1, 1], R[1, 2] = cj * sk, sj * ss + cc, sj * cs - sc
    R[2, 0], R[2, 1], R[2, 2] = -sj, cj * si, cj * ci
    T = np.identity(4)
    T[:3, 3] = xyz[:3]
    M = np.dot(np.dot(np.identity(4), T), R)
    M /= M[3, 3]
    return M


def _origin(el, what: str) -> np.ndarray | None:
    if el is None:
        return None
    xyz = _numbers(el.get("xyz", "0 0 0"), f"{what} origin xyz")
    rpy = _numbers(el.get("rpy", "0 0 0"), f"{what} origin rpy")
    if xyz.shape != (3,) or rpy.shape != (3,):
        raise ModelError(f"{what}: origin xyz and rpy need 3 numbers each")
    return origin_matrix(xyz, rpy)


def _required(el, key: str, what: str) -> str:
    v = el.get(key)
    if v is None:
        raise ModelError(f"{what} has no '{key}' attribute")
    return v


def _geometry(el, what: str) -> UrdfGeometry:
    if el is None:
        raise ModelError(f"{what}: <collision> has no <geometry>")
    kids = [c for c in el if isinstance(c.tag, str)]  # skip comments
    if not kids:
        raise ModelError(f"{what}: <geometry> is empty")
    g = kids[0]
    if g.tag == "box":
        return UrdfGeometry(box=_numbers(_required(g, "size", f"{what} <box>"),
                                         f"{what} box size"))
    if g.tag == "cylinder":
        r = _number(g, "radius", f"{what} <cylinder>")
        h = _number(g, "length", f"{what} <cylinder>")
        if r is None or h is None:
            raise ModelError(f"{what}: <cylinder> needs radius and length")
        return UrdfGeometry(cylinder=(r, h))
    if g.tag == "sphere":
        r = _number(g, "radius", f"{what} <sphere>")
        if r is None:
            raise ModelError(f"{what}: <sphere> needs a radius")
        return UrdfGeometry(sphere=r)
    if g.tag == "mesh":
        scale: float | np.ndarray | None = None
        if "scale" in g.attrib:
            s = _numbers(g.get("scale"), f"{what} mesh scale")
            scale = None if len(s) == 0 else float(s[0]) if len(s) == 1 else s
        return UrdfGeometry(mesh=UrdfMeshRef(_required(g, "filename", f"{what} <mesh>"),
                                             scale))
    raise ModelError(f"{what}: unknown geometry <{g.tag}> (box, cylinder, sphere or mesh)")


def _link(el) -> UrdfLink:
    name = _required(el, "name", "a <link>")
    what = f"link '{name}'"
    cols = [UrdfCollision(_geometry(c.find("geometry"), what), _origin(c.find("origin"), what))
            for c in el.findall("collision")]
    return UrdfLink(name, cols)


def _joint(el) -> UrdfJoint:
    name = _required(el, "name", "a <joint>")
    what = f"joint '{name}'"
    ends = []
    for tag in ("parent", "child"):
        e = el.find(tag)
        if e is None or e.get("link") is None:
            raise ModelError(f"{what} has no <{tag} link=...>")
        ends.append(e.get("link"))
    axis_el = el.find("axis")
    axis = np.array([1.0, 0, 0]) if axis_el is None else \
        _numbers(axis_el.get("xyz", "1 0 0"), f"{what} axis")
    lim = el.find("limit")
    limit = None if lim is None else UrdfLimit(_number(lim, "lower", what),
                                               _number(lim, "upper", what))
    mim = el.find("mimic")
    mimic = None
    if mim is not None:
        mult, off = _number(mim, "multiplier", what), _number(mim, "offset", what)
        mimic = UrdfMimic(_required(mim, "joint", f"{what} <mimic>"),
                          1.0 if mult is None else mult, 0.0 if off is None else off)
    return UrdfJoint(name, _required(el, "type", what), ends[0], ends[1],
                     _origin(el.find("origin"), what), axis, limit, mimic)


def parse_urdf(text: str) -> UrdfRobot:
    """The links and joints of URDF ``text``; :class:`ModelError` on malformed XML, a root
    other than ``<robot>`` or a malformed element."""
    from lxml import etree

    try:
        root = etree.fromstring(text.encode())
    except etree.XMLSyntaxError as exc:
        raise ModelError(f"malformed URDF XML: {exc}") from None
    if root.tag != "robot":
        raise ModelError(f"not a URDF: root element is <{root.tag}>, expected <robot>")
    return UrdfRobot(root.get("name", ""), [_link(e) for e in root.findall("link")],
                     [_joint(e) for e in root.findall("joint")])
