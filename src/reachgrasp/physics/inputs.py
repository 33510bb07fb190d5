"""Validated inputs of the lift tests: a grasp (hand pose and DOFs) and an arm path."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from reachgrasp.errors import InputError

__all__ = ["GraspSpec", "grasp_spec", "finite_array", "joint_path", "resolve"]


@dataclass(frozen=True)
class GraspSpec:
    """A grasp for physics: hand root pose ``pose_object`` (4x4, object frame, m) and the DOF
    values to start closing from (``start_dofs``: the planner's pre-grasp DOFs when known,
    else the grasp's DOFs)."""

    pose_object: np.ndarray
    start_dofs: np.ndarray


def _field(grasp, name: str):
    if isinstance(grasp, Mapping):
        return grasp.get(name)
    return getattr(grasp, name, None)


def finite_array(what: str, value, shape: tuple) -> np.ndarray:
    """``value`` as a float array of ``shape`` with finite entries; a one-line InputError
    naming ``what`` otherwise."""
    try:
        a = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise InputError(f"{what} is not numeric") from None
    if a.shape != shape:
        raise InputError(f"{what} has shape {a.shape}, expected {shape}")
    if not np.all(np.isfinite(a)):
        raise InputError(f"{what} has NaN or infinite values")
    return a


def grasp_spec(grasp, hand) -> GraspSpec:
    """A :class:`GraspSpec` from a :class:`~reachgrasp.grasping.results.Grasp`, a grasps.json
    entry (mapping with ``pose_object`` and ``dofs``, optional ``pregrasp_dofs``) or a
    GraspSpec; raises :class:`InputError` with a one-line message on bad input."""
    if isinstance(grasp, GraspSpec):
        pose, dofs = grasp.pose_object, grasp.start_dofs
    else:
        pose = _field(grasp, "pose_object")
        dofs = _field(grasp, "pregrasp_dofs")
        if dofs is None:
            dofs = _field(grasp, "dofs")
    if pose is None:
        raise InputError("grasp has no pose_object (4x4 hand pose in the object frame)")
    if dofs is None:
        raise InputError(f"grasp has no dofs ({hand.n_dofs} values for hand {hand.name})")
    T = finite_array("grasp pose_object", pose, (4, 4))
    R = T[:3, :3]
    if not (np.allclose(R.T @ R, np.eye(3), atol=1e-5) and np.linalg.det(R) > 0
            and np.allclose(T[3], [0, 0, 0, 1])):
        raise InputError("grasp pose_object is not a rigid transform")
    d = finite_array("grasp dofs", dofs, (hand.n_dofs,))
    lo, hi = hand.dof_limits[:, 0], hand.dof_limits[:, 1]
    if np.any(d < lo - 1e-6) or np.any(d > hi + 1e-6):
        raise InputError(f"grasp dofs {np.round(d, 4).tolist()} are outside the limits of "
                         f"hand {hand.name}")
    return GraspSpec(T, np.clip(d, lo, hi))


def joint_path(path, dof: int, lower: np.ndarray, upper: np.ndarray) -> np.ndarray:
    """A joint-space path ``(n, dof)`` (n >= 1, finite, within limits); InputError if not."""
    try:
        P = np.asarray(path, dtype=float)
    except (TypeError, ValueError):
        raise InputError("arm path is not a list of joint configurations") from None
    if P.ndim != 2 or P.shape[1] != dof or len(P) == 0:
        raise InputError(f"arm path must be a list of configurations of {dof} joint values, "
                         f"got shape {P.shape}")
    if not np.all(np.isfinite(P)):
        raise InputError("arm path has NaN or infinite joint values")
    bad = np.any((P < lower - 1e-6) | (P > upper + 1e-6), axis=1)
    if bad.any():
        raise InputError(f"arm path configuration {int(np.argmax(bad))} is outside the joint "
                         "limits")
    return P


def resolve(hand, obj):
    """(Hand, GraspObject) from names / specs or already loaded ones."""
    from reachgrasp.grasping.hands import load_hand
    from reachgrasp.grasping.objects import load_object

    return (load_hand(hand) if isinstance(hand, str) else hand,
            load_object(obj) if isinstance(obj, str) else obj)
