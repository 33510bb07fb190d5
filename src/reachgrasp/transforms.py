"""Rigid-transform helpers shared by every layer (batched, numpy).

Conventions used throughout reachgrasp:

* Poses are 4x4 homogeneous matrices ``T_parent_child`` (metres), batched as ``(..., 4, 4)``.
* Roll/pitch/yaw are ZYX Euler angles: ``R = Rz(yaw) @ Ry(pitch) @ Rx(roll)`` (radians),
  the convention of the reference reachability space.
* Quaternions are ``(x, y, z, w)``.
"""

from __future__ import annotations

import numpy as np

from reachgrasp.errors import InputError

__all__ = [
    "check_rigid", "MAX_TRANSLATION",
    "rpy_to_matrix",
    "matrix_to_rpy",
    "quat_to_matrix",
    "matrix_to_quat",
    "axis_angle_to_matrix",
    "pose_from_xyz_rpy",
    "pose_from_xyz_quat",
    "pose_to_xyz_rpy",
    "invert",
    "rotation_angle",
    "check_finite",
]


def check_finite(name: str, value: np.ndarray) -> np.ndarray:
    """Return ``value`` as a float array or raise :class:`InputError` if it is not real
    numbers (a string, a mapping, a ragged list, complex values) or holds NaN/inf."""
    if isinstance(value, np.ndarray) and value.dtype.kind == "c":
        raise InputError(f"{name} must be real numbers, got complex values")
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        text = repr(value)
        text = text if len(text) <= 40 else text[:37] + "..."
        raise InputError(f"{name} must be numbers, got {text}") from None
    if not np.all(np.isfinite(arr)):
        raise InputError(f"{name} contains NaN or infinite values")
    return arr


#: Largest accepted translation of a rigid transform (metres): well beyond any robot cell,
#: small enough that products of poses stay exact to a micrometre.
MAX_TRANSLATION = 1e3


def check_rigid(name: str, value, max_translation: float = MAX_TRANSLATION,
                tol: float = 1e-6) -> np.ndarray:
    """``value`` as a 4x4 float rigid transform, else :class:`InputError` naming ``name``.

    Accepted: finite numbers, shape (4, 4), bottom row ``0 0 0 1``, a rotation block that is
    orthonormal (``R^T R = I`` within ``tol``) with determinant +1 (no mirror, no scale), and a
    translation with every coordinate within ``max_translation`` metres. The message never
    repeats the values.
    """
    T = check_finite(name, value)
    if T.shape != (4, 4):
        raise InputError(f"{name} must be a 4x4 matrix, got shape {T.shape}")
    if not np.allclose(T[3], (0.0, 0.0, 0.0, 1.0), rtol=0.0, atol=tol):
        raise InputError(f"{name}: the bottom row must be 0 0 0 1")
    R = T[:3, :3]
    if not np.allclose(R.T @ R, np.eye(3), rtol=0.0, atol=tol):
        raise InputError(f"{name}: the rotation is not orthonormal (scaled or sheared)")
    if np.linalg.det(R) < 0:
        raise InputError(f"{name}: the rotation is a mirror (determinant -1)")
    if np.max(np.abs(T[:3, 3])) > max_translation:
        raise InputError(f"{name}: the translation is beyond +-{max_translation:g} m")
    out = T.copy()
    out[3] = (0.0, 0.0, 0.0, 1.0)
    return out


def rpy_to_matrix(rpy: np.ndarray) -> np.ndarray:
    """ZYX roll/pitch/yaw ``(..., 3)`` (rad) to rotation matrices ``(..., 3, 3)``."""
    rpy = np.asarray(rpy, dtype=float)
    r, p, y = rpy[..., 0], rpy[..., 1], rpy[..., 2]
    cr, sr = np.cos(r), np.sin(r)
    cp, sp = np.cos(p), np.sin(p)
    cy, sy = np.cos(y), np.sin(y)
    R = np.empty(rpy.shape[:-1] + (3, 3))
    R[..., 0, 0] = cy * cp
    R[..., 0, 1] = cy * sp * sr - sy * cr
    R[..., 0, 2] = cy * sp * cr + sy * sr
    R[..., 1, 0] = sy * cp
    R[..., 1, 1] = sy * sp * sr + cy * cr
    R[..., 1, 2] = sy * sp * cr - cy * sr
    R[..., 2, 0] = -sp
    R[..., 2, 1] = cp * sr
    R[..., 2, 2] = cp * cr
    return R


