"""The straight Cartesian approach from the pre-grasp to the grasp.

The reachability link moves along the straight line from its pre-grasp pose to its grasp
pose (same orientation) through waypoints at most ``approach_step`` metres apart. Each
waypoint is solved by IK seeded with the previous one (no restarts, so the arm follows one
continuous branch); a joint change larger than ``max_joint_step`` between two waypoints
breaks the approach. Each segment between waypoints is checked at ``check_step``: with the
``approach`` checker (nothing touched, the target included) up to the last waypoint before
the grasp, with the ``arrive`` checker (the hand may touch the target) over the last step.
The whole approach of all candidates runs in one compiled call.
"""

from __future__ import annotations

from dataclasses import dataclass

import numba as nb
import numpy as np

from reachgrasp.motion.validity import scratch, segment_ok
from reachgrasp.robots.ik_kernels import EMPTY_COLLISION, IKParams, JointLimits, ik_work, solve_one
from reachgrasp.robots.kinematics import chain_arrays

__all__ = ["ApproachResult", "approach_paths", "line_targets"]

OK, IK_LOST, JUMP, BLOCKED, ARRIVE_BLOCKED = 0, 1, 2, 3, 4


@dataclass
class ApproachResult:
    """Per pre-grasp candidate: ``paths[i] (n + 1, dof)`` from the pre-grasp configuration to
    the grasp configuration, or None with ``reasons[i]``."""

    paths: list[np.ndarray | None]
    reasons: list[str]


def line_targets(pre_link: np.ndarray, grasp_link: np.ndarray, step: float) -> np.ndarray:
    """Waypoint poses ``(n, 4, 4)`` after the pre-grasp, the last one the grasp itself."""
    p0, p1 = pre_link[:3, 3], grasp_link[:3, 3]
    n = max(1, int(np.ceil(np.linalg.norm(p1 - p0) / step - 1e-9)))
    T = np.repeat(np.asarray(grasp_link, float)[None], n, axis=0)
    T[:, :3, 3] = p0 + (p1 - p0) * (np.arange(1, n + 1) / n)[:, None]
    return T


@nb.njit(cache=True)
def _wrap(x):
    return (x + np.pi) % (2 * np.pi) - np.pi


@nb.njit(cache=True)
def _track(Q0, targets, lower, upper, cont, chain, tol_p, tol_r, max_iter, w, max_jump,
           step, cargs, arrive_args, empty, paths, status, fail_at):
    J = chain.origins.shape[0]
    K, dof = Q0.shape
    n = targets.shape[0]
    work = ik_work(J, dof, 0, 0)
    frames, pre, inv_e = scratch(J, cargs[4].shape[0])
    lim = JointLimits(lower, upper, cont)
    prm = IKParams(tol_p, tol_r, max_iter, 0, 0, w, False)
    seed = np.empty(dof)
    q = np.empty(dof)
    for c in range(K):
        status[c] = OK
        fail_at[c] = -1
        for i in range(dof):
            paths[c, 0, i] = Q0[c, i]
        for k in range(n):
            prev = paths[c, k]
            for i in range(dof):
                seed[i] = _wrap(prev[i]) if cont[i] else prev[i]
            ok, _, _, _ = solve_one(targets[k], seed, True, np.uint64(1), chain, lim, prm,
                                    empty, q, work)
            if not ok:
                status[c] = IK_LOST
                fail_at[c] = k + 1
                break
            jump = 0.0
            for i in range(dof):
                d = q[i] - prev[i]
                if cont[i]:
                    d = _wrap(d)
                q[i] = prev[i] + d
                jump = max(jump, abs(d))
            if jump > max_jump:
                status[c] = JUMP
                fail_at[c] = k + 1
                break
            if k < n - 1:
                good = segment_ok(prev, q, step, True, *cargs, frames, pre, inv_e)
            else:
                good = segment_ok(prev, q, step, True, *arrive_args, frames, pre, inv_e)
            if not good:
                status[c] = BLOCKED if k < n - 1 else ARRIVE_BLOCKED
                fail_at[c] = k + 1
                break
            for i in range(dof):
                paths[c, k + 1, i] = q[i]


def approach_paths(ms, checkers, grasp_link: np.ndarray, pre_link: np.ndarray, Q0: np.ndarray
                   ) -> ApproachResult:
    """Approach paths from each pre-grasp configuration ``Q0 (K, dof)`` (which solve
    ``pre_link``) to ``grasp_link`` (reachability link poses, 4x4, base frame), checked with
    ``checkers.approach`` and, over the last step, ``checkers.arrive``."""
    cfg = ms.config
    model = ms.model
    s = ms.track_ik.settings
    T = line_targets(pre_link, grasp_link, cfg.approach_step)
    n = len(T)
    Q0 = np.ascontiguousarray(Q0, dtype=float).reshape(-1, model.dof)
    K = len(Q0)
    paths = np.zeros((K, n + 1, model.dof))
    status = np.zeros(K, dtype=np.int64)
    fail_at = np.zeros(K, dtype=np.int64)
    _track(Q0, T, model.lower, model.upper, model.continuous, chain_arrays(model),
           s.position_tolerance, s.rotation_tolerance, s.max_iterations, s.rotation_weight,
           cfg.max_joint_step, cfg.check_step, checkers.approach.args, checkers.arrive.args,
           EMPTY_COLLISION, paths, status, fail_at)
    length = float(np.linalg.norm(grasp_link[:3, 3] - pre_link[:3, 3]))
    out, reasons = [], []
    for c in range(K):
        where = f"{fail_at[c] * length / n:.3f} m along the approach"
        reasons.append({OK: "", IK_LOST: f"IK lost the line {where}",
                        JUMP: f"joint jump above {cfg.max_joint_step:.2f} rad {where}",
                        BLOCKED: f"collision {where}",
                        ARRIVE_BLOCKED: "collision when arriving at the grasp"}[int(status[c])])
        out.append(paths[c].copy() if status[c] == OK else None)
    return ApproachResult(out, reasons)
