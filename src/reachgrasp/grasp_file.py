"""grasps.json, the planner's output file: its format tag and its one typed reader.

Every command, the service and the viewer read grasp files through :func:`read_grasp_file`
(a path) or :func:`parse_grasps` (a parsed mapping or list); the planner's writers
(:mod:`reachgrasp.grasping.results`, :mod:`reachgrasp.workspace.results`) stamp
``format`` (:data:`FORMAT`) and ``format_version`` (:data:`VERSION`), the two keys every file
format of the package carries (run.json and ``.reach`` too). Files written before the tag (no
``format`` key) are read as version 0, with the same fields.

Every grasp is checked field by field before any work: a bad field raises one
:class:`GraspFileError` line naming the grasp index and the field (both an
:class:`~reachgrasp.errors.InputError` and a :class:`~reachgrasp.errors.FileFormatError`); a
file that is not JSON, of another format or of a newer version raises
:class:`~reachgrasp.errors.FileFormatError`. Poses must be rigid transforms
(:func:`reachgrasp.transforms.check_rigid`).

Frames and units: ``pose_object`` is the hand root pose in the object frame,
``pose_world`` in the world (= robot base) frame, ``pose_robot`` the reachability link's pose
in the robot base frame (4x4, metres); joint and DOF values in radians (metres for prismatic
joints). Field reference: ``docs/formats-grasps.md``; JSON Schema: :func:`schema_path`.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from reachgrasp.errors import FileFormatError, InputError
from reachgrasp.fileio import read_json
from reachgrasp.transforms import check_rigid

__all__ = ["FORMAT", "VERSION", "GraspFileError", "GraspRecord", "GraspFile", "read_grasp_file",
           "parse_grasps", "parse_grasp", "pose_mismatch", "check_scene", "schema_path"]

#: The ``format`` value of a grasps.json file.
FORMAT = "reachgrasp-grasps"
#: The ``format_version`` this package writes and the newest it reads (0: no ``format``).
VERSION = 1



class GraspFileError(FileFormatError, InputError):
    """A bad field of a grasp: a malformed file and a bad input value at once."""


_VECTORS = ("pregrasp_dofs", "dofs", "joints", "q")
_POSES = ("pose_object", "pose_world", "pose_robot")


@dataclass(frozen=True)
class GraspRecord:
    """One grasp of a grasp file (or one target of the motion planner and the lift tests).

    ``index``: position in the file; ``pose_world`` / ``pose_object``: hand root pose (4x4, m)
    in the world (robot base) / object frame; ``q``: arm configuration ``(dof,)`` reaching
    it, in ``joint_names`` order (None: not checked or not reachable); ``pregrasp_dofs`` /
    ``dofs``: the hand's DOF values of the annealed state / after closing; ``joints``: hand
    joint values; ``energy``; ``epsilon`` (Ferrari-Canny quality, -1 when not in force
    closure); ``volume`` (None unless computed); ``ik_reachable`` (None: no IK check);
    ``pose_robot``: reachability link pose (4x4, robot base frame); ``sdf``: its SDF value
    (grid cells); ``source``: the file's entry as read. Absent fields are None.
    """

    index: int = 0
    pose_world: np.ndarray | None = None
    q: np.ndarray | None = None
    pregrasp_dofs: np.ndarray | None = None
    pose_object: np.ndarray | None = None
    dofs: np.ndarray | None = None
    joints: np.ndarray = field(default_factory=lambda: np.zeros(0))
    energy: float = 0.0
    epsilon: float = -1.0
    volume: float | None = None
    ik_reachable: bool | None = None
    joint_names: list[str] = field(default_factory=list)
    pose_robot: np.ndarray | None = None
    sdf: float | None = None
    source: dict | None = field(default=None, repr=False, compare=False)

    @property
    def force_closure(self) -> bool:
        return self.epsilon > 0

    @property
    def start_dofs(self) -> np.ndarray | None:
        """The hand DOFs to start closing from: ``pregrasp_dofs`` when known, else ``dofs``."""
        return self.dofs if self.pregrasp_dofs is None else self.pregrasp_dofs

    def need(self, name: str) -> np.ndarray:
        """The array field (or ``start_dofs``) ``name``; one InputError line when absent."""
        value = getattr(self, name)
        if value is None:
            raise InputError(f"grasp {self.index} has no '{name}'")
        return value


@dataclass(frozen=True)
class GraspFile:
    """A read grasp file: its grasps and the run fields the readers use.

    ``format_version``: the file's format version (0: written before the tag; None: a bare list of
    grasps or poses); ``object_pose_robot``: the object pose in the robot base frame (4x4,
    m) when the grasps were planned in a scene; ``scene_file`` / ``robot_model``: the scene file
    and the robot model's hash they were planned for, when recorded; ``data``: the whole mapping
    as read.
    """

    grasps: list[GraspRecord]
    hand: str = ""
    object_name: str = ""
    object_spec: str | None = None
    scene: str | None = None
    robot: str | None = None
    joint_names: list[str] | None = None
    object_pose_robot: np.ndarray | None = None
    format_version: int | None = VERSION
    scene_file: str | None = None  # the scene file the grasps were planned in (absolute)
    robot_model: str | None = None  # the hash of the robot model they were planned for
    data: dict = field(default_factory=dict, repr=False, compare=False)

    def require(self, name: str, hint: str = "") -> None:
        """One line naming the first grasp without field ``name``."""
        for g in self.grasps:
            if getattr(g, name) is None:
                raise InputError(f"grasp {g.index} has no '{name}'{hint}")

    def check_planned_for(self, hint: str = "", **want: str | None) -> None:
        """Refuse grasps whose run fields (``scene``, ``robot``, ``hand``, ``object``) name
        another value than ``want``; a field the file does not give passes."""
        have = {"scene": self.scene, "robot": self.robot, "hand": self.hand or None,
                "object": self.object_name or None}
        for key, value in want.items():
            got = have[key]
            if value is not None and got is not None and str(got) != str(value):
                raise FileFormatError(f"the grasps were planned for {key} '{got}', not for "
                                      f"this scene's '{value}'{hint}")


def schema_path(name: str = "grasps") -> Path:
    """The JSON Schema shipped with the package: ``"grasps"`` (grasps.json) or ``"run"``
    (the run.json of ``reachgrasp execute``)."""
    if name not in ("grasps", "run"):
        raise InputError(f"no schema '{name}' (grasps, run)")
    return Path(__file__).parent / "schemas" / f"{name}.schema.json"


def read_grasp_file(path: str | Path, what: str = "grasps file") -> GraspFile:
    """Read and check the grasp file at ``path`` (see the module docstring)."""
    data = read_json(path, what)
    return parse_grasps(data, f"{what} {path}")


def parse_grasps(data: Any, what: str = "grasps") -> GraspFile:
    """Check a parsed grasp file: a grasps.json mapping, or a bare list of grasp entries or
    of 4x4 hand poses in the object frame (as ``reachgrasp rank`` takes)."""
    if isinstance(data, list):
        return GraspFile(grasps=_records(data), format_version=None)
    if not isinstance(data, dict):
        raise FileFormatError(f"{what}: expected a JSON object with a 'grasps' list")
    version = _version(data, what)
    items = data.get("grasps")
    if not isinstance(items, list):
        raise FileFormatError(f"{what} has no 'grasps' list")
    obj = data.get("object")
    obj = obj if isinstance(obj, dict) else {}
    spec = data.get("object_spec") or obj.get("spec")
    names = data.get("joint_names")
    top = None if names is None else _names(names, f"{what}: joint_names")
    pose = data.get("object_pose_robot")
    out = _records(items)
    if top is not None:
        for g in out:
            if g.joint_names and g.joint_names != top:
                raise GraspFileError(f"grasp {g.index}: joint_names differ from the file's")
    return GraspFile(
        grasps=out, hand=_text(data, "hand") or "", object_name=str(obj.get("name", "")),
        object_spec=None if spec is None else str(spec), scene=_text(data, "scene"),
        robot=_text(data, "robot"), joint_names=top,
        object_pose_robot=None if pose is None else _rigid(pose, f"{what}: object_pose_robot"),
        format_version=version, scene_file=_text(data, "scene_file"),
        robot_model=_text(data, "robot_model"), data=data)


def pose_mismatch(gf: GraspFile, object_pose: np.ndarray, tol: float = 1e-6) -> str | None:
    """Why the grasps' poses do not belong to an object at ``object_pose`` (4x4, world
    frame), or None: each ``pose_world`` must equal ``object_pose @ pose_object`` and the
    file's ``object_pose_robot`` must equal ``object_pose``, within ``tol`` (m, and unitless
    for the rotation entries)."""
    T = np.asarray(object_pose, dtype=float)
    if gf.object_pose_robot is not None:
        d = float(np.abs(gf.object_pose_robot - T).max())
        if d > tol:
            return f"the file's object_pose_robot is not the scene's object pose (by {d:.3g})"
    for g in gf.grasps:
        if g.pose_world is not None and g.pose_object is not None:
            d = float(np.abs(T @ g.pose_object - g.pose_world).max())
            if d > tol:
                return (f"grasp {g.index}: pose_object and pose_world disagree with the "
                        f"object pose (by {d:.3g})")
    return None


def check_scene(gf: GraspFile, scene: str, robot: str, hand: str,
                object_pose: np.ndarray) -> None:
    """Refuse grasps planned for another scene, robot or hand (run fields the file gives),
    or whose poses do not belong to an object at ``object_pose`` (:func:`pose_mismatch`)."""
    gf.check_planned_for(scene=scene, robot=robot, hand=hand)
    why = pose_mismatch(gf, object_pose)
    if why is not None:
        raise InputError(f"{why}: the grasps do not belong to scene '{scene}'")


def _version(data: dict, what: str) -> int:
    fmt = data.get("format")
    if fmt is None:
        if "format_version" in data:
            raise FileFormatError(f"{what} has a 'format_version' but no 'format'")
        return 0
    if fmt != FORMAT:
        raise FileFormatError(f"{what} is a '{str(fmt)[:40]}' file, not a grasp file "
                              f"({FORMAT})")
    v = data.get("format_version")
    if isinstance(v, bool) or not isinstance(v, int) or v < 1:
        raise FileFormatError(f"{what}: 'format_version' must be a positive integer")
    if v > VERSION:
        raise FileFormatError(f"{what} is format_version {v}; this reachgrasp reads up to "
                              f"{VERSION} (upgrade reachgrasp)")
    return v


def _text(data: dict, key: str) -> str | None:
    v = data.get(key)
    return None if v is None else str(v)


def _records(items: Sequence) -> list[GraspRecord]:
    return [parse_grasp(g, i) for i, g in enumerate(items)]


def parse_grasp(entry: Any, index: int = 0) -> GraspRecord:
    """Check one grasp entry (a grasps.json grasp mapping, or a bare 4x4 hand pose in the
    object frame); errors name it as grasp ``index``."""
    i = index
    if isinstance(entry, list):
        entry = {"pose_object": entry}
    if not isinstance(entry, Mapping):
        raise GraspFileError(f"grasp {i} is a {type(entry).__name__}, not a grasp (a mapping "
                             "or a 4x4 hand pose)")
    g = dict(entry)
    name = f"grasp {i}"
    kw: dict[str, Any] = {}
    for key in _POSES:
        if g.get(key) is not None:
            kw[key] = _rigid(g[key], f"{name} {key}")
    for key in _VECTORS:
        if g.get(key) is not None:
            kw[key] = _numbers(g[key], f"{name} {key}", 1)
    for key in ("energy", "epsilon", "volume", "sdf"):
        if g.get(key) is not None:
            kw[key] = _number(g[key], f"{name} {key}")
    ik = g.get("ik_reachable")
    if ik is not None and not isinstance(ik, bool):
        raise GraspFileError(f"{name} ik_reachable must be true, false or null")
    names = g.get("joint_names")
    if names is not None:
        kw["joint_names"] = _names(names, f"{name} joint_names")
        q = kw.get("q")
        if q is not None and len(q) != len(kw["joint_names"]):
            raise GraspFileError(f"{name} q: {len(q)} joint values for "
                                 f"{len(kw['joint_names'])} names")
    pre, dofs = kw.get("pregrasp_dofs"), kw.get("dofs")
    if pre is not None and dofs is not None and len(pre) != len(dofs):
        raise GraspFileError(f"{name} pregrasp_dofs has {len(pre)} values, dofs {len(dofs)}")
    return GraspRecord(index=i, ik_reachable=ik, source=g, **kw)


def _rigid(value: Any, name: str) -> np.ndarray:
    try:
        return check_rigid(name, _numbers(value, name, 2))
    except GraspFileError:
        raise
    except InputError as exc:
        msg = str(exc)
        if msg.startswith(f"{name}: "):
            msg = f"{name} is not a rigid transform: {msg[len(name) + 2:]}"
        raise GraspFileError(msg) from None


def _kind(value: Any) -> str:
    if isinstance(value, str):
        return "a string"
    if isinstance(value, Mapping):
        return "a mapping"
    if isinstance(value, bool):
        return "a boolean"
    return f"a {type(value).__name__}"


def _numbers(value: Any, name: str, ndim: int) -> np.ndarray:
    """``value`` as a finite float array of ``ndim`` dimensions (a list of numbers, or a
    list of rows), else one InputError line naming ``name`` (never echoing the value)."""
    want = "a list of numbers" if ndim == 1 else "a matrix (a list of rows of numbers)"
    if not isinstance(value, (list, tuple, np.ndarray)):
        raise GraspFileError(f"{name} must be {want}, got {_kind(value)}")
    try:
        raw = np.asarray(value)
    except (TypeError, ValueError):
        raise GraspFileError(f"{name} must be {want}: its rows have different lengths") from None
    if raw.dtype.kind not in "iuf" and raw.size:
        raise GraspFileError(f"{name} must be {want}: it holds "
                         f"{'non-numbers' if raw.ndim == ndim else 'nested lists'}")
    if raw.ndim != ndim and raw.size:
        raise GraspFileError(f"{name} must be {want}, got {raw.ndim} levels of lists")
    a = np.asarray(raw, dtype=float).reshape(raw.shape if raw.size else (0,) * ndim)
    if not np.all(np.isfinite(a)):
        raise GraspFileError(f"{name} has NaN or infinite values")
    return a


def _number(value: Any, name: str) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise GraspFileError(f"{name} must be a number, got {_kind(value)}")
    if not np.isfinite(value):
        raise GraspFileError(f"{name} must be finite")
    return float(value)


def _names(value: Any, name: str) -> list[str]:
    if not isinstance(value, list):
        raise GraspFileError(f"{name} must be a list of joint names, got {_kind(value)}")
    for k, n in enumerate(value):
        if not isinstance(n, str):
            raise GraspFileError(f"{name} must be a list of strings: item {k} is {_kind(n)}")
    return list(value)
