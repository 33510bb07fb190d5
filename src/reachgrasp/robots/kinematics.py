"""Batched forward kinematics and geometric Jacobians (numba-compiled).

All poses are in the model's base frame (metres); the Jacobian maps joint velocities to the
tip's spatial velocity ``[v; w]`` (linear velocity of the tip origin, then angular velocity),
both expressed in the base frame, shape ``(6, dof)``.

Example::

    T = forward_kinematics(model, q)        # (N, 4, 4) tip poses
    frames = frame_poses(model, q)          # (N, n_frames, 4, 4) every chain frame
    J = jacobian(model, q)                  # (N, 6, dof)
"""

from __future__ import annotations

import numba as nb
import numpy as np

from reachgrasp.errors import InputError
from reachgrasp.robots.model import RobotModel

__all__ = ["forward_kinematics", "frame_poses", "jacobian", "link_poses", "chain_arrays"]


def chain_arrays(model: RobotModel, tip_offset: np.ndarray | None = None) -> tuple:
    """Contiguous arrays describing the chain, in the order the kernels take them."""
    off = model.tip_offset if tip_offset is None else tip_offset
    return (np.ascontiguousarray(model.origins, dtype=np.float64),
            np.ascontiguousarray(model.axes, dtype=np.float64),
            np.ascontiguousarray(model.kinds, dtype=np.int64),
            np.ascontiguousarray(model.var, dtype=np.int64),
            np.ascontiguousarray(model.mult, dtype=np.float64),
            np.ascontiguousarray(model.offset, dtype=np.float64),
            np.ascontiguousarray(off, dtype=np.float64))


@nb.njit(cache=True, inline="always")
def _mul(A, B, C):
    """C = A @ B for 4x4 rigid transforms (bottom row assumed [0 0 0 1])."""
    for i in range(3):
        a0, a1, a2, a3 = A[i, 0], A[i, 1], A[i, 2], A[i, 3]
        C[i, 0] = a0 * B[0, 0] + a1 * B[1, 0] + a2 * B[2, 0]
        C[i, 1] = a0 * B[0, 1] + a1 * B[1, 1] + a2 * B[2, 1]
        C[i, 2] = a0 * B[0, 2] + a1 * B[1, 2] + a2 * B[2, 2]
        C[i, 3] = a0 * B[0, 3] + a1 * B[1, 3] + a2 * B[2, 3] + a3
    C[3, 0] = 0.0
    C[3, 1] = 0.0
    C[3, 2] = 0.0
    C[3, 3] = 1.0


@nb.njit(cache=True, inline="always")
def axis_rotation(x, y, z, c, s):
    """Rotation matrix entries (row-major, 9 scalars) about the unit axis ``(x, y, z)`` by the
    angle whose cosine and sine are ``c`` and ``s`` (Rodrigues)."""
    C = 1.0 - c
    return (c + x * x * C, x * y * C - z * s, x * z * C + y * s,
            y * x * C + z * s, c + y * y * C, y * z * C - x * s,
            z * x * C - y * s, z * y * C + x * s, c + z * z * C)


@nb.njit(cache=True, inline="always")
def _mul_joint(P, kind, axis, value, C):
    """C = P @ M(value) for a joint's motion M: rotation about (kind 0) or translation along
    ``axis`` (unit, joint frame); ``P`` and ``C`` 4x4 rigid transforms."""
    if kind == 0:
        r00, r01, r02, r10, r11, r12, r20, r21, r22 = axis_rotation(
            axis[0], axis[1], axis[2], np.cos(value), np.sin(value))
        for i in range(3):
            a0, a1, a2 = P[i, 0], P[i, 1], P[i, 2]
            C[i, 0] = a0 * r00 + a1 * r10 + a2 * r20
            C[i, 1] = a0 * r01 + a1 * r11 + a2 * r21
            C[i, 2] = a0 * r02 + a1 * r12 + a2 * r22
            C[i, 3] = P[i, 3]
    else:
        tx, ty, tz = axis[0] * value, axis[1] * value, axis[2] * value
        for i in range(3):
            a0, a1, a2 = P[i, 0], P[i, 1], P[i, 2]
            C[i, 0] = a0
            C[i, 1] = a1
            C[i, 2] = a2
            C[i, 3] = a0 * tx + a1 * ty + a2 * tz + P[i, 3]
    C[3, 0] = 0.0
    C[3, 1] = 0.0
    C[3, 2] = 0.0
    C[3, 3] = 1.0


@nb.njit(cache=True)
def chain_frames(q, origins, axes, kinds, var, mult, offset, frames, pre):
    """Fill ``frames (J+1, 4, 4)`` (frame 0 = identity base) and ``pre (J, 4, 4)``
    (pose just before each joint's motion) for one configuration ``q``. Allocates nothing
    (callable from kernels compiled with ``_nrt=False``)."""
    J = origins.shape[0]
    for i in range(4):
        for j in range(4):
            frames[0, i, j] = 1.0 if i == j else 0.0
    for k in range(J):
        _mul(frames[k], origins[k], pre[k])
        _mul_joint(pre[k], kinds[k], axes[k], mult[k] * q[var[k]] + offset[k], frames[k + 1])


@nb.njit(cache=True)
def tip_pose(q, origins, axes, kinds, var, mult, offset, tip_offset, frames, pre, T):
    chain_frames(q, origins, axes, kinds, var, mult, offset, frames, pre)
    _mul(frames[origins.shape[0]], tip_offset, T)


