"""Typed readers of the files the viewers show: ``grasps.json`` and an execution ``run.json``.

``grasps.json`` is the planner's output, read with the one reader,
:mod:`reachgrasp.grasp_file` (its :class:`~reachgrasp.grasp_file.GraspRecord` per grasp;
``docs/formats-grasps.md``).

An execution file (``reachgrasp execute``) holds a list ``tried``, one entry per grasp tried
in rank order, each with ``attempt``, ``planned``, ``path`` (configurations in
``joint_names`` order, start to grasp), ``joint_names`` and ``lift_success``; the same fields
may sit under ``execution`` (``plan --execute``). Entry k is taken to be grasp k of the grasp
list unless it names its grasp with ``grasp`` (or ``grasp_index``).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from reachgrasp.errors import FileFormatError, InputError
from reachgrasp.fileio import read_json
from reachgrasp.grasp_file import GraspFile, GraspRecord, parse_grasps, read_grasp_file

__all__ = ["GraspRecord", "GraspSet", "Attempt", "Execution", "read_grasps", "read_execution",
           "infer_object_spec"]


#: A read grasp list with the run fields the viewer uses (the one grasp file reader's type).
GraspSet = GraspFile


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
    data = read_json(src, f"{what} file", error=InputError)
    if not isinstance(data, dict):
        raise FileFormatError(f"{src}: expected a JSON object at the top level")
    return data


def read_grasps(src) -> GraspSet:
    """Read grasps from a ``grasps.json`` path, its parsed mapping, or a planning result
    (``PlanResult`` or ``ScenePlanResult``: their JSON form), with
    :mod:`reachgrasp.grasp_file`; every grasp needs ``pose_world`` or ``pose_object``.

    Raises :class:`FileFormatError` for a malformed file, :class:`InputError` for a missing
    file or a bad field.
    """
    if hasattr(src, "to_dict") and hasattr(src, "grasps"):
        gs = parse_grasps(src.to_dict())
    elif isinstance(src, dict):
        gs = parse_grasps(src)
    else:
        gs = read_grasp_file(src)
    for g in gs.grasps:
        if g.pose_object is None and g.pose_world is None:
            raise FileFormatError(f"grasp {g.index} has neither 'pose_world' nor 'pose_object'")
    return gs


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
