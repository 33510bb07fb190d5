"""Robot description files: one YAML file per robot (the way cuRobo keeps robot configs).

A file names the URDF and everything reachgrasp needs beyond it (link names are URDF links;
poses in metres and ZYX roll/pitch/yaw radians; paths relative to the file)::

    format: reachgrasp-robot          # optional; version 1
    version: 1
    name: panda                       # default: the file's stem
    description: Franka Panda (pybullet_data)
    urdf: panda/panda.urdf
    srdf: panda/panda.srdf            # optional: disabled collision pairs, group states
    base: panda_link0                 # robot frame of maps and scenes
    reach_link: panda_link8           # the link whose poses the reachability map stores
    tool: {link: panda_hand, xyz: [0, 0, 0.1034]}   # tool point (or just a link name)
    hand: {name: panda_gripper, link: panda_hand}   # hand YAML name or path, and its mount:
                                      # the hand root's pose in ``link`` (xyz, rpy; default 0)
    defaults: {panda_finger_joint1: 0.04}            # joints outside the chain held here
    fixtures:                         # fixed environment, robot base frame
      - {type: box, name: floor, size: [2, 2, 0.1], xyz: [0, 0, -0.05]}
    grid: fetch-paper                 # default map grid: a preset, a grid file or a mapping
    ready: {panda_joint1: 0.0, ...}   # named start pose (rad or m), or an SRDF group_state
    margin: 0.01                      # collision margin (m)
    limits: {panda_joint1: [-1.5, 1.5]}   # narrow a chain joint's URDF limits (rad or m)
    mobile: {plane: xy, yaw: z, footprint: 0.31}   # optional: the base moves on the floor
                                      # (base origin on the xy plane, yaw about z); the
                                      # footprint is the radius (m) of the disc about the base
                                      # origin that the base covers (default: from the URDF)

:func:`load_description` validates a file and resolves its paths; every problem is a
one-line :class:`~reachgrasp.errors.ModelError` naming the file and the key. Links are
checked against the URDF when the robot is loaded (:func:`reachgrasp.robots.registry.
load_robot`). :func:`description_text` writes a file back (``reachgrasp robots init``).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from reachgrasp.errors import ModelError
from reachgrasp.fileio import read_yaml
from reachgrasp.transforms import pose_from_xyz_rpy, pose_to_xyz_rpy

__all__ = ["HandMount", "MobileBase", "RobotSpec", "load_description", "description_dict",
           "description_text", "parse_group_states", "FORMAT", "VERSION"]

FORMAT = "reachgrasp-robot"
VERSION = 1
_KEYS = {"format", "version", "name", "description", "urdf", "srdf", "base", "reach_link",
         "tool", "hand", "defaults", "fixtures", "grid", "ready", "margin", "limits", "mobile"}


@dataclass(frozen=True)
class HandMount:
    """A hand on the robot: ``hand`` (hand YAML name or path), the robot ``link`` it is
    mounted on and ``pose`` (4x4), the hand root frame in that link's frame."""

    hand: str
    link: str
    pose: np.ndarray = field(default_factory=lambda: np.eye(4), compare=False)


@dataclass(frozen=True)
class MobileBase:
    """A base that moves on the floor: its origin on the ``plane`` (``"xy"``, z = 0 of the
    world), turning about ``yaw`` (``"z"``); ``footprint`` the radius (m) of the disc about
    the base origin that it covers (None: taken from the base's collision geometry)."""

    plane: str = "xy"
    yaw: str = "z"
    footprint: float | None = None


@dataclass(frozen=True)
class RobotSpec:
    """A robot description (see module docstring); ``urdf`` / ``srdf`` are absolute paths.

    ``tool_offset`` is the tool point's pose in ``tool_link`` (4x4); ``limits`` joint name ->
    (lower, upper) narrowing the URDF's limits (rad or m); ``grid`` the default
    grid as written (preset name, absolute grid-file path or mapping; None: derived from
    the robot's reach); ``ready`` joint values (rad or m); ``source`` the file read.
    """

    name: str
    urdf: str
    srdf: str | None
    base: str
    reach_link: str
    tool_link: str
    defaults: dict[str, float] = field(default_factory=dict)
    fixtures: tuple[dict, ...] = ()
    description: str = ""
    ready: dict[str, float] = field(default_factory=dict)
    tool_offset: np.ndarray = field(default_factory=lambda: np.eye(4), compare=False)
    hand: HandMount | None = None
    grid: str | dict | None = None
    margin: float = 0.01
    source: str | None = None
    limits: dict[str, tuple[float, float]] = field(default_factory=dict)
    mobile: MobileBase | None = None

    @property
    def base_dir(self) -> Path | None:
        """Folder of the description file (relative fixture meshes resolve against it)."""
        return Path(self.source).parent if self.source else None


