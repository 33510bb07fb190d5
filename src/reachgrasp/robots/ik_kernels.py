"""Compiled kernels of the IK solver (:mod:`reachgrasp.robots.ik`) and their data bundles.

Levenberg-Marquardt with adaptive damping, joint limits (clamped; continuous joints wrapped
to [-pi, pi]), random restarts from a per-target splitmix64 stream, and the collision check
of every converged configuration. Poses in the base frame, metres and radians. The solver
kernels allocate nothing and run without numba's reference counting.
"""

from __future__ import annotations

from typing import NamedTuple

import numba as nb
import numpy as np

from reachgrasp.geometry.kernels import posed_sdf
from reachgrasp.geometry.rigid import compose
from reachgrasp.jit import njit_nrt_free
from reachgrasp.robots.collision import CollisionArrays, collides
from reachgrasp.robots.kinematics import tip_jacobian, tip_pose

__all__ = ["TipChecks", "IKParams", "JointLimits", "IKOutput", "IKWork", "ik_work", "solve_one",
           "solve_batch", "EMPTY_COLLISION"]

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


class TipChecks(NamedTuple):
    """The collision pairs whose outcome depends only on the tip pose (see
    :meth:`CollisionModel.tip_static_pairs`): ``tip_inv (4, 4)`` (last chain frame in the tip
    frame), element inverse poses ``e_inv (E, 4, 4)``, (sphere, element) pairs with the sphere
    on the last frame ``fwd_s, fwd_e`` and with the sphere on the base ``rev_s, rev_e``."""

    tip_inv: np.ndarray
    e_inv: np.ndarray
    fwd_s: np.ndarray
    fwd_e: np.ndarray
    rev_s: np.ndarray
    rev_e: np.ndarray


class IKParams(NamedTuple):
    """Scalar solver settings for the kernels (see :class:`IKSettings`)."""

    tol_p: float
    tol_r: float
    max_iter: int
    restarts: int
    col_restarts: int
    w: float
    check_col: bool


class JointLimits(NamedTuple):
    """Per chain variable: ``lower``, ``upper`` (rad or m) and ``cont`` (continuous joint)."""

    lower: np.ndarray
    upper: np.ndarray
    cont: np.ndarray


class IKOutput(NamedTuple):
    """Per-target outputs: ``q (N, dof)``, ``ok``, ``perr`` (m), ``rerr`` (rad), ``att``."""

    q: np.ndarray
    ok: np.ndarray
    perr: np.ndarray
    rerr: np.ndarray
    att: np.ndarray


class IKWork(NamedTuple):
    """Scratch arrays of one solver work item (current and candidate frames, tip poses,
    Jacobian, residuals, joint vectors, the 6x6 system, collision scratch, last-frame pose)."""

    frames: np.ndarray
    pre: np.ndarray
    frames_c: np.ndarray
    pre_c: np.ndarray
    T: np.ndarray
    Tc: np.ndarray
    Jac: np.ndarray
    e: np.ndarray
    ec: np.ndarray
    q: np.ndarray
    qc: np.ndarray
    A: np.ndarray
    y: np.ndarray
    world_c: np.ndarray
    inv_e: np.ndarray
    Ft: np.ndarray


