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
from reachgrasp.robots.collision import CollisionModel, _collides_one, _prim_sdf
from reachgrasp.robots.kinematics import (
    _mul,
    chain_arrays,
    forward_kinematics,
    jacobian,
    tip_jacobian,
    tip_pose,
)
from reachgrasp.robots.model import RobotModel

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


# ------------------------------------------------------------------------ kernels
@nb.njit(cache=True, inline="always")
def _next(state):
    """splitmix64 step: returns (new state, uniform float in [0, 1))."""
    state = (state + np.uint64(0x9E3779B97F4A7C15)) & np.uint64(0xFFFFFFFFFFFFFFFF)
    z = state
    z = ((z ^ (z >> np.uint64(30))) * np.uint64(0xBF58476D1CE4E5B9)) & np.uint64(
        0xFFFFFFFFFFFFFFFF)
    z = ((z ^ (z >> np.uint64(27))) * np.uint64(0x94D049BB133111EB)) & np.uint64(
        0xFFFFFFFFFFFFFFFF)
    z = z ^ (z >> np.uint64(31))
    return state, (z >> np.uint64(11)) * (1.0 / 9007199254740992.0)


@nb.njit(cache=True, inline="always")
def _pose_error(Tt, T, e, w):
    """Residual e = [p_t - p; w * log(R_t R^T)] (base frame); returns (|dp|, angle)."""
    e[0] = Tt[0, 3] - T[0, 3]
    e[1] = Tt[1, 3] - T[1, 3]
    e[2] = Tt[2, 3] - T[2, 3]
    # R_err = R_t R^T (entries as scalars: the kernel allocates nothing)
    r00 = Tt[0, 0] * T[0, 0] + Tt[0, 1] * T[0, 1] + Tt[0, 2] * T[0, 2]
    r11 = Tt[1, 0] * T[1, 0] + Tt[1, 1] * T[1, 1] + Tt[1, 2] * T[1, 2]
    r22 = Tt[2, 0] * T[2, 0] + Tt[2, 1] * T[2, 1] + Tt[2, 2] * T[2, 2]
    r01 = Tt[0, 0] * T[1, 0] + Tt[0, 1] * T[1, 1] + Tt[0, 2] * T[1, 2]
    r10 = Tt[1, 0] * T[0, 0] + Tt[1, 1] * T[0, 1] + Tt[1, 2] * T[0, 2]
    r02 = Tt[0, 0] * T[2, 0] + Tt[0, 1] * T[2, 1] + Tt[0, 2] * T[2, 2]
    r20 = Tt[2, 0] * T[0, 0] + Tt[2, 1] * T[0, 1] + Tt[2, 2] * T[0, 2]
    r12 = Tt[1, 0] * T[2, 0] + Tt[1, 1] * T[2, 1] + Tt[1, 2] * T[2, 2]
    r21 = Tt[2, 0] * T[1, 0] + Tt[2, 1] * T[1, 1] + Tt[2, 2] * T[1, 2]
    c = 0.5 * (r00 + r11 + r22 - 1.0)
    c = min(1.0, max(-1.0, c))
    ang = np.arccos(c)
    vx, vy, vz = r21 - r12, r02 - r20, r10 - r01
    s = np.sqrt(vx * vx + vy * vy + vz * vz)
    if ang < 1e-6:
        f = 0.5
    elif s > 1e-6:
        f = ang / s
    else:
        f = 0.0
    if s <= 1e-6 and ang > 1e-6:  # rotation by ~pi: axis from the diagonal
        ax = np.sqrt(max(0.0, (r00 + 1) / 2))
        ay = np.sqrt(max(0.0, (r11 + 1) / 2))
        az = np.sqrt(max(0.0, (r22 + 1) / 2))
        if r01 < 0:
            ay = -ay
        if r02 < 0:
            az = -az
        vx, vy, vz = ax * ang, ay * ang, az * ang
        f = 1.0
    e[3] = w * f * vx
    e[4] = w * f * vy
    e[5] = w * f * vz
    return np.sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2]), ang