def _err(src: str, msg: str) -> ModelError:
    return ModelError(f"robot file {src}: {msg}")


def _str(src: str, d: dict, key: str, required: bool = True) -> str | None:
    v = d.get(key)
    if v is None:
        if required:
            raise _err(src, f"missing '{key}'")
        return None
    if not isinstance(v, str) or not v.strip():
        raise _err(src, f"'{key}' must be a non-empty string, got {v!r}")
    return v.strip()


def _numbers(src: str, what: str, v: Any, n: int) -> np.ndarray:
    if not isinstance(v, (list, tuple)) or len(v) != n or \
            not all(isinstance(x, (int, float)) and not isinstance(x, bool) for x in v):
        raise _err(src, f"{what} needs {n} numbers, got {v!r}")
    a = np.asarray(v, dtype=float)
    if not np.all(np.isfinite(a)):
        raise _err(src, f"{what} must be finite")
    return a


def _pose(src: str, what: str, d: dict) -> np.ndarray:
    xyz = _numbers(src, f"{what} xyz", d.get("xyz", [0, 0, 0]), 3)
    rpy = _numbers(src, f"{what} rpy", d.get("rpy", [0, 0, 0]), 3)
    return pose_from_xyz_rpy(xyz, rpy)


def _joint_values(src: str, key: str, v: Any) -> dict[str, float]:
    if not isinstance(v, dict):
        raise _err(src, f"'{key}' must map joint names to numbers, got {v!r}")
    out = {}
    for k, x in v.items():
        if not isinstance(x, (int, float)) or isinstance(x, bool) or not np.isfinite(x):
            raise _err(src, f"'{key}': joint '{k}' needs a finite number, got {x!r}")
        out[str(k)] = float(x)
    return out


def _limits(src: str, v: Any) -> dict[str, tuple[float, float]]:
    if v is None:
        return {}
    if not isinstance(v, dict):
        raise _err(src, f"'limits' must map joint names to [lower, upper], got {v!r}")
    out = {}
    for k, x in v.items():
        lo, hi = _numbers(src, f"limits of joint '{k}'", x, 2)
        if lo > hi:
            raise _err(src, f"limits of joint '{k}': lower {lo:g} is above upper {hi:g}")
        out[str(k)] = (float(lo), float(hi))
    return out


def _path(src: str, base: Path, key: str, v: str) -> str:
    p = Path(v).expanduser()
    p = p if p.is_absolute() else base / p
    if not p.is_file():
        raise _err(src, f"{key} file not found: {p}")
    return str(p.resolve())


def parse_group_states(text: str) -> dict[str, dict[str, float]]:
    """``<group_state name=...><joint name= value=/>`` of an SRDF: name -> joint values."""
    from lxml import etree

    try:
        root = etree.fromstring(text.encode())
    except etree.XMLSyntaxError as exc:
        raise ModelError(f"malformed SRDF XML: {exc}") from None
    out: dict[str, dict[str, float]] = {}
    for gs in root.iter("group_state"):
        vals = out.setdefault(str(gs.get("name")), {})
        for j in gs.iter("joint"):
            try:
                vals[str(j.get("name"))] = float(str(j.get("value")).split()[0])
            except ValueError:
                raise ModelError(f"SRDF group_state '{gs.get('name')}': joint "
                                 f"'{j.get('name')}' has no numeric value") from None
    return out


