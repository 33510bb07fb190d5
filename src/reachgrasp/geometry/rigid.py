"""Compiled products of 4x4 rigid transforms (numba, inlined, allocation-free).

For kernels compiled with or without numba's reference counting: every function writes into
a caller's array or returns scalars. Transforms are ``T_parent_child`` with the bottom row
``[0 0 0 1]``; translations in metres, angles in radians.
"""

from __future__ import annotations

import numba as nb
import numpy as np

__all__ = ["compose", "invert_composed", "axis_rotation", "compose_joint", "transform_point",
           "JOINT_ROTATION", "JOINT_TRANSLATION"]

#: ``kind`` of :func:`compose_joint`: rotation about, or translation along, the joint axis.
JOINT_ROTATION, JOINT_TRANSLATION = 0, 1


@nb.njit(cache=True, inline="always")
def transform_point(T, p):
    """``T @ [p, 1]`` for a point ``p`` (3,) as three scalars (the caller's float flags)."""
    return (T[0, 0] * p[0] + T[0, 1] * p[1] + T[0, 2] * p[2] + T[0, 3],
            T[1, 0] * p[0] + T[1, 1] * p[1] + T[1, 2] * p[2] + T[1, 3],
            T[2, 0] * p[0] + T[2, 1] * p[1] + T[2, 2] * p[2] + T[2, 3])


@nb.njit(cache=True, inline="always")
def compose(A, B, C):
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
def invert_composed(F, G, out):
    """Rows 0-2 of ``out`` = the inverse of ``F @ G`` (rigid, 4x4), written without a
    temporary (column b of the product becomes row b of the inverse); row 3 is left alone.
    Returns the product's translation (its origin in ``F``'s parent frame)."""
    t0 = F[0, 0] * G[0, 3] + F[0, 1] * G[1, 3] + F[0, 2] * G[2, 3] + F[0, 3]
    t1 = F[1, 0] * G[0, 3] + F[1, 1] * G[1, 3] + F[1, 2] * G[2, 3] + F[1, 3]
    t2 = F[2, 0] * G[0, 3] + F[2, 1] * G[1, 3] + F[2, 2] * G[2, 3] + F[2, 3]
    for b in range(3):
        p0 = F[0, 0] * G[0, b] + F[0, 1] * G[1, b] + F[0, 2] * G[2, b]
        p1 = F[1, 0] * G[0, b] + F[1, 1] * G[1, b] + F[1, 2] * G[2, b]
        p2 = F[2, 0] * G[0, b] + F[2, 1] * G[1, b] + F[2, 2] * G[2, b]
        out[b, 0] = p0
        out[b, 1] = p1
        out[b, 2] = p2
        out[b, 3] = -(p0 * t0 + p1 * t1 + p2 * t2)
    return t0, t1, t2


@nb.njit(cache=True, inline="always")
def axis_rotation(x, y, z, c, s):
    """Rotation matrix entries (row-major, 9 scalars) about the unit axis ``(x, y, z)`` by the
    angle whose cosine and sine are ``c`` and ``s`` (Rodrigues)."""
    C = 1.0 - c
    return (c + x * x * C, x * y * C - z * s, x * z * C + y * s,
            y * x * C + z * s, c + y * y * C, y * z * C - x * s,
            z * x * C - y * s, z * y * C + x * s, c + z * z * C)


@nb.njit(cache=True, inline="always")
def compose_joint(P, kind, axis, value, C):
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