def matrix_to_rpy(R: np.ndarray) -> np.ndarray:
    """Rotation matrices ``(..., 3, 3)`` to ZYX roll/pitch/yaw ``(..., 3)`` in (-pi, pi]."""
    R = np.asarray(R, dtype=float)
    roll = np.arctan2(R[..., 2, 1], R[..., 2, 2])
    pitch = np.arctan2(-R[..., 2, 0], np.hypot(R[..., 0, 0], R[..., 1, 0]))
    yaw = np.arctan2(R[..., 1, 0], R[..., 0, 0])
    return np.stack([roll, pitch, yaw], axis=-1)


def quat_to_matrix(q: np.ndarray) -> np.ndarray:
    """Quaternions ``(..., 4)`` as (x, y, z, w), normalised here, to rotations ``(..., 3, 3)``."""
    q = np.asarray(q, dtype=float)
    n = np.linalg.norm(q, axis=-1, keepdims=True)
    if np.any(n < 1e-12):
        raise InputError("quaternion has zero norm")
    x, y, z, w = np.moveaxis(q / n, -1, 0)
    R = np.empty(q.shape[:-1] + (3, 3))
    R[..., 0, 0] = 1 - 2 * (y * y + z * z)
    R[..., 0, 1] = 2 * (x * y - z * w)
    R[..., 0, 2] = 2 * (x * z + y * w)
    R[..., 1, 0] = 2 * (x * y + z * w)
    R[..., 1, 1] = 1 - 2 * (x * x + z * z)
    R[..., 1, 2] = 2 * (y * z - x * w)
    R[..., 2, 0] = 2 * (x * z - y * w)
    R[..., 2, 1] = 2 * (y * z + x * w)
    R[..., 2, 2] = 1 - 2 * (x * x + y * y)
    return R


def matrix_to_quat(R: np.ndarray) -> np.ndarray:
    """Rotation matrices ``(..., 3, 3)`` to unit quaternions ``(..., 4)`` (x, y, z, w), w >= 0."""
    R = np.asarray(R, dtype=float)
    shape = R.shape[:-2]
    Rf = R.reshape(-1, 3, 3)
    q = np.empty((Rf.shape[0], 4))
    tr = np.trace(Rf, axis1=1, axis2=2)
    # Pick the numerically largest component per matrix.
    cand = np.stack([tr, Rf[:, 0, 0], Rf[:, 1, 1], Rf[:, 2, 2]], axis=1)
    k = np.argmax(cand, axis=1)
    for i in range(4):
        m = k == i
        if not np.any(m):
            continue
        A = Rf[m]
        if i == 0:
            s = np.sqrt(tr[m] + 1.0) * 2
            q[m] = np.stack([(A[:, 2, 1] - A[:, 1, 2]) / s, (A[:, 0, 2] - A[:, 2, 0]) / s,
                             (A[:, 1, 0] - A[:, 0, 1]) / s, 0.25 * s], axis=1)
        elif i == 1:
            s = np.sqrt(1.0 + A[:, 0, 0] - A[:, 1, 1] - A[:, 2, 2]) * 2
            q[m] = np.stack([0.25 * s, (A[:, 0, 1] + A[:, 1, 0]) / s,
                             (A[:, 0, 2] + A[:, 2, 0]) / s, (A[:, 2, 1] - A[:, 1, 2]) / s], axis=1)
        elif i == 2:
            s = np.sqrt(1.0 + A[:, 1, 1] - A[:, 0, 0] - A[:, 2, 2]) * 2
            q[m] = np.stack([(A[:, 0, 1] + A[:, 1, 0]) / s, 0.25 * s,
                             (A[:, 1, 2] + A[:, 2, 1]) / s, (A[:, 0, 2] - A[:, 2, 0]) / s], axis=1)
        else:
            s = np.sqrt(1.0 + A[:, 2, 2] - A[:, 0, 0] - A[:, 1, 1]) * 2
            q[m] = np.stack([(A[:, 0, 2] + A[:, 2, 0]) / s, (A[:, 1, 2] + A[:, 2, 1]) / s,
                             0.25 * s, (A[:, 1, 0] - A[:, 0, 1]) / s], axis=1)
    q[q[:, 3] < 0] *= -1
    q /= np.linalg.norm(q, axis=1, keepdims=True)
    return q.reshape(shape + (4,))