def _hand(src: str, base: Path, v: Any) -> HandMount | None:
    if v is None:
        return None
    if not isinstance(v, dict):
        raise _err(src, f"'hand' must be a mapping {{name, link, xyz, rpy}}, got {v!r}")
    unknown = set(v) - {"name", "link", "xyz", "rpy"}
    if unknown:
        raise _err(src, f"unknown 'hand' keys: {', '.join(sorted(map(str, unknown)))}")
    name, link = _str(src, v, "name"), _str(src, v, "link")
    assert name is not None and link is not None
    if name.endswith((".yaml", ".yml")):  # a hand file, relative to the robot file
        name = _path(src, base, "hand", name)
    return HandMount(name, link, _pose(src, "hand mount", v))


def _mobile(src: str, v: Any) -> MobileBase | None:
    if v is None:
        return None
    if not isinstance(v, dict):
        raise _err(src, f"'mobile' must be a mapping {{plane: xy, yaw: z, footprint}}, got {v!r}")
    unknown = set(v) - {"plane", "yaw", "footprint"}
    if unknown:
        raise _err(src, f"unknown 'mobile' keys: {', '.join(sorted(map(str, unknown)))}")
    if v.get("plane", "xy") != "xy" or v.get("yaw", "z") != "z":
        raise _err(src, "'mobile' supports only plane: xy with yaw: z (a base on the floor), "
                        f"got plane {v.get('plane')!r}, yaw {v.get('yaw')!r}")
    fp = v.get("footprint")
    if fp is not None and (not isinstance(fp, (int, float)) or isinstance(fp, bool)
                           or not (0 < fp < 5)):
        raise _err(src, f"'mobile' footprint must be a radius in (0, 5) m, got {fp!r}")
    return MobileBase(footprint=None if fp is None else float(fp))


def _tool(src: str, v: Any, reach_link: str) -> tuple[str, np.ndarray]:
    if v is None:
        return reach_link, np.eye(4)
    if isinstance(v, str):
        return v, np.eye(4)
    if not isinstance(v, dict):
        raise _err(src, f"'tool' must be a link name or {{link, xyz, rpy}}, got {v!r}")
    unknown = set(v) - {"link", "xyz", "rpy"}
    if unknown:
        raise _err(src, f"unknown 'tool' keys: {', '.join(sorted(map(str, unknown)))}")
    link = _str(src, v, "link")
    assert link is not None
    return link, _pose(src, "tool", v)


def _grid(src: str, base: Path, v: Any) -> str | dict | None:
    if v is None or isinstance(v, dict):
        return v
    if not isinstance(v, str):
        raise _err(src, f"'grid' must be a preset name, a grid file or a mapping, got {v!r}")
    if v.endswith((".yaml", ".yml")):
        return _path(src, base, "grid", v)
    return v


def description_from_dict(d: Any, source: Path) -> RobotSpec:
    """Validate a parsed robot file (see module docstring) read from ``source``."""
    src = str(source)
    if not isinstance(d, dict):
        raise _err(src, "must be a YAML mapping")
    unknown = set(d) - _KEYS
    if unknown:
        raise _err(src, f"unknown keys: {', '.join(sorted(map(str, unknown)))} "
                        f"(known: {', '.join(sorted(_KEYS))})")
    if d.get("format", FORMAT) != FORMAT:
        raise _err(src, f"format is '{d.get('format')}', expected '{FORMAT}'")
    if d.get("version", VERSION) != VERSION:
        raise _err(src, f"version {d.get('version')!r} is not supported (this reads "
                        f"{VERSION})")
    base_dir = source.parent
    urdf = _path(src, base_dir, "urdf", _str(src, d, "urdf") or "")
    srdf_key = _str(src, d, "srdf", required=False)
    srdf = _path(src, base_dir, "srdf", srdf_key) if srdf_key else None
    base, reach = _str(src, d, "base"), _str(src, d, "reach_link")
    assert base is not None and reach is not None
    tool_link, tool_offset = _tool(src, d.get("tool"), reach)
    fixtures = d.get("fixtures") or []
    if not isinstance(fixtures, list) or not all(isinstance(f, dict) for f in fixtures):
        raise _err(src, "'fixtures' must be a list of shape mappings")
    for i, f in enumerate(fixtures):
        f.setdefault("name", f"fixture{i}")
    ready_v = d.get("ready")
    if isinstance(ready_v, str):
        if srdf is None:
            raise _err(src, f"ready pose '{ready_v}' names an SRDF group_state, but there "
                            "is no 'srdf'")
        states = parse_group_states(Path(srdf).read_text(errors="replace"))
        if ready_v not in states:
            raise _err(src, f"SRDF has no group_state '{ready_v}' (has: "
                            f"{', '.join(states) or 'none'})")
        ready = states[ready_v]
    else:
        ready = _joint_values(src, "ready", ready_v or {})
    margin = d.get("margin", 0.01)
    if not isinstance(margin, (int, float)) or isinstance(margin, bool) or \
            not (0 <= margin < 0.5):
        raise _err(src, f"'margin' must be a number in [0, 0.5) m, got {margin!r}")
    desc = d.get("description", "")
    return RobotSpec(
        name=_str(src, d, "name", required=False) or source.stem, urdf=urdf, srdf=srdf,
        base=base, reach_link=reach, tool_link=tool_link, tool_offset=tool_offset,
        defaults=_joint_values(src, "defaults", d.get("defaults") or {}),
        fixtures=tuple(fixtures), description=str(desc), ready=ready,
        hand=_hand(src, base_dir, d.get("hand")), grid=_grid(src, base_dir, d.get("grid")),
        margin=float(margin), source=str(source.resolve()),
        limits=_limits(src, d.get("limits")), mobile=_mobile(src, d.get("mobile")))