@nb.njit(cache=True, inline="always")
def _sphere_hits(M, w0, w1, w2, kind, params, radius):
    """Sphere of ``radius`` at ``(w0, w1, w2)`` against a primitive whose inverse pose is ``M``."""
    x = M[0, 0] * w0 + M[0, 1] * w1 + M[0, 2] * w2 + M[0, 3]
    y = M[1, 0] * w0 + M[1, 1] * w1 + M[1, 2] * w2 + M[1, 3]
    z = M[2, 0] * w0 + M[2, 1] * w1 + M[2, 2] * w2 + M[2, 3]
    return _prim_sdf(kind, params, x, y, z) < radius


@nb.njit(cache=True)
def _tip_static_collides(Ft, s_centre, s_radius, e_kind, e_params, e_inv, ts_s, ts_e, rs_s,
                         rs_e):
    """Spheres carried by the last chain frame (pose ``Ft``) against base-frame elements,
    and base-frame spheres against elements carried by the last frame."""
    for k in range(rs_s.shape[0]):
        i, e = rs_s[k], rs_e[k]
        c = s_centre[i]
        d0, d1, d2 = c[0] - Ft[0, 3], c[1] - Ft[1, 3], c[2] - Ft[2, 3]
        # centre in the last frame, then in the element's frame
        if _sphere_hits(e_inv[e], Ft[0, 0] * d0 + Ft[1, 0] * d1 + Ft[2, 0] * d2,
                        Ft[0, 1] * d0 + Ft[1, 1] * d1 + Ft[2, 1] * d2,
                        Ft[0, 2] * d0 + Ft[1, 2] * d1 + Ft[2, 2] * d2,
                        e_kind[e], e_params[e], s_radius[i]):
            return True
    for k in range(ts_s.shape[0]):
        i, e = ts_s[k], ts_e[k]
        c = s_centre[i]
        if _sphere_hits(e_inv[e], Ft[0, 0] * c[0] + Ft[0, 1] * c[1] + Ft[0, 2] * c[2] + Ft[0, 3],
                        Ft[1, 0] * c[0] + Ft[1, 1] * c[1] + Ft[1, 2] * c[2] + Ft[1, 3],
                        Ft[2, 0] * c[0] + Ft[2, 1] * c[1] + Ft[2, 2] * c[2] + Ft[2, 3],
                        e_kind[e], e_params[e], s_radius[i]):
            return True
    return False


@nb.njit(cache=True, inline="always")
def _chol_solve6(A, b, x):
    """Solve ``A x = b`` for a 6x6 symmetric positive definite ``A`` (overwritten)."""
    for j in range(6):
        d = A[j, j]
        for k in range(j):
            d -= A[j, k] * A[j, k]
        d = np.sqrt(max(d, 1e-300))
        A[j, j] = d
        for i in range(j + 1, 6):
            v = A[i, j]
            for k in range(j):
                v -= A[i, k] * A[j, k]
            A[i, j] = v / d
    for i in range(6):
        v = b[i]
        for k in range(i):
            v -= A[i, k] * x[k]
        x[i] = v / A[i, i]
    for i in range(5, -1, -1):
        v = x[i]
        for k in range(i + 1, 6):
            v -= A[k, i] * x[k]
        x[i] = v / A[i, i]


