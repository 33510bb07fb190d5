"""Closing a candidate into a grasp: autograsp where annealing left the hand, then retries.

GraspIt closes the hand where the annealed state put it (:func:`close_candidate` with
``retry=False``). With ``retry=True`` a candidate whose closed grasp is not in force closure
is tried again, in this order, and the first retry in force closure that ``keep`` accepts
is kept (otherwise the plain closing):

1. ``"approach"``: the hand, posture held, moves along its approach direction until just
   before contact (4 mm steps, up to 4 cm) and closes;
2. ``"open-approach"``: the hand opens (each closing DOF at its open limit; held DOFs such as
   the Barrett spread keep their value; where the open hand would collide it first backs
   off along the approach line, up to 4 cm), moves in until just before contact (up to 8 cm)
   and closes: the fingers wrap the object from the palm outward.

Object frame, metres and radians, as :mod:`reachgrasp.grasping.world`.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from reachgrasp.grasping.autograsp import approach_to_contact, autograsp
from reachgrasp.grasping.contacts import Contact
from reachgrasp.grasping.world import is_legal

__all__ = ["ClosedGrasp", "CLOSINGS", "close_candidate", "open_dofs"]

#: how a grasp was closed: where annealing left it, or after one of the two retries
CLOSINGS = ("annealed", "approach", "open-approach")
APPROACH_STEP = 0.004    # m
APPROACH_MAX = 0.04      # m, posture held
OPEN_APPROACH_MAX = 0.08  # m, hand open
BACK_OFF_MAX = 0.04      # m, to find a collision-free start for the open hand


@dataclass
class ClosedGrasp:
    """A closed candidate: hand ``pose`` (4x4, object frame), DOF and joint values after
    autograsp, real ``contacts``, 6-D ``epsilon`` / ``volume``, the distance ``approach_m``
    (m) the hand moved along its approach direction, and ``closing`` (one of
    :data:`CLOSINGS`)."""

    pose: np.ndarray
    dofs: np.ndarray
    joints: np.ndarray
    contacts: list[Contact]
    epsilon: float
    volume: float
    approach_m: float = 0.0
    closing: str = "annealed"

    @property
    def force_closure(self) -> bool:
        return self.epsilon > 0


def open_dofs(hand, dofs: np.ndarray) -> np.ndarray:
    """``dofs`` with every closing DOF at its open limit (held DOFs unchanged)."""
    d = np.asarray(dofs, dtype=float).copy()
    close = np.asarray(hand.dof_closing, float)
    lo, hi = hand.dof_limits[:, 0], hand.dof_limits[:, 1]
    d = np.where(close > 0, lo, np.where(close < 0, hi, d))
    return d


def close_candidate(hand, world, T_hand: np.ndarray, dofs: np.ndarray, joints: np.ndarray,
                    quality: Callable[[list[Contact]], tuple[float, float]],
                    points_per_link: int = 2, retry: bool = False,
                    keep: Callable[[np.ndarray], bool] | None = None) -> ClosedGrasp:
    """Close the hand at ``T_hand`` from ``dofs`` (joint values ``joints``); with ``retry``,
    the retries of the module docstring. ``quality(contacts)`` gives (epsilon, volume);
    ``keep(pose)`` may reject a retried pose (e.g. one that left the reachable region)."""
    T = np.asarray(T_hand, dtype=float)
    ag = autograsp(hand, world, T, dofs, max_points_per_link=points_per_link)
    eps, vol = quality(ag.contacts)
    plain = ClosedGrasp(ag.pose, ag.dofs, ag.joints, ag.contacts, eps, vol)
    if not retry or eps > 0:
        return plain
    opened = open_dofs(hand, dofs)
    tries = [("approach", dofs, joints, APPROACH_MAX),
             ("open-approach", opened, hand.joint_values(opened), OPEN_APPROACH_MAX)]
    for how, d0, q0, reach in tries:
        start: np.ndarray | None = T
        back = 0.0
        if how == "open-approach":
            start, back = _legal_start(hand, world, T, q0)
        if start is None:
            continue
        T2, moved = approach_to_contact(hand, world, start, q0, step=APPROACH_STEP,
                                        max_distance=reach)
        if how == "approach" and moved <= 0:
            continue  # already touching: closing again changes nothing
        moved -= back
        ag = autograsp(hand, world, T2, d0, max_points_per_link=points_per_link)
        eps2, vol2 = quality(ag.contacts)
        if eps2 > 0 and (keep is None or keep(ag.pose)):
            return ClosedGrasp(ag.pose, ag.dofs, ag.joints, ag.contacts, eps2, vol2, moved,
                               how)
    return plain


def _legal_start(hand, world, T: np.ndarray, q: np.ndarray) -> tuple[np.ndarray | None, float]:
    """``T`` or the first pose behind it along the approach line (4 mm steps, up to
    :data:`BACK_OFF_MAX`) where the hand with joint values ``q`` is collision-free, and the
    distance backed off (m); ``(None, 0.0)`` when there is none."""
    d = T[:3, :3] @ hand.approach[:3, 2]
    for k in range(int(round(BACK_OFF_MAX / APPROACH_STEP)) + 1):
        Tb = T.copy()
        Tb[:3, 3] -= d * (k * APPROACH_STEP)
        if is_legal(hand, world, Tb, q):
            return Tb, k * APPROACH_STEP
    return None, 0.0