def load_description(path: str | Path) -> RobotSpec:
    """Read and validate a robot description file (YAML); raises :class:`ModelError`."""
    p = Path(path)
    return description_from_dict(read_yaml(p, "robot file", ModelError), p)


def _rel(path: str, folder: Path) -> str:
    """``path`` relative to ``folder`` when it lies below it, else absolute."""
    import os

    r = os.path.relpath(path, folder)
    return path if r.startswith("..") else r


def _pose_dict(T: np.ndarray) -> dict:
    v = pose_to_xyz_rpy(T)
    out = {}
    if np.any(np.abs(v[:3]) > 1e-12):
        out["xyz"] = [round(float(x), 9) for x in v[:3]]
    if np.any(np.abs(v[3:]) > 1e-12):
        out["rpy"] = [round(float(x), 9) for x in v[3:]]
    return out


def description_dict(spec: RobotSpec, folder: str | Path) -> dict:
    """The file mapping of ``spec`` with paths relative to ``folder`` (inverse of load)."""
    folder = Path(folder).resolve()
    d: dict[str, Any] = {"format": FORMAT, "version": VERSION, "name": spec.name}
    if spec.description:
        d["description"] = spec.description
    d["urdf"] = _rel(spec.urdf, folder)
    if spec.srdf:
        d["srdf"] = _rel(spec.srdf, folder)
    d["base"] = spec.base
    d["reach_link"] = spec.reach_link
    off = _pose_dict(spec.tool_offset)
    d["tool"] = {"link": spec.tool_link, **off} if off else spec.tool_link
    if spec.hand is not None:
        h = spec.hand.hand
        h = _rel(h, folder) if h.endswith((".yaml", ".yml")) else h
        d["hand"] = {"name": h, "link": spec.hand.link,
                     **_pose_dict(spec.hand.pose)}
    if spec.defaults:
        d["defaults"] = dict(spec.defaults)
    if spec.fixtures:
        d["fixtures"] = [dict(f) for f in spec.fixtures]
    if spec.grid is not None:
        g = spec.grid
        d["grid"] = _rel(g, folder) if isinstance(g, str) and g.endswith((".yaml", ".yml")) \
            else g
    if spec.ready:
        d["ready"] = dict(spec.ready)
    if spec.margin != 0.01:
        d["margin"] = spec.margin
    if spec.limits:
        d["limits"] = {k: [lo, hi] for k, (lo, hi) in spec.limits.items()}
    if spec.mobile is not None:
        m = spec.mobile
        d["mobile"] = {"plane": m.plane, "yaw": m.yaw,
                       **({} if m.footprint is None else {"footprint": m.footprint})}
    return d


def description_text(spec: RobotSpec, folder: str | Path, header: str = "") -> str:
    """YAML text of :func:`description_dict` (``header`` lines become comments)."""
    import yaml

    body = yaml.safe_dump(description_dict(spec, folder), sort_keys=False,
                          default_flow_style=None, width=100)
    head = "".join(f"# {line}\n" if line else "#\n" for line in header.splitlines())
    return head + body