def axis_angle_to_matrix(axis: np.ndarray, angle: np.ndarray) -> np.ndarray:
    """Rodrigues: unit ``axis (..., 3)`` and ``angle (...)`` (rad) to rotations ``(..., 3, 3)``."""
    axis = np.asarray(axis, dtype=float)
    angle = np.asarray(angle, dtype=float)
    n = np.linalg.norm(axis, axis=-1, keepdims=True)
    a = axis / np.where(n > 0, n, 1.0)
    x, y, z = a[..., 0], a[..., 1], a[..., 2]
    c, s = np.cos(angle), np.sin(angle)
    C = 1 - c
    R = np.empty(np.broadcast_shapes(a.shape[:-1], angle.shape) + (3, 3))
    R[..., 0, 0] = c + x * x * C
    R[..., 0, 1] = x * y * C - z * s
    R[..., 0, 2] = x * z * C + y * s
    R[..., 1, 0] = y * x * C + z * s
    R[..., 1, 1] = c + y * y * C
    R[..., 1, 2] = y * z * C - x * s
    R[..., 2, 0] = z * x * C - y * s
    R[..., 2, 1] = z * y * C + x * s
    R[..., 2, 2] = c + z * z * C
    return R


def _assemble(xyz: np.ndarray, R: np.ndarray) -> np.ndarray:
    T = np.zeros(R.shape[:-2] + (4, 4))
    T[..., :3, :3] = R
    T[..., :3, 3] = xyz
    T[..., 3, 3] = 1.0
    return T


def pose_from_xyz_rpy(xyz: np.ndarray, rpy: np.ndarray) -> np.ndarray:
    """Position ``(..., 3)`` (m) and ZYX rpy ``(..., 3)`` (rad) to 4x4 poses ``(..., 4, 4)``."""
    xyz = check_finite("position", xyz)
    rpy = check_finite("rpy", rpy)
    return _assemble(xyz, rpy_to_matrix(rpy))


def pose_from_xyz_quat(xyz: np.ndarray, quat: np.ndarray) -> np.ndarray:
    """Position ``(..., 3)`` (m) and quaternion ``(..., 4)`` (x, y, z, w) to 4x4 poses."""
    xyz = check_finite("position", xyz)
    quat = check_finite("quaternion", quat)
    return _assemble(xyz, quat_to_matrix(quat))


def pose_to_xyz_rpy(T: np.ndarray) -> np.ndarray:
    """4x4 poses ``(..., 4, 4)`` to ``(..., 6)`` rows of x, y, z (m), roll, pitch, yaw (rad)."""
    T = np.asarray(T, dtype=float)
    return np.concatenate([T[..., :3, 3], matrix_to_rpy(T[..., :3, :3])], axis=-1)


def invert(T: np.ndarray) -> np.ndarray:
    """Inverse of rigid transforms ``(..., 4, 4)``."""
    T = np.asarray(T, dtype=float)
    Rt = np.swapaxes(T[..., :3, :3], -1, -2)
    out = np.zeros_like(T)
    out[..., :3, :3] = Rt
    out[..., :3, 3] = -np.einsum("...ij,...j->...i", Rt, T[..., :3, 3])
    out[..., 3, 3] = 1.0
    return out


def rotation_angle(Ra: np.ndarray, Rb: np.ndarray) -> np.ndarray:
    """Geodesic angle (rad) between rotation matrices ``Ra`` and ``Rb`` (batched)."""
    tr = np.einsum("...ij,...ij->...", Ra, Rb)
    return np.arccos(np.clip((tr - 1.0) / 2.0, -1.0, 1.0))
