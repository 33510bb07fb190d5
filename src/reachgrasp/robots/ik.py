"""Batched, collision-aware inverse kinematics (Levenberg-Marquardt with restarts, numba).

For each target pose of the model's tip (4x4, base frame, metres) the solver runs a damped
least-squares / Levenberg-Marquardt iteration with adaptive damping, joint limits (clamped;
continuous joints wrapped to [-pi, pi]) and random restarts. A converged configuration is
accepted only if it passes the collision check (self-collision and fixtures); otherwise the
solver restarts. Targets outside the tip's sampled workspace (position, and direction of the
last joint's axis at that position) are reported unreachable at once.

Results are deterministic for a given ``seed`` whatever the number of threads: target ``i``
draws its restarts from a generator seeded with ``(seed, i)``.

Example::

    solver = IKSolver(model, collision)
    res = solver.solve(targets)          # targets (N, 4, 4)
    res.success, res.q, res.position_error, res.rotation_error
"""

from __future__ import annotations

from dataclasses import dataclass

import numba as nb
import numpy as np

from reachgrasp.errors import InputError
from reachgrasp.robots.collision import CollisionModel
from reachgrasp.robots.ik_kernels import (
    EMPTY_COLLISION,
    IKOutput,
    IKParams,
    JointLimits,
    TipChecks,
    solve_batch,
)
from reachgrasp.robots.kinematics import chain_arrays
from reachgrasp.robots.model import RobotModel
from reachgrasp.robots.reach_prefilter import ReachPrefilter
from reachgrasp.transforms import invert

__all__ = ["IKSettings", "IKResult", "IKSolver"]


@dataclass(frozen=True)
class IKSettings:
    """Solver settings. Tolerances in metres and radians."""

    position_tolerance: float = 1e-3
    rotation_tolerance: float = 1e-2
    max_iterations: int = 30
    restarts: int = 16
    collision_restarts: int = 100  # total starts allowed once a pose converged in collision
    rotation_weight: float = 0.3  # metres per radian in the LM residual
    check_collision: bool = True
    workspace_prefilter: bool = True


@dataclass
class IKResult:
    """Per-target results; ``q`` rows are NaN where ``success`` is False."""

    success: np.ndarray  # (N,) bool
    q: np.ndarray  # (N, dof)
    position_error: np.ndarray  # (N,) m
    rotation_error: np.ndarray  # (N,) rad
    attempts: np.ndarray  # (N,) number of starts used (0: rejected by the workspace filter)


# ------------------------------------------------------------------------ public API
class IKSolver:
    """Collision-aware IK for the tip of ``model``.

    Parameters
    ----------
    model: robot chain; targets are poses of ``model.tip`` in ``model.base``.
    collision: collision checker (self + fixtures); ``None`` disables collision checks.
    settings: tolerances and budgets.
    """

    def __init__(self, model: RobotModel, collision: CollisionModel | None = None,
                 settings: IKSettings | None = None, workspace_samples: int = 400_000,
                 workspace_voxel: float = 0.04) -> None:
        self.model = model
        self.collision = collision
        self.settings = settings or IKSettings()
        self._chain = chain_arrays(model)
        self._prefilter = (ReachPrefilter(model, workspace_samples, workspace_voxel)
                           if self.settings.workspace_prefilter else None)

    def maybe_reachable(self, targets: np.ndarray) -> np.ndarray:
        """Cheap necessary condition for ``targets`` ``(N, 4, 4)`` (or positions ``(N, 3)``):
        inside the dilated sampled reach of the tip, in position and in tool-axis direction
        (all True without the prefilter)."""
        if self._prefilter is None:
            return np.ones(len(np.asarray(targets)), dtype=bool)
        return self._prefilter.maybe_reachable(targets)

    def solve(self, targets: np.ndarray, seeds: np.ndarray | None = None, seed: int = 0,
              settings: IKSettings | None = None) -> IKResult:
        """Solve for ``targets (N, 4, 4)`` (or one 4x4); ``seeds (N, dof)`` may hold NaN rows."""
        s = settings or self.settings
        Ts = np.asarray(targets, dtype=np.float64)
        if Ts.ndim == 2:
            Ts = Ts[None]
        if Ts.ndim != 3 or Ts.shape[1:] != (4, 4):
            raise InputError(f"targets must be (N, 4, 4) poses, got shape {np.shape(targets)}")
        if not np.all(np.isfinite(Ts)):
            raise InputError("target poses contain NaN or infinite values")
        R = Ts[:, :3, :3]
        if np.abs(np.einsum("nij,nkj->nik", R, R) - np.eye(3)).max(initial=0) > 1e-6:
            raise InputError("target rotations are not orthonormal")
        N, dof = len(Ts), self.model.dof
        if seeds is None:
            S = np.zeros((N, dof))
            has = np.zeros(N, dtype=np.bool_)
        else:
            S = np.asarray(seeds, dtype=np.float64).reshape(N, dof)
            has = np.all(np.isfinite(S), axis=1)
            S = np.where(np.isfinite(S), S, 0.0)
        skip = ~self.maybe_reachable(Ts) if s.workspace_prefilter else \
            np.zeros(N, dtype=bool)
        col = self.collision
        check = bool(s.check_collision and col is not None and len(col.pair_s) > 0)
        arrays = col.arrays() if col is not None else EMPTY_COLLISION
        tip_inv = np.ascontiguousarray(invert(self.model.tip_offset))
        if col is not None:
            ts_s, ts_e, rs_s, rs_e, e_inv = col.tip_static_pairs()
            tip = TipChecks(tip_inv, e_inv, ts_s, ts_e, rs_s, rs_e)
        else:
            none = np.zeros(0, np.int64)
            tip = TipChecks(tip_inv, np.zeros((0, 4, 4)), none, none, none, none)
        out = IKOutput(np.empty((N, dof)), np.zeros(N, dtype=np.bool_), np.empty(N),
                       np.empty(N), np.empty(N, dtype=np.int64))
        prm = IKParams(float(s.position_tolerance), float(s.rotation_tolerance),
                       int(s.max_iterations), int(s.restarts), int(s.collision_restarts),
                       float(s.rotation_weight), check)
        lim = JointLimits(self.model.lower, self.model.upper, self.model.continuous)
        solve_batch(np.ascontiguousarray(Ts), np.ascontiguousarray(S), has,
                     int(seed) & 0xFFFFFFFF, skip, self._chain, lim, prm, arrays, tip, out,
                     _chunk(N))
        return IKResult(out.ok, out.q, out.perr, out.rerr, out.att)


def _chunk(n: int) -> int:
    """Targets per parallel work item (and scratch set): up to 64, and at least four items
    per thread so that small batches still use every thread. Results do not depend on it."""
    return max(1, min(64, -(-n // (4 * nb.get_num_threads()))))
