"""Typed results of a motion plan (one grasp) and of plan attempts (grasps in order)."""

from __future__ import annotations

from dataclasses import dataclass, field
from enum import StrEnum

import numpy as np

__all__ = ["Outcome", "MotionPlan", "PlanAttempts", "path_length", "interpolate_path"]


class Outcome(StrEnum):
    """How an attempt ended."""

    PLANNED = "planned"
    NO_PREGRASP_IK = "no_pregrasp_ik"  # no collision-free arm configuration at the pre-grasp
    APPROACH_BLOCKED = "approach_blocked"  # no pre-grasp configuration with a clear approach
    TIMEOUT = "timeout"  # no path within the attempt's time limit
    START_IN_COLLISION = "start_in_collision"  # the start collides with the hand at its opening


def path_length(path: np.ndarray) -> float:
    """Sum of Euclidean joint-space segment lengths of ``path (M, dof)`` (rad)."""
    P = np.asarray(path, dtype=float)
    return float(np.linalg.norm(np.diff(P, axis=0), axis=1).sum()) if len(P) > 1 else 0.0


def interpolate_path(path: np.ndarray, step: float) -> np.ndarray:
    """``path (M, dof)`` with states inserted so that neighbours are at most ``step`` apart."""
    P = np.asarray(path, dtype=float)
    if len(P) < 2:
        return P.copy()
    out = [P[:1]]
    for a, b in zip(P[:-1], P[1:], strict=True):
        n = max(1, int(np.ceil(np.linalg.norm(b - a) / step - 1e-9)))
        t = (np.arange(1, n) / n)[:, None]
        out.append(a + t * (b - a))
        out.append(b[None])
    return np.vstack(out)


@dataclass
class MotionPlan:
    """One grasp's attempt.

    ``path (M, dof)`` runs from the start configuration through the pre-grasp configuration
    (row ``approach_index``) to the grasp configuration (last row), ``joint_names`` order; it
    is empty when ``success`` is False. Times in seconds; ``length`` in rad.
    """

    grasp_index: int
    success: bool
    outcome: Outcome
    reason: str
    joint_names: list[str]
    path: np.ndarray
    approach_index: int = -1
    length: float = 0.0
    seconds: float = 0.0
    goal_seconds: float = 0.0  # pre-grasp IK
    approach_seconds: float = 0.0
    rrt_seconds: float = 0.0
    simplify_seconds: float = 0.0
    goals: int = 0  # pre-grasp configurations found by IK
    clear_goals: int = 0  # of those, with a clear approach (the RRT's goal states)
    hand_dofs: np.ndarray | None = None  # hand opening held along the path (None: the
    # robot's own hand links, as its URDF holds them)

    def to_dict(self) -> dict:
        return {"grasp_index": self.grasp_index, "planned": self.success,
                "outcome": str(self.outcome), "reason": self.reason,
                "plan_seconds": self.seconds, "length_rad": self.length,
                "approach_index": self.approach_index, "joint_names": list(self.joint_names),
                "path": self.path.tolist(),
                "timing": {"goal_ik": self.goal_seconds, "approach": self.approach_seconds,
                           "rrt": self.rrt_seconds, "simplify": self.simplify_seconds},
                "goals": self.goals, "clear_goals": self.clear_goals,
                "hand_dofs": None if self.hand_dofs is None else
                [float(x) for x in self.hand_dofs]}


@dataclass
class PlanAttempts:
    """Grasps tried in order until one planned. ``attempts`` counts the grasps tried
    (including the successful one); ``first_valid`` is that grasp's index or None."""

    tried: list[MotionPlan] = field(default_factory=list)
    seconds: float = 0.0

    @property
    def attempts(self) -> int:
        return len(self.tried)

    @property
    def plan(self) -> MotionPlan | None:
        return next((p for p in self.tried if p.success), None)

    @property
    def first_valid(self) -> int | None:
        p = self.plan
        return None if p is None else p.grasp_index

    def to_dict(self) -> dict:
        return {"attempts": self.attempts, "first_valid": self.first_valid,
                "seconds": self.seconds,
                "tried": [{"attempt": i + 1, **p.to_dict()} for i, p in enumerate(self.tried)]}
