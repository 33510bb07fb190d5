"""Grasps to plan for: from a scene planning result, a grasps.json mapping or a list.

Every source becomes a list of :class:`~reachgrasp.grasp_file.GraspRecord` (the one reader,
:mod:`reachgrasp.grasp_file`), checked against the prepared scene before any work: the hand
root pose ``pose_world`` in the robot base frame (4x4, metres) and, when known, the arm
configuration ``q`` that reaches it (the scene planner's truth IK, ``model.joint_names``
order) and the hand's pre-grasp DOF values (``pregrasp_dofs``, rad or m). Bad input raises a
one-line :class:`~reachgrasp.errors.ReachgraspError`.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

from reachgrasp.errors import FileFormatError, InputError
from reachgrasp.grasp_file import GraspFile, GraspRecord, check_scene, parse_grasps
from reachgrasp.workspace.results import ScenePlanResult

__all__ = ["GraspRecord", "grasp_targets", "grasp_file"]

_FIELDS = ("pose_world", "q", "pregrasp_dofs", "pose_object", "dofs")


def grasp_file(grasps) -> GraspFile:
    """``grasps`` as a checked :class:`~reachgrasp.grasp_file.GraspFile`: a
    :class:`~reachgrasp.workspace.results.ScenePlanResult`, a grasps.json mapping, a read
    GraspFile, or a sequence of GraspRecords, planner ``Grasp`` objects or grasps.json grasp
    mappings (each renumbered by its position)."""
    if isinstance(grasps, GraspFile):
        return grasps
    if isinstance(grasps, ScenePlanResult):
        return parse_grasps(grasps.to_dict())
    if isinstance(grasps, Mapping):
        return parse_grasps(dict(grasps))
    if isinstance(grasps, Sequence) and not isinstance(grasps, str):
        items = []
        for i, g in enumerate(grasps):
            if isinstance(g, Mapping):
                items.append(dict(g))
            elif hasattr(g, "pose_world"):  # a GraspRecord or a planner Grasp
                items.append({k: getattr(g, k, None) for k in _FIELDS})
            else:
                raise InputError(f"grasp {i} is a {type(g).__name__}, not a grasp")
        return parse_grasps(items)
    raise InputError(f"cannot read grasps from a {type(grasps).__name__}")


def grasp_targets(grasps, ps) -> list[GraspRecord]:
    """Grasps of the prepared scene ``ps`` as checked targets, in the given order.

    ``grasps``: anything :func:`grasp_file` reads. A grasps.json mapping's ``robot`` /
    ``scene`` / ``hand`` fields, when present, must match ``ps``, and its poses must belong to
    the scene's object (``pose_world = object_pose @ pose_object``). Every grasp needs a
    ``pose_world``; ``q`` needs the robot's DOF count, ``pregrasp_dofs`` the hand's.
    """
    gf = grasp_file(grasps)
    model = ps.robot.model
    if isinstance(grasps, (Mapping, GraspFile)):
        check_scene(gf, ps.scene.name, ps.robot.name, ps.scene.hand, ps.scene.object_pose)
        _check_names(gf.joint_names, model, "grasps file")
    n = ps.loaded_hand().n_dofs
    for t in gf.grasps:
        i = t.index
        if t.pose_world is None:
            raise InputError(f"grasp {i} has no pose (pose_world)")
        if t.q is not None and t.q.shape != (model.dof,):
            raise InputError(f"grasp {i}: q needs {model.dof} joint values, got {t.q.size}")
        _check_names(t.joint_names or None, model, f"grasp {i}")
        if t.pregrasp_dofs is not None and t.pregrasp_dofs.shape != (n,):
            raise InputError(f"grasp {i}: pregrasp_dofs needs {n} values for hand "
                             f"'{ps.scene.hand}', got {t.pregrasp_dofs.size}")
    return gf.grasps


def _check_names(names, model, where: str) -> None:
    if names is not None and list(names) != model.joint_names:
        raise FileFormatError(f"{where}: joint_names {list(names)} are not the robot's "
                              f"{model.joint_names}")