@nb.njit(cache=True, _nrt=False)
def _solve_one(Tt, seed_q, has_seed, rng_state, origins, axes, kinds, var, mult, offset,
               tip_offset, lower, upper, cont, tol_p, tol_r, max_iter, restarts, col_restarts, w,
               check_col, s_frame, s_centre, s_radius, e_frame, e_kind, e_params, e_pose,
               pair_s, pair_e, q_out, work):
    """Solve one target ``Tt``; returns (success, position error, rotation error, starts).

    ``work`` holds the scratch arrays of :func:`_ik_work`. The solver allocates nothing and
    its own code runs without numba's reference counting (``_nrt=False``); the kinematics
    and collision kernels it calls are allocation-free as well.
    """
    frames, pre, frames_c, pre_c, T, Tc, Jac, e, ec, q, qc, A, y, world_c, inv_e, _Ft = work
    J = origins.shape[0]
    n = lower.shape[0]
    state = rng_state
    best_p = 1e9
    best_r = 1e9
    check_it = 8
    check_cost = 0.05 ** 2  # still ~5 cm off after 8 iterations: abandon this start
    early_it = 4
    early_cost = 0.2 ** 2  # or still ~20 cm off after 4 and not converging fast
    budget = restarts + 1
    attempt = -1
    while attempt + 1 < budget:
        attempt += 1
        if attempt == 0 and has_seed:
            for i in range(n):
                q[i] = min(max(seed_q[i], lower[i]), upper[i])
        else:
            for i in range(n):
                state, u = _next(state)
                q[i] = lower[i] + u * (upper[i] - lower[i])
        tip_pose(q, origins, axes, kinds, var, mult, offset, tip_offset, frames, pre, T)
        dp, dr = _pose_error(Tt, T, e, w)
        cost = dp * dp + (w * dr) * (w * dr)
        cost0 = cost
        lam = 1e-3
        stall = 0
        for _it in range(max_iter):
            if dp < tol_p and dr < tol_r:
                break
            tip_jacobian(T, pre, axes, kinds, var, mult, Jac)
            for r in range(3, 6):
                for c in range(n):
                    Jac[r, c] *= w
            # A = J J^T + lam * diag(J J^T) + lam I ; solve A y = e ; dq = J^T y
            # Active set: a joint resting on a limit that the step pushes further out is
            # removed from the Jacobian and the step is solved again (at most twice).
            for _pass in range(3):
                for r in range(6):
                    for c in range(r, 6):
                        s = 0.0
                        for k in range(n):
                            s += Jac[r, k] * Jac[c, k]
                        A[r, c] = s
                        A[c, r] = s
                for r in range(6):
                    A[r, r] += lam * (A[r, r] + 1.0)
                _chol_solve6(A, e, y)
                blocked = False
                for k in range(n):
                    s = 0.0
                    for r in range(6):
                        s += Jac[r, k] * y[r]
                    v = q[k] + s
                    if cont[k]:  # wrap to [-pi, pi); steps are small, so one turn nearly always
                        if v >= np.pi:
                            v -= 2 * np.pi
                        elif v < -np.pi:
                            v += 2 * np.pi
                        if v >= np.pi or v < -np.pi:
                            v = (v + np.pi) % (2 * np.pi) - np.pi
                    elif (v > upper[k] and q[k] >= upper[k] - 1e-12) or \
                            (v < lower[k] and q[k] <= lower[k] + 1e-12):
                        if Jac[0, k] != 0.0 or Jac[3, k] != 0.0 or Jac[1, k] != 0.0 \
                                or Jac[4, k] != 0.0 or Jac[2, k] != 0.0 or Jac[5, k] != 0.0:
                            blocked = True
                            for r in range(6):
                                Jac[r, k] = 0.0
                    qc[k] = min(max(v, lower[k]), upper[k])
                if not blocked:
                    break
            tip_pose(qc, origins, axes, kinds, var, mult, offset, tip_offset, frames_c, pre_c,
                     Tc)
            dpc, drc = _pose_error(Tt, Tc, ec, w)
            cost_c = dpc * dpc + (w * drc) * (w * drc)
            if cost_c < cost:
                rel = (cost - cost_c) / cost
                for k in range(n):
                    q[k] = qc[k]
                for k in range(6):
                    e[k] = ec[k]
                for a in range(4):
                    for b in range(4):
                        T[a, b] = Tc[a, b]
                for j in range(J):
                    for a in range(3):
                        for b in range(4):
                            frames[j + 1, a, b] = frames_c[j + 1, a, b]
                            pre[j, a, b] = pre_c[j, a, b]
                dp, dr, cost = dpc, drc, cost_c
                lam = max(lam * 0.3, 1e-7)
                stall = stall + 1 if rel < 1e-3 else 0
            else:
                lam = min(lam * 5.0, 1e4)
                stall += 1
            if stall > 6 or (_it == check_it and cost > check_cost) or \
                    (_it == early_it and cost > early_cost and cost > 0.5 * cost0):
                break
        if dp + w * dr < best_p + w * best_r:
            best_p = dp
            best_r = dr
        if dp < tol_p and dr < tol_r:
            if check_col and _collides_one(frames, s_frame, s_centre, s_radius, e_frame,
                                           e_kind, e_params, e_pose, pair_s, pair_e, world_c,
                                           inv_e, 0.0):
                budget = max(budget, col_restarts)
                continue
            for k in range(n):
                q_out[k] = q[k]
            return True, dp, dr, attempt + 1
    return False, best_p, best_r, attempt + 1