@nb.njit(cache=True)
def _tip_static_collides(Ft, col, tip):
    """Spheres carried by the last chain frame (pose ``Ft``) against base-frame elements,
    and base-frame spheres against elements carried by the last frame (``col`` the
    :class:`CollisionArrays`, ``tip`` the :class:`TipChecks`). A sphere is placed once per
    run of its pairs, and an element whose bounding sphere (origin, ``col.e_reach``) it
    cannot reach is passed over before the exact distance."""
    s_centre, s_radius, e_kind, e_params = col.s_centre, col.s_radius, col.e_kind, col.e_params
    e_pose, e_reach, e_inv = col.e_pose, col.e_reach, tip.e_inv
    last = -1
    x = y = z = 0.0
    for k in range(tip.rev_s.shape[0]):
        i, e = tip.rev_s[k], tip.rev_e[k]
        if i != last:  # centre in the last frame
            c = s_centre[i]
            d0, d1, d2 = c[0] - Ft[0, 3], c[1] - Ft[1, 3], c[2] - Ft[2, 3]
            x = Ft[0, 0] * d0 + Ft[1, 0] * d1 + Ft[2, 0] * d2
            y = Ft[0, 1] * d0 + Ft[1, 1] * d1 + Ft[2, 1] * d2
            z = Ft[0, 2] * d0 + Ft[1, 2] * d1 + Ft[2, 2] * d2
            last = i
        if _beyond(x, y, z, e_pose[e], s_radius[i] + e_reach[e]):
            continue
        if posed_sdf(e_kind[e], e_inv[e], e_params[e], x, y, z) < s_radius[i]:
            return True
    last = -1
    for k in range(tip.fwd_s.shape[0]):
        i, e = tip.fwd_s[k], tip.fwd_e[k]
        if i != last:  # centre in the base frame
            c = s_centre[i]
            x = Ft[0, 0] * c[0] + Ft[0, 1] * c[1] + Ft[0, 2] * c[2] + Ft[0, 3]
            y = Ft[1, 0] * c[0] + Ft[1, 1] * c[1] + Ft[1, 2] * c[2] + Ft[1, 3]
            z = Ft[2, 0] * c[0] + Ft[2, 1] * c[1] + Ft[2, 2] * c[2] + Ft[2, 3]
            last = i
        if _beyond(x, y, z, e_pose[e], s_radius[i] + e_reach[e]):
            continue
        if posed_sdf(e_kind[e], e_inv[e], e_params[e], x, y, z) < s_radius[i]:
            return True
    return False


@nb.njit(cache=True, inline="always")
def _beyond(x, y, z, P, reach):
    """The point is ``reach`` (m, plus 1e-9 for rounding) or more from the origin of pose
    ``P`` (4x4): no part of a shape within ``reach`` of that origin can be closer."""
    dx, dy, dz = x - P[0, 3], y - P[1, 3], z - P[2, 3]
    lim = reach + 1e-9
    return dx * dx + dy * dy + dz * dz >= lim * lim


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


@njit_nrt_free(cache=True)
def solve_one(Tt, seed_q, has_seed, rng_state, chain, lim, prm, col, q_out, work):
    """Solve one target ``Tt``; returns (success, position error, rotation error, starts).

    ``chain`` the :class:`ChainArrays`, ``lim`` the :class:`JointLimits`, ``prm`` the
    :class:`IKParams`, ``col`` the :class:`CollisionArrays`, ``work`` an :class:`IKWork`.
    The solver allocates nothing and its own code runs without numba's reference counting
    (``_nrt=False``); the kinematics and collision kernels it calls are allocation-free.
    """
    frames, pre, frames_c, pre_c, T, Tc, Jac, e, ec, q, qc, A, y, world_c, inv_e, _Ft = work
    lower, upper, cont = lim
    tol_p, tol_r, max_iter, restarts, col_restarts, w, check_col = prm
    J = chain.origins.shape[0]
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
        tip_pose(q, chain, frames, pre, T)
        dp, dr = _pose_error(Tt, T, e, w)
        cost = dp * dp + (w * dr) * (w * dr)
        cost0 = cost
        lam = 1e-3
        stall = 0
        for _it in range(max_iter):
            if dp < tol_p and dr < tol_r:
                break
            tip_jacobian(T, pre, chain, Jac)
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
            tip_pose(qc, chain, frames_c, pre_c, Tc)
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
            if check_col and collides(frames, col, world_c, inv_e, 0.0):
                budget = max(budget, col_restarts)
                continue
            for k in range(n):
                q_out[k] = q[k]
            return True, dp, dr, attempt + 1
    return False, best_p, best_r, attempt + 1


