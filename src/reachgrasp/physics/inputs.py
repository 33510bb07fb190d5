"""Validated inputs of the lift tests: a grasp (hand pose and DOFs) and an arm path."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import replace

import numpy as np

from reachgrasp.errors import InputError
from reachgrasp.grasp_file import GraspRecord, parse_grasp

__all__ = ["grasp_spec", "finite_array", "joint_path", "resolve"]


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


def grasp_spec(grasp, hand, index: int | None = None) -> GraspRecord:
    """The grasp to lift, checked against ``hand``: a :class:`~reachgrasp.grasp_file.
    GraspRecord` whose ``pose_object`` (4x4, object frame, m) is a rigid transform and whose
    :attr:`~reachgrasp.grasp_file.GraspRecord.start_dofs` (``pregrasp_dofs`` when known,
    else ``dofs``; clipped to the hand's limits) are the DOFs to start closing from.

    ``grasp``: a GraspRecord, a planner :class:`~reachgrasp.grasping.results.Grasp` or a
    grasps.json entry (mapping with ``pose_object`` and ``dofs``, optional
    ``pregrasp_dofs``); ``index`` names it in errors (default: the record's own). Raises
    :class:`InputError` with a one-line message on bad input."""
    if not isinstance(grasp, GraspRecord):
        entry = dict(grasp) if isinstance(grasp, Mapping) else {
            k: getattr(grasp, k, None) for k in ("pose_object", "pregrasp_dofs", "dofs")}
        grasp = parse_grasp(entry, 0 if index is None else index)
    i = grasp.index if index is None else index
    dofs = grasp.start_dofs
    if grasp.pose_object is None:
        raise InputError(f"grasp {i} has no pose_object (4x4 hand pose in the object frame)")
    if dofs is None:
        raise InputError(f"grasp {i} has no dofs ({hand.n_dofs} values for hand {hand.name})")
    d = finite_array(f"grasp {i} dofs", dofs, (hand.n_dofs,))
    lo, hi = hand.dof_limits[:, 0], hand.dof_limits[:, 1]
    if np.any(d < lo - 1e-6) or np.any(d > hi + 1e-6):
        raise InputError(f"grasp {i} dofs {np.round(d, 4).tolist()} are outside the limits of "
                         f"hand {hand.name}")
    return replace(grasp, pregrasp_dofs=np.clip(d, lo, hi))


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