@nb.njit(cache=True)
def _ik_work(J, n, S, E):
    """Scratch arrays of one solver thread (see :func:`_solve_one`)."""
    return (np.empty((J + 1, 4, 4)), np.empty((J, 4, 4)), np.empty((J + 1, 4, 4)),
            np.empty((J, 4, 4)), np.empty((4, 4)), np.empty((4, 4)), np.empty((6, n)),
            np.empty(6), np.empty(6), np.empty(n), np.empty(n), np.empty((6, 6)), np.empty(6),
            np.empty((S, 3)), np.empty((E, 4, 4)), np.empty((4, 4)))


@nb.njit(cache=True, _nrt=False)
def _solve_range(lo, hi, Ts, seeds, has_seed, base_seed, skip, origins, axes, kinds, var, mult,
                 offset, tip_offset, lower, upper, cont, tol_p, tol_r, max_iter, restarts,
                 col_restarts, w, check_col, s_frame, s_centre, s_radius, e_frame, e_kind,
                 e_params, e_pose, pair_s, pair_e, tip_inv, e_inv, ts_s, ts_e, rs_s, rs_e, q_out,
                 ok, perr, rerr, att, work):
    """Targets ``lo:hi`` with one set of scratch arrays (no allocation, ``_nrt=False``)."""
    Ft = work[15]
    for i in range(lo, hi):
        rejected = skip[i]
        if check_col and not rejected and ts_s.shape[0] + rs_s.shape[0] > 0:
            _mul(Ts[i], tip_inv, Ft)  # pose of the last chain frame
            rejected = _tip_static_collides(Ft, s_centre, s_radius, e_kind, e_params, e_inv,
                                            ts_s, ts_e, rs_s, rs_e)
        if rejected:
            ok[i] = False
            perr[i] = np.inf
            rerr[i] = np.inf
            att[i] = 0
            for k in range(lower.shape[0]):
                q_out[i, k] = np.nan
            continue
        st = np.uint64(base_seed) * np.uint64(0x100000001B3) + np.uint64(i) * np.uint64(
            0x9E3779B97F4A7C15)
        st, _ = _next(st)
        s, p, r, a = _solve_one(Ts[i], seeds[i], has_seed[i], st, origins, axes, kinds, var,
                                mult, offset, tip_offset, lower, upper, cont, tol_p, tol_r,
                                max_iter, restarts, col_restarts, w, check_col, s_frame,
                                s_centre, s_radius, e_frame, e_kind, e_params, e_pose, pair_s,
                                pair_e, q_out[i], work)
        ok[i] = s
        perr[i] = p
        rerr[i] = r
        att[i] = a
        if not s:
            for k in range(lower.shape[0]):
                q_out[i, k] = np.nan