@nb.njit(cache=True)
def tip_jacobian(T, pre, axes, kinds, var, mult, Jac):
    """Geometric Jacobian at the tip origin ``T`` given the ``pre`` joint poses."""
    for r in range(Jac.shape[0]):
        for c in range(Jac.shape[1]):
            Jac[r, c] = 0.0
    px, py, pz = T[0, 3], T[1, 3], T[2, 3]
    for k in range(pre.shape[0]):
        a = axes[k]
        zx = pre[k, 0, 0] * a[0] + pre[k, 0, 1] * a[1] + pre[k, 0, 2] * a[2]
        zy = pre[k, 1, 0] * a[0] + pre[k, 1, 1] * a[1] + pre[k, 1, 2] * a[2]
        zz = pre[k, 2, 0] * a[0] + pre[k, 2, 1] * a[1] + pre[k, 2, 2] * a[2]
        m = mult[k]
        v = var[k]
        if kinds[k] == 0:
            rx, ry, rz = px - pre[k, 0, 3], py - pre[k, 1, 3], pz - pre[k, 2, 3]
            Jac[0, v] += m * (zy * rz - zz * ry)
            Jac[1, v] += m * (zz * rx - zx * rz)
            Jac[2, v] += m * (zx * ry - zy * rx)
            Jac[3, v] += m * zx
            Jac[4, v] += m * zy
            Jac[5, v] += m * zz
        else:
            Jac[0, v] += m * zx
            Jac[1, v] += m * zy
            Jac[2, v] += m * zz


@nb.njit(cache=True, parallel=True)
def _batch_fk(Q, origins, axes, kinds, var, mult, offset, tip_offset, out):
    J = origins.shape[0]
    for n in nb.prange(Q.shape[0]):
        frames = np.empty((J + 1, 4, 4))
        pre = np.empty((J, 4, 4))
        tip_pose(Q[n], origins, axes, kinds, var, mult, offset, tip_offset, frames, pre, out[n])


@nb.njit(cache=True, parallel=True)
def _batch_frames(Q, origins, axes, kinds, var, mult, offset, out):
    J = origins.shape[0]
    for n in nb.prange(Q.shape[0]):
        pre = np.empty((J, 4, 4))
        chain_frames(Q[n], origins, axes, kinds, var, mult, offset, out[n], pre)


@nb.njit(cache=True, parallel=True)
def _batch_jac(Q, origins, axes, kinds, var, mult, offset, tip_offset, out):
    J = origins.shape[0]
    for n in nb.prange(Q.shape[0]):
        frames = np.empty((J + 1, 4, 4))
        pre = np.empty((J, 4, 4))
        T = np.empty((4, 4))
        tip_pose(Q[n], origins, axes, kinds, var, mult, offset, tip_offset, frames, pre, T)
        tip_jacobian(T, pre, axes, kinds, var, mult, out[n])


def _configs(model: RobotModel, q) -> tuple[np.ndarray, bool]:
    Q = np.asarray(q, dtype=np.float64)
    single = Q.ndim == 1
    Q = np.atleast_2d(Q)
    if Q.ndim != 2 or Q.shape[1] != model.dof:
        raise InputError(f"joint array must have shape (N, {model.dof}) for {model.name}, "
                         f"got {np.shape(q)}")
    if not np.all(np.isfinite(Q)):
        raise InputError("joint values contain NaN or infinite values")
    return np.ascontiguousarray(Q), single


def _tip_offset(model: RobotModel, link: str | None) -> tuple[int, np.ndarray]:
    """(frame, offset) of ``link`` (default: the model tip)."""
    if link is None:
        return model.n_frames - 1, model.tip_offset
    return model.frame_of(link)


def forward_kinematics(model: RobotModel, q, link: str | None = None) -> np.ndarray:
    """Pose (4x4, base frame, m) of ``link`` (default: the tip) for ``q (dof,) or (N, dof)``."""
    Q, single = _configs(model, q)
    k, off = _tip_offset(model, link)
    o, a, kd, v, m, of, _ = chain_arrays(model)
    out = np.empty((Q.shape[0], 4, 4))
    _batch_fk(Q, o[:k], a[:k], kd[:k], v[:k], m[:k], of[:k], np.ascontiguousarray(off), out)
    return out[0] if single else out


def frame_poses(model: RobotModel, q) -> np.ndarray:
    """Poses of all chain frames, ``(N, n_frames, 4, 4)`` (frame 0 is the base, identity)."""
    Q, single = _configs(model, q)
    o, a, kd, v, m, of, _ = chain_arrays(model)
    out = np.empty((Q.shape[0], model.n_frames, 4, 4))
    _batch_frames(Q, o, a, kd, v, m, of, out)
    return out[0] if single else out


def link_poses(model: RobotModel, q, links: list[str]) -> np.ndarray:
    """Poses of named links, ``(N, len(links), 4, 4)``."""
    F = frame_poses(model, np.atleast_2d(q))
    out = np.empty((F.shape[0], len(links), 4, 4))
    for i, ln in enumerate(links):
        k, off = model.frame_of(ln)
        out[:, i] = F[:, k] @ off
    return out


def jacobian(model: RobotModel, q, link: str | None = None) -> np.ndarray:
    """Geometric Jacobian ``(N, 6, dof)`` of ``link``'s origin (default the tip), base frame."""
    Q, single = _configs(model, q)
    k, off = _tip_offset(model, link)
    o, a, kd, v, m, of, _ = chain_arrays(model)
    out = np.empty((Q.shape[0], 6, model.dof))
    _batch_jac(Q, o[:k], a[:k], kd[:k], v[:k], m[:k], of[:k], np.ascontiguousarray(off), out)
    return out[0] if single else out
