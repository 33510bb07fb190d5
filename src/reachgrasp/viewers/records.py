"""Typed readers of the files the viewers show: ``grasps.json`` and an execution ``run.json``.

``grasps.json`` is the planner's output (README "grasps.json"): per grasp ``pose_world`` (hand
root pose, 4x4, world = robot base frame, m), ``pose_object``, ``joints`` (hand joint values,
rad or m), ``epsilon``, ``energy``, and with a scene also ``ik_reachable``, ``q`` and
``joint_names`` (arm configuration), ``pose_robot`` and ``sdf``.

An execution file (``reachgrasp execute``) holds a list ``tried``, one entry per grasp tried
in rank order, each with ``attempt``, ``planned``, ``path`` (configurations in
``joint_names`` order, start to grasp), ``joint_names`` and ``lift_success``; the same fields
may sit under ``execution`` (``plan --execute``). Entry k is taken to be grasp k of the grasp
list unless it names its grasp with ``grasp`` (or ``grasp_index``).
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from reachgrasp.errors import FileFormatError, InputError

__all__ = ["GraspRecord", "GraspSet", "Attempt", "Execution", "read_grasps", "read_execution",
           "infer_object_spec"]


@dataclass
class GraspRecord:
    """One grasp as the viewer needs it (world = robot base frame, metres, radians)."""

    index: int
    pose_world: np.ndarray | None  # (4, 4) hand root pose in the world frame, if given
    pose_object: np.ndarray | None  # (4, 4) hand root pose in the object frame, if given
    joints: np.ndarray  # (n_hand_joints,) hand joint values
    epsilon: float  # Ferrari-Canny quality; -1 when not in force closure
    energy: float
    ik_reachable: bool | None = None  # None: the file has no IK check (bare plan)
    q: np.ndarray | None = None  # (dof,) arm configuration in ``joint_names`` order
    joint_names: list[str] = field(default_factory=list)
    sdf: float | None = None  # reachability SDF of the grasp (grid cells)

    @property
    def force_closure(self) -> bool:
        return self.epsilon > 0


@dataclass
class GraspSet:
    """A grasp list with the run fields the viewer uses."""

    grasps: list[GraspRecord]
    hand: str
    object_name: str = ""
    object_spec: str | None = None
    scene: str | None = None
    robot: str | None = None
    scene_file: str | None = None  # the scene file the grasps were planned in
    robot_model: str | None = None  # the hash of the robot model they were planned for


@dataclass
class Attempt:
    """One tried grasp of an execution run; ``path`` is ``(K, dof)`` in ``joint_names`` order."""

    grasp: int
    attempt: int
    planned: bool
    path: np.ndarray | None
    joint_names: list[str]
    lift_success: bool | None


@dataclass
class Execution:
    """The tried grasps of an execution run, by grasp index."""

    attempts: list[Attempt]
    first_valid: int | None = None

    def for_grasp(self, index: int) -> Attempt | None:
        for a in self.attempts:
            if a.grasp == index:
                return a
        return None


def _read_json(src, what: str) -> dict:
    if isinstance(src, dict):
        return src
    p = Path(src)
    if not p.is_file():
        raise InputError(f"{what} file not found: {p}")
    try:
        data = json.loads(p.read_text())
    except json.JSONDecodeError as exc:
        raise FileFormatError(f"{p} is not valid JSON: {exc.msg} (line {exc.lineno})") from None
    except UnicodeDecodeError:
        raise FileFormatError(f"{p} is not a text JSON file") from None
    if not isinstance(data, dict):
        raise FileFormatError(f"{p}: expected a JSON object at the top level")
    return data


def _matrix(value, what: str) -> np.ndarray:
    try:
        T = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise FileFormatError(f"{what} is not a 4x4 matrix") from None
    if T.shape != (4, 4) or not np.all(np.isfinite(T)):
        raise FileFormatError(f"{what} is not a finite 4x4 matrix")
    return T


def _vector(value, what: str) -> np.ndarray:
    try:
        v = np.asarray(value, dtype=float).reshape(-1)
    except (TypeError, ValueError):
        raise FileFormatError(f"{what} is not a list of numbers") from None
    if not np.all(np.isfinite(v)):
        raise FileFormatError(f"{what} has NaN or infinite values")
    return v


def _truth(g: dict) -> dict:
    """The reachability check of one grasp (``ik_reachable``, ``q``, ``joint_names``, ``sdf``).

    The one place that knows where these fields live.
    """
    return {k: g.get(k) for k in ("ik_reachable", "q", "joint_names", "sdf")}


def _as_dict(src) -> dict:
    """A grasps.json mapping from a path, a mapping, or a planning result (``PlanResult`` or
    ``ScenePlanResult``: their JSON form)."""
    if hasattr(src, "to_dict") and hasattr(src, "grasps"):
        return src.to_dict()
    return _read_json(src, "grasps")


def read_grasps(src) -> GraspSet:
    """Read grasps from a ``grasps.json`` path, its parsed mapping, or a ``PlanResult``.

    Raises :class:`FileFormatError` for a malformed file, :class:`InputError` when missing.
    """
    d = _as_dict(src)
    raw = d.get("grasps")
    if not isinstance(raw, list):
        raise FileFormatError("grasps file has no 'grasps' list")
    out = []
    for i, g in enumerate(raw):
        if not isinstance(g, dict):
            raise FileFormatError(f"grasp {i} is not a mapping")
        if "pose_object" not in g and "pose_world" not in g:
            raise FileFormatError(f"grasp {i} has neither 'pose_world' nor 'pose_object'")
        pw, po = g.get("pose_world"), g.get("pose_object")
        t = _truth(g)
        q = None if t["q"] is None else _vector(t["q"], f"grasp {i} q")
        names = [str(n) for n in (t["joint_names"] or [])]
        if q is not None and names and len(names) != len(q):
            raise FileFormatError(f"grasp {i}: {len(q)} joint values for {len(names)} names")
        out.append(GraspRecord(
            index=i, pose_world=None if pw is None else _matrix(pw, f"grasp {i} pose_world"),
            pose_object=None if po is None else _matrix(po, f"grasp {i} pose_object"),
            joints=_vector(g.get("joints", []), f"grasp {i} joints"),
            epsilon=float(g.get("epsilon", -1.0)), energy=float(g.get("energy", 0.0)),
            ik_reachable=None if t["ik_reachable"] is None else bool(t["ik_reachable"]),
            q=q, joint_names=names, sdf=None if t["sdf"] is None else float(t["sdf"])))
    raw_obj = d.get("object")
    obj: dict = raw_obj if isinstance(raw_obj, dict) else {}
    spec = d.get("object_spec") or obj.get("spec")
    return GraspSet(grasps=out, hand=str(d.get("hand", "")), object_name=str(obj.get("name", "")),
                    object_spec=None if spec is None else str(spec),
                    scene=None if d.get("scene") is None else str(d["scene"]),
                    robot=None if d.get("robot") is None else str(d["robot"]),
                    scene_file=None if d.get("scene_file") is None else str(d["scene_file"]),
                    robot_model=None if d.get("robot_model") is None
                    else str(d["robot_model"]))


def read_execution(src) -> Execution:
    """Read an execution run (``tried`` at the top level or under ``execution``)."""
    d = _read_json(src, "execution")
    if "tried" not in d and isinstance(d.get("execution"), dict):
        d = d["execution"]
    tried = d.get("tried")
    if not isinstance(tried, list):
        raise FileFormatError("execution file has no 'tried' list")
    attempts = []
    for k, e in enumerate(tried):
        if not isinstance(e, dict):
            raise FileFormatError(f"execution entry {k} is not a mapping")
        names = [str(n) for n in (e.get("joint_names") or [])]
        path = None
        if e.get("path"):
            path = np.asarray(e["path"], dtype=float)
            if path.ndim != 2 or not np.all(np.isfinite(path)):
                raise FileFormatError(f"execution entry {k}: path is not a list of "
                                      "configurations")
            if names and path.shape[1] != len(names):
                raise FileFormatError(f"execution entry {k}: path has {path.shape[1]} joints "
                                      f"for {len(names)} names")
        lift = e.get("lift_success")
        attempts.append(Attempt(
            grasp=int(e.get("grasp", e.get("grasp_index", k)) or 0),
            attempt=int(e.get("attempt", k) or 0),
            planned=bool(e.get("planned", path is not None)), path=path, joint_names=names,
            lift_success=None if lift is None else bool(lift)))
    fv = d.get("first_valid")
    return Execution(attempts=attempts, first_valid=None if fv is None else int(fv))


def infer_object_spec(name: str) -> str | None:
    """The object spec behind a planner object name (``cylinder_r0.04_h0.2`` ->
    ``cylinder:0.04:0.2``; a YCB name -> ``ycb:NAME``), or None when it cannot be told."""
    import re

    pats = [(r"cylinder_r([\d.e+-]+)_h([\d.e+-]+)", "cylinder:{}:{}"),
            (r"bottle_r([\d.e+-]+)_h([\d.e+-]+)", "bottle:{}:{}"),
            (r"box_([\d.e+-]+)x([\d.e+-]+)x([\d.e+-]+)", "box:{}:{}:{}"),
            (r"sphere_r([\d.e+-]+)", "sphere:{}")]
    for pat, fmt in pats:
        m = re.fullmatch(pat, name)
        if m:
            return fmt.format(*m.groups())
    if name == "mug":
        return "mug"
    if re.fullmatch(r"\d{3}_[a-z0-9_-]+", name):
        return f"ycb:{name}"
    return None