@nb.njit(cache=True, parallel=True)
def _solve_batch(Ts, seeds, has_seed, base_seed, skip, origins, axes, kinds, var, mult, offset,
                 tip_offset, lower, upper, cont, tol_p, tol_r, max_iter, restarts, col_restarts, w,
                 check_col, s_frame, s_centre, s_radius, e_frame, e_kind, e_params, e_pose,
                 pair_s, pair_e, tip_inv, e_inv, ts_s, ts_e, rs_s, rs_e, q_out, ok, perr, rerr,
                 att, chunk):
    """All targets, in chunks of ``chunk`` over the threads; one scratch set per chunk."""
    N = Ts.shape[0]
    nchunks = (N + chunk - 1) // chunk
    for c in nb.prange(nchunks):
        work = _ik_work(origins.shape[0], lower.shape[0], s_frame.shape[0], e_frame.shape[0])
        _solve_range(c * chunk, min(N, (c + 1) * chunk), Ts, seeds, has_seed, base_seed, skip,
                     origins, axes, kinds, var, mult, offset, tip_offset, lower, upper, cont,
                     tol_p, tol_r, max_iter, restarts, col_restarts, w, check_col, s_frame,
                     s_centre, s_radius, e_frame, e_kind, e_params, e_pose, pair_s, pair_e,
                     tip_inv, e_inv, ts_s, ts_e, rs_s, rs_e, q_out, ok, perr, rerr, att, work)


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
        self._voxel = workspace_voxel
        self._ws = None
        if self.settings.workspace_prefilter:
            self._build_workspace(workspace_samples)

    def _build_workspace(self, n: int) -> None:
        """Workspace masks from the tip poses of ``n`` random configurations (cached per model).

        Two necessary conditions, both dilated by one bin in every direction: the tip position
        lies in a seen voxel (``workspace_voxel``), and the direction of the last joint's axis
        (rotation about it is free, so it is ignored) lies in a direction bin seen in that
        coarser position voxel (0.1 m; 8 polar bands, equal area, x 16 azimuth sectors).
        """
        key = (self.model.model_hash, n, self._voxel)
        hit = _WS_CACHE.get(key)
        if hit is not None:
            self._ws, self._dws = hit
            return
        rng = np.random.default_rng(12345)
        Q = self.model.random_configurations(n, rng)
        F = forward_kinematics(self.model, Q)
        pts = F[:, :3, 3]
        self._ws = _dilated_mask(pts, self._voxel, None)
        self._dws = None
        w = jacobian(self.model, Q[0])[3:, -1]
        if np.linalg.norm(w) > 0.5:  # last joint revolute: its axis in the tip frame
            axis = F[0, :3, :3].T @ w
            d = F[:, :3, :3] @ axis
            self._dws = (axis, _dilated_mask(pts, _DIR_VOXEL, _direction_bins(d)))
        _WS_CACHE[key] = (self._ws, self._dws)

    def maybe_reachable(self, targets: np.ndarray) -> np.ndarray:
        """Cheap necessary condition for ``targets`` ``(N, 4, 4)`` (or positions ``(N, 3)``):
        inside the dilated sampled workspace, in position and in tool-axis direction."""
        T = np.asarray(targets, float)
        pos = T[:, :3, 3] if T.ndim == 3 else T
        if self._ws is None:
            return np.ones(len(pos), dtype=bool)
        out = _mask_lookup(self._ws, pos, None)
        if T.ndim == 3 and self._dws is not None:
            axis, mask = self._dws
            out &= _mask_lookup(mask, pos, _direction_bins(T[:, :3, :3] @ axis))
        return out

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
        cargs = col.kernel_args() if col is not None else _empty_collision()
        if col is not None:
            ts_s, ts_e, rs_s, rs_e, e_inv = col.tip_static_pairs()
        else:
            ts_s = ts_e = rs_s = rs_e = np.zeros(0, np.int64)
            e_inv = np.zeros((0, 4, 4))
        from reachgrasp.transforms import invert

        tip_inv = np.ascontiguousarray(invert(self.model.tip_offset))
        q = np.empty((N, dof))
        ok = np.zeros(N, dtype=np.bool_)
        pe = np.empty(N)
        re = np.empty(N)
        att = np.empty(N, dtype=np.int64)
        o, a, k, v, m, of, to = self._chain
        _solve_batch(np.ascontiguousarray(Ts), np.ascontiguousarray(S), has,
                     int(seed) & 0xFFFFFFFF, skip, o, a, k, v, m, of, to, self.model.lower,
                     self.model.upper, self.model.continuous, s.position_tolerance,
                     s.rotation_tolerance, s.max_iterations, s.restarts, s.collision_restarts,
                     s.rotation_weight, check, *cargs, tip_inv, e_inv, ts_s, ts_e, rs_s, rs_e, q,
                     ok, pe, re, att, _chunk(N))
        return IKResult(ok, q, pe, re, att)


