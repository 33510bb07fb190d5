"""Pre-grasp poses and the set of arm configurations that reach them.

The pre-grasp is the grasp pulled back along the hand's approach direction by
``pregrasp_distance``: hand root pose ``T_pre = T_grasp`` with its origin moved by
``-distance * R_grasp @ a`` (``a`` the approach direction in the hand root frame). The
reachability link pose of a hand pose ``T`` is ``T @ hand_to_link`` (base frame, metres).
"""

from __future__ import annotations

import numpy as np

__all__ = ["pregrasp_pose", "joint_distance", "pregrasp_goals"]


def pregrasp_pose(pose_world: np.ndarray, approach_dir: np.ndarray, distance: float
                  ) -> np.ndarray:
    """Hand root pose (4x4, base frame) ``distance`` metres back along the approach."""
    T = np.array(pose_world, dtype=float)
    T[:3, 3] -= distance * (T[:3, :3] @ np.asarray(approach_dir, float))
    return T


def joint_distance(A: np.ndarray, B: np.ndarray, continuous: np.ndarray) -> np.ndarray:
    """Euclidean joint-space distance (rad), continuous joints taken the short way round;
    ``A (..., dof)`` and ``B (..., dof)`` broadcast."""
    D = np.asarray(A, float) - np.asarray(B, float)
    D = np.where(continuous, (D + np.pi) % (2 * np.pi) - np.pi, D)
    return np.linalg.norm(D, axis=-1)


def pregrasp_goals(solver, model, link_pose: np.ndarray, hints: list[np.ndarray], samples: int,
                   max_goals: int, separation: float, seed: int, valid=None) -> np.ndarray:
    """Distinct collision-free IK solutions ``(K, dof)`` (K <= ``max_goals``) of the
    reachability link pose ``link_pose`` (4x4, base frame).

    ``samples`` IK starts: the ``hints`` first (e.g. the grasp's own configuration and the
    start configuration), the rest random (drawn from ``seed``). Solutions closer than
    ``separation`` (rad) to one kept before are dropped; hint-seeded ones are kept first.
    ``valid``, if given, maps ``(N, dof)`` to a boolean mask of solutions to keep (checks the
    solver's collision model does not make).
    """
    n = max(int(samples), len(hints))
    seeds = np.full((n, model.dof), np.nan)
    for i, h in enumerate(hints):
        seeds[i] = h
    res = solver.solve(np.repeat(np.asarray(link_pose, float)[None], n, axis=0), seeds=seeds,
                       seed=seed)
    ok = res.success.copy()
    if valid is not None and ok.any():
        ok[ok] = valid(res.q[ok])
    kept: list[np.ndarray] = []
    for j in np.flatnonzero(ok):
        q = res.q[int(j)]
        if all(joint_distance(q, k, model.continuous) >= separation for k in kept):
            kept.append(q)
            if len(kept) >= max_goals:
                break
    return np.array(kept).reshape(-1, model.dof)
