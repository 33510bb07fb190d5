"""Grasps to plan for: from a scene planning result, a grasps.json mapping or a list.

Every source becomes a list of :class:`GraspTarget`: the hand root pose in the robot base
frame (4x4, metres) and, when known, the arm configuration ``q`` that reaches it (the scene
planner's truth IK, ``model.joint_names`` order) and the hand's pre-grasp DOF values (the
annealed state's ``pregrasp_dofs``, rad or m). Bad input raises a one-line
:class:`~reachgrasp.errors.ReachgraspError`.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from reachgrasp.errors import FileFormatError, InputError
from reachgrasp.workspace.results import ScenePlanResult

__all__ = ["GraspTarget", "grasp_targets"]


@dataclass(frozen=True)
class GraspTarget:
    """One grasp: ``index`` in the input order, ``pose_world`` (hand root, base frame, 4x4),
    ``q`` ``(dof,)`` or None, ``hand_dofs`` ``(hand DOFs,)`` or None."""

    index: int
    pose_world: np.ndarray
    q: np.ndarray | None = None
    hand_dofs: np.ndarray | None = None




def _pose(value, i: int) -> np.ndarray:
    if value is None:
        raise InputError(f"grasp {i} has no pose (pose_world)")
    try:
        T = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise InputError(f"grasp {i}: pose_world is not a 4x4 matrix") from None
    if T.shape != (4, 4) or not np.all(np.isfinite(T)):
        raise InputError(f"grasp {i}: pose_world must be a finite 4x4 matrix")
    R = T[:3, :3]
    if np.abs(R @ R.T - np.eye(3)).max() > 1e-6 or np.abs(T[3] - [0, 0, 0, 1]).max() > 1e-9:
        raise InputError(f"grasp {i}: pose_world is not a rigid transform")
    return T


def _q(value, i: int, dof: int) -> np.ndarray | None:
    if value is None:
        return None
    q = np.asarray(value, dtype=float).reshape(-1)
    if q.shape != (dof,) or not np.all(np.isfinite(q)):
        raise InputError(f"grasp {i}: q needs {dof} finite joint values")
    return q


def _dofs(value, i: int) -> np.ndarray | None:
    if value is None:
        return None
    d = np.asarray(value, dtype=float).reshape(-1)
    if not np.all(np.isfinite(d)):
        raise InputError(f"grasp {i}: pregrasp_dofs must be finite")
    return d


def _check_names(names, model, where: str) -> None:
    if names is not None and list(names) != model.joint_names:
        raise FileFormatError(f"{where}: joint_names {list(names)} are not the robot's "
                              f"{model.joint_names}")


def _from_mapping(g: Mapping, i: int, model) -> GraspTarget:
    _check_names(g.get("joint_names"), model, f"grasp {i}")
    return GraspTarget(i, _pose(g.get("pose_world"), i), _q(g.get("q"), i, model.dof),
                       _dofs(g.get("pregrasp_dofs"), i))


def grasp_targets(grasps, ps) -> list[GraspTarget]:
    """Grasps of the prepared scene ``ps`` as targets, in the given order.

    ``grasps``: a :class:`~reachgrasp.workspace.results.ScenePlanResult` of
    :func:`~reachgrasp.workspace.planning.plan_scene`, a grasps.json mapping (its
    ``robot`` / ``scene`` / ``hand`` fields, when present, must match ``ps``), or a sequence
    of :class:`GraspTarget`, planner ``Grasp`` objects or grasps.json grasp mappings.
    """
    out = _targets(grasps, ps)
    n = ps.loaded_hand().n_dofs
    for t in out:
        if t.hand_dofs is not None and t.hand_dofs.shape != (n,):
            raise InputError(f"grasp {t.index}: pregrasp_dofs needs {n} values for hand "
                             f"'{ps.scene.hand}', got {t.hand_dofs.size}")
    return out


def _targets(grasps, ps) -> list[GraspTarget]:
    model = ps.robot.model
    if isinstance(grasps, ScenePlanResult):
        return [GraspTarget(i, _pose(g.pose_world, i), _q(c.q, i, model.dof),
                            _dofs(g.pregrasp_dofs, i))
                for i, (g, c) in enumerate(zip(grasps.grasps, grasps.checks, strict=True))]
    if isinstance(grasps, Mapping):
        checks = (("robot", ps.robot.name), ("scene", ps.scene.name), ("hand", ps.scene.hand))
        for key, want in checks:
            have = grasps.get(key)
            if have is not None and str(have) != want:
                raise FileFormatError(f"grasps were planned for {key} '{have}', not for this "
                                      f"scene's '{want}'")
        items = grasps.get("grasps")
        if not isinstance(items, Sequence) or isinstance(items, str):
            raise FileFormatError("grasps file has no 'grasps' list")
        _check_names(grasps.get("joint_names"), model, "grasps file")
        return [_from_mapping(g, i, model) if isinstance(g, Mapping) else _bad(g, i)
                for i, g in enumerate(items)]
    if isinstance(grasps, Sequence) and not isinstance(grasps, str):
        out = []
        for i, g in enumerate(grasps):
            if isinstance(g, GraspTarget):
                out.append(GraspTarget(i, _pose(g.pose_world, i), _q(g.q, i, model.dof),
                                       _dofs(g.hand_dofs, i)))
            elif isinstance(g, Mapping):
                out.append(_from_mapping(g, i, model))
            elif hasattr(g, "pose_world"):  # a planner Grasp
                out.append(GraspTarget(i, _pose(g.pose_world, i), None,
                                       _dofs(getattr(g, "pregrasp_dofs", None), i)))
            else:
                _bad(g, i)
        return out
    raise InputError(f"cannot read grasps from a {type(grasps).__name__}")


def _bad(g, i: int):
    raise InputError(f"grasp {i} is a {type(g).__name__}, not a grasp")