_WS_CACHE: dict = {}


def _chunk(n: int) -> int:
    """Targets per parallel work item (and scratch set): up to 64, and at least four items
    per thread so that small batches still use every thread. Results do not depend on it."""
    return max(1, min(64, -(-n // (4 * nb.get_num_threads()))))


_DIR_VOXEL = 0.1  # m, position voxel of the direction mask
_N_POLAR, _N_AZIM = 8, 16


def _direction_bins(d: np.ndarray) -> np.ndarray:
    """(polar band, azimuth sector) of unit vectors ``d (N, 3)``; bands equal in area."""
    pb = np.clip(np.floor((1.0 - d[:, 2]) * 0.5 * _N_POLAR), 0, _N_POLAR - 1).astype(np.int64)
    az = np.floor((np.arctan2(d[:, 1], d[:, 0]) + np.pi) / (2 * np.pi) * _N_AZIM)
    return np.stack([pb, az.astype(np.int64) % _N_AZIM], axis=1)


def _dilated_mask(pts: np.ndarray, v: float, dirs: np.ndarray | None) -> tuple:
    """Occupancy of position voxels (and direction bins), dilated by one bin each way.

    Returns ``(lo, v, mask)``; ``mask`` is (X, Y, Z) or (X, Y, Z, polar, azimuth). The polar
    caps (first and last band) are made azimuth-free: near a pole the sectors are narrow.
    """
    lo = pts.min(axis=0) - 3 * v
    idx = np.floor((pts - lo) / v).astype(np.int64)
    shape = tuple(idx.max(axis=0) + 4)
    if dirs is None:
        occ = np.zeros(shape, dtype=bool)
        occ[idx[:, 0], idx[:, 1], idx[:, 2]] = True
    else:
        occ = np.zeros(shape + (_N_POLAR, _N_AZIM), dtype=bool)
        occ[idx[:, 0], idx[:, 1], idx[:, 2], dirs[:, 0], dirs[:, 1]] = True
        occ[..., 0, :] = occ[..., 0, :].any(axis=-1, keepdims=True)
        occ[..., -1, :] = occ[..., -1, :].any(axis=-1, keepdims=True)
    dil = occ.copy()
    for ax in range(3):  # positions (separable dilation = the 3x3x3 neighbourhood)
        cur = dil.copy()
        dil |= np.roll(cur, 1, ax) | np.roll(cur, -1, ax)
    if dirs is not None:
        cur = dil.copy()
        dil[..., 1:, :] |= cur[..., :-1, :]
        dil[..., :-1, :] |= cur[..., 1:, :]
        cur = dil.copy()
        dil |= np.roll(cur, 1, 4) | np.roll(cur, -1, 4)
    return lo, v, dil


def _mask_lookup(ws: tuple, pos: np.ndarray, dirs: np.ndarray | None) -> np.ndarray:
    lo, v, mask = ws
    idx = np.floor((pos - lo) / v).astype(np.int64)
    inside = np.all((idx >= 0) & (idx < np.array(mask.shape[:3])), axis=1)
    out = np.zeros(len(pos), dtype=bool)
    ii = idx[inside]
    if dirs is None:
        out[inside] = mask[ii[:, 0], ii[:, 1], ii[:, 2]]
    else:
        dd = dirs[inside]
        out[inside] = mask[ii[:, 0], ii[:, 1], ii[:, 2], dd[:, 0], dd[:, 1]]
    return out


def _empty_collision() -> tuple:
    return (np.zeros(0, np.int64), np.zeros((0, 3)), np.zeros(0), np.zeros(0, np.int64),
            np.zeros(0, np.int64), np.zeros((0, 3)), np.zeros((0, 4, 4)), np.zeros(0, np.int64),
            np.zeros(0, np.int64))
