"""A collision-free ready pose near the middle of the joint ranges.

:func:`find_ready_pose` tries the middle of every joint's range first (0 for a continuous
joint), then random configurations drawn ever wider around it, and returns the first that is
free of collision (self, fixtures and whatever the checker holds) and keeps every chain
frame's origin on or above the base plane (z >= 0 in the base frame: a robot standing on its
base never starts with a link below it). Configurations in ``model.joint_names`` order
(rad or m).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from reachgrasp.robots.collision import CollisionModel
from reachgrasp.robots.kinematics import frame_poses

__all__ = ["ReadyPose", "find_ready_pose"]


@dataclass(frozen=True)
class ReadyPose:
    """``q (dof,)`` found (None when none); ``distance``: its largest joint offset from the
    middle as a fraction of the half-range (0: the middle itself); ``tried``: candidates
    checked."""

    q: np.ndarray | None
    distance: float
    tried: int


def _middle(col: CollisionModel) -> tuple[np.ndarray, np.ndarray]:
    m = col.model
    mid = np.where(m.continuous, 0.0, 0.5 * (m.lower + m.upper))
    half = np.where(m.continuous, np.pi, 0.5 * (m.upper - m.lower))
    return mid, half


def _above_base(col: CollisionModel, Q: np.ndarray) -> np.ndarray:
    F = frame_poses(col.model, Q)  # (N, frames, 4, 4)
    return np.all(F[:, 1:, 2, 3] >= -1e-9, axis=1)


def find_ready_pose(col: CollisionModel, samples: int = 4000, seed: int = 0) -> ReadyPose:
    """The collision-free configuration nearest the middle of the joint ranges (see module
    docstring) among the middle and ``samples`` random draws around it."""
    m = col.model
    mid, half = _middle(col)
    rng = np.random.default_rng(seed)
    scale = np.repeat(np.linspace(0.05, 1.0, 20), max(1, samples // 20))
    u = rng.uniform(-1.0, 1.0, size=(len(scale), m.dof)) * scale[:, None]
    Q = np.vstack([mid[None], mid + u * half])
    Q = np.clip(Q, m.lower, m.upper)
    dist = np.max(np.abs(Q - mid) / np.where(half > 0, half, 1.0), axis=1)
    order = np.argsort(dist, kind="stable")
    Q, dist = Q[order], dist[order]
    tried = 0
    for a in range(0, len(Q), 500):
        part = Q[a:a + 500]
        ok = ~np.asarray(col.in_collision(part)) & _above_base(col, part)
        tried += len(part)
        if ok.any():
            i = int(np.argmax(ok))
            return ReadyPose(part[i].copy(), float(dist[a + i]), tried)
    return ReadyPose(None, float("nan"), tried)
