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

from typing import NamedTuple

import numba as nb
import numpy as np

from reachgrasp.errors import InputError
from reachgrasp.geometry.rigid import compose, compose_joint
from reachgrasp.robots.model import RobotModel

__all__ = ["forward_kinematics", "frame_poses", "jacobian", "link_poses", "chain_arrays",
           "ChainArrays", "chain_frames", "tip_pose", "tip_jacobian", "configurations"]


class ChainArrays(NamedTuple):
    """The chain as arrays for the kernels: per movable joint ``origins (J, 4, 4)`` (joint
    frame in the previous chain frame), unit ``axes (J, 3)``, ``kinds (J,)`` (0 revolute,
    1 prismatic), the variable each joint follows ``var (J,)``, ``mult (J,)`` and
    ``offset (J,)`` (joint value ``mult * q[var] + offset``: mimic joints), and the tip link
    in the last chain frame ``tip_offset (4, 4)``."""

    origins: np.ndarray
    axes: np.ndarray
    kinds: np.ndarray
    var: np.ndarray
    mult: np.ndarray
    offset: np.ndarray
    tip_offset: np.ndarray

    def up_to(self, k: int, tip_offset: np.ndarray) -> ChainArrays:
        """The first ``k`` joints, with ``tip_offset`` (4x4) in chain frame ``k``."""
        return ChainArrays(self.origins[:k], self.axes[:k], self.kinds[:k], self.var[:k],
                           self.mult[:k], self.offset[:k],
                           np.ascontiguousarray(tip_offset, dtype=np.float64))


def chain_arrays(model: RobotModel, tip_offset: np.ndarray | None = None) -> ChainArrays:
    """Contiguous arrays describing the chain of ``model`` (see :class:`ChainArrays`)."""
    off = model.tip_offset if tip_offset is None else tip_offset
    return ChainArrays(np.ascontiguousarray(model.origins, dtype=np.float64),
                       np.ascontiguousarray(model.axes, dtype=np.float64),
                       np.ascontiguousarray(model.kinds, dtype=np.int64),
                       np.ascontiguousarray(model.var, dtype=np.int64),
                       np.ascontiguousarray(model.mult, dtype=np.float64),
                       np.ascontiguousarray(model.offset, dtype=np.float64),
                       np.ascontiguousarray(off, dtype=np.float64))


@nb.njit(cache=True)
def chain_frames(q, chain, frames, pre):
    """Fill ``frames (J+1, 4, 4)`` (frame 0 = identity base) and ``pre (J, 4, 4)``
    (pose just before each joint's motion) for one configuration ``q``; ``chain`` a
    :class:`ChainArrays`. Allocates nothing (callable from kernels compiled with
    ``_nrt=False``)."""
    J = chain.origins.shape[0]
    for i in range(4):
        for j in range(4):
            frames[0, i, j] = 1.0 if i == j else 0.0
    for k in range(J):
        compose(frames[k], chain.origins[k], pre[k])
        compose_joint(pre[k], chain.kinds[k], chain.axes[k],
                      chain.mult[k] * q[chain.var[k]] + chain.offset[k], frames[k + 1])


@nb.njit(cache=True)
def tip_pose(q, chain, frames, pre, T):
    """Tip pose ``T (4, 4)`` (and the frames, as :func:`chain_frames`) for ``q``."""
    chain_frames(q, chain, frames, pre)
    compose(frames[chain.origins.shape[0]], chain.tip_offset, T)


@nb.njit(cache=True)
def tip_jacobian(T, pre, chain, Jac):
    """Geometric Jacobian ``Jac (6, dof)`` at the tip origin ``T`` given the ``pre`` joint
    poses (as filled by :func:`chain_frames`)."""
    axes, kinds, var, mult = chain.axes, chain.kinds, chain.var, chain.mult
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
def _batch_fk(Q, chain, out):
    J = chain.origins.shape[0]
    for n in nb.prange(Q.shape[0]):
        frames = np.empty((J + 1, 4, 4))
        pre = np.empty((J, 4, 4))
        tip_pose(Q[n], chain, frames, pre, out[n])


@nb.njit(cache=True, parallel=True)
def _batch_frames(Q, chain, out):
    J = chain.origins.shape[0]
    for n in nb.prange(Q.shape[0]):
        pre = np.empty((J, 4, 4))
        chain_frames(Q[n], chain, out[n], pre)


@nb.njit(cache=True, parallel=True)
def _batch_jac(Q, chain, out):
    J = chain.origins.shape[0]
    for n in nb.prange(Q.shape[0]):
        frames = np.empty((J + 1, 4, 4))
        pre = np.empty((J, 4, 4))
        T = np.empty((4, 4))
        tip_pose(Q[n], chain, frames, pre, T)
        tip_jacobian(T, pre, chain, out[n])


def configurations(model: RobotModel, q) -> tuple[np.ndarray, bool]:
    """``q (dof,)`` or ``(N, dof)`` as a checked C-contiguous ``(N, dof)`` array, and whether
    one configuration was given; raises :class:`InputError` for a wrong shape or NaN."""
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
    Q, single = configurations(model, q)
    k, off = _tip_offset(model, link)
    out = np.empty((Q.shape[0], 4, 4))
    _batch_fk(Q, chain_arrays(model).up_to(k, off), out)
    return out[0] if single else out


def frame_poses(model: RobotModel, q) -> np.ndarray:
    """Poses of all chain frames, ``(N, n_frames, 4, 4)`` (frame 0 is the base, identity)."""
    Q, single = configurations(model, q)
    out = np.empty((Q.shape[0], model.n_frames, 4, 4))
    _batch_frames(Q, chain_arrays(model), out)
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
    Q, single = configurations(model, q)
    k, off = _tip_offset(model, link)
    out = np.empty((Q.shape[0], 6, model.dof))
    _batch_jac(Q, chain_arrays(model).up_to(k, off), out)
    return out[0] if single else out