@nb.njit(cache=True)
def ik_work(J, n, S, E):
    """Scratch arrays of one solver work item (an :class:`IKWork`)."""
    return IKWork(np.empty((J + 1, 4, 4)), np.empty((J, 4, 4)), np.empty((J + 1, 4, 4)),
                  np.empty((J, 4, 4)), np.empty((4, 4)), np.empty((4, 4)), np.empty((6, n)),
                  np.empty(6), np.empty(6), np.empty(n), np.empty(n), np.empty((6, 6)),
                  np.empty(6), np.empty((S, 3)), np.empty((E, 4, 4)), np.empty((4, 4)))


@njit_nrt_free(cache=True)
def _solve_range(lo, hi, Ts, seeds, has_seed, base_seed, skip, chain, lim, prm, col, tip, out,
                 work):
    """Targets ``lo:hi`` with one set of scratch arrays (no allocation, ``_nrt=False``);
    results go to ``out`` (an :class:`IKOutput`)."""
    Ft = work.Ft
    check_col = prm.check_col
    q_out, ok, perr, rerr, att = out
    n = lim.lower.shape[0]
    for i in range(lo, hi):
        rejected = skip[i]
        if check_col and not rejected and tip.fwd_s.shape[0] + tip.rev_s.shape[0] > 0:
            compose(Ts[i], tip.tip_inv, Ft)  # pose of the last chain frame
            rejected = _tip_static_collides(Ft, col, tip)
        if rejected:
            ok[i] = False
            perr[i] = np.inf
            rerr[i] = np.inf
            att[i] = 0
            for k in range(n):
                q_out[i, k] = np.nan
            continue
        st = np.uint64(base_seed) * np.uint64(0x100000001B3) + np.uint64(i) * np.uint64(
            0x9E3779B97F4A7C15)
        st, _ = _next(st)
        s, p, r, a = solve_one(Ts[i], seeds[i], has_seed[i], st, chain, lim, prm, col,
                                q_out[i], work)
        ok[i] = s
        perr[i] = p
        rerr[i] = r
        att[i] = a
        if not s:
            for k in range(n):
                q_out[i, k] = np.nan


@nb.njit(cache=True, parallel=True)
def solve_batch(Ts, seeds, has_seed, base_seed, skip, chain, lim, prm, col, tip, out, chunk):
    """All targets, in chunks of ``chunk`` over the threads; one scratch set per chunk."""
    N = Ts.shape[0]
    nchunks = (N + chunk - 1) // chunk
    for c in nb.prange(nchunks):
        work = ik_work(chain.origins.shape[0], lim.lower.shape[0], col.s_frame.shape[0],
                        col.e_frame.shape[0])
        _solve_range(c * chunk, min(N, (c + 1) * chunk), Ts, seeds, has_seed, base_seed, skip,
                     chain, lim, prm, col, tip, out, work)


#: A checker with no spheres, elements or pairs (IK without collision checks).
EMPTY_COLLISION = CollisionArrays(
    np.zeros(0, np.int64), np.zeros((0, 3)), np.zeros(0), np.zeros(0, np.int64),
    np.zeros(0, np.int64), np.zeros((0, 3)), np.zeros((0, 4, 4)), np.zeros(0, np.int64),
    np.zeros(0, np.int64), np.zeros(1, np.int64), np.zeros(0, np.int64), np.zeros((0, 3)),
    np.zeros(0), np.zeros(0, np.int64), np.zeros((0, 3)), np.zeros(0), np.zeros(0, np.int64),
    np.zeros(0, np.int64), np.zeros(1, np.int64), np.zeros(0, np.int64), np.zeros((0, 3)),
    np.zeros(0), np.zeros(0, np.int64), np.zeros(1, np.int64), np.zeros(0, np.int64),
    np.zeros(1, np.int64), np.zeros(0))
