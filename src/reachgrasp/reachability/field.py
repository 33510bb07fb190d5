"""Batched queries of a reachability SDF at continuous hand poses.

Poses are of the reachability link in the grid's robot frame, given as ``(N, 4, 4)``
matrices, ``(N, 6)`` rows x, y, z (m), roll, pitch, yaw (rad, ZYX) or ``(N, 7)`` rows x, y, z,
qx, qy, qz, qw; a single pose (``(4, 4)``, ``(6,)``, ``(7,)``) gives scalar results.
Matrices and quaternions are converted to ZYX rpy with :func:`reachgrasp.transforms.matrix_to_rpy`.

Value: 6-D multilinear interpolation over the 64 corners of the pose's cell, in SDF units (see
:mod:`reachgrasp.reachability.sdf`). Periodic angle axes are wrapped (the reference clamped
them, a known flaw), so the field is continuous across the +-pi seam. Outside the box spanned
by the grid's nodes (translation, and non-periodic angle axes), the coordinates are clamped
and the value becomes ``min(v_clamped, -outside_cap) - d``, where ``d`` is the Euclidean
distance outside the node box in cell units (per-axis excess / step): always negative and
strictly falling with distance from the box.

Gradient: d value / d (x, y, z, roll, pitch, yaw) in SDF units per metre and per radian. At
cell faces it is the one-sided derivative of the cell the pose falls in (the lower-index cell).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import NamedTuple

import numba
import numpy as np
from numba import njit, prange

from reachgrasp.errors import InputError
from reachgrasp.reachability.grid import GridSpec, check_coordinates
from reachgrasp.transforms import matrix_to_rpy, quat_to_matrix

__all__ = ["ReachabilityField", "FieldArrays", "as_xyzrpy", "query_kernel", "query_value"]


class FieldArrays(NamedTuple):
    """A field for the kernels: the flat float32 ``sdf``, the grid ``shape (6,)``, element
    ``strides (6,)``, first node ``mins (6,)`` (m, rad), ``steps (6,)``, ``periodic (6,)``
    flags and ``cap`` (the module docstring's ``outside_cap``, SDF units)."""

    sdf: np.ndarray
    shape: np.ndarray
    strides: np.ndarray
    mins: np.ndarray
    steps: np.ndarray
    periodic: np.ndarray
    cap: float


@njit(cache=True, nogil=True)
def _matrices_to_xyzrpy(T, out):
    """(N, 4, 4) poses to x, y, z, roll, pitch, yaw rows (as transforms.matrix_to_rpy)."""
    for i in range(T.shape[0]):
        out[i, 0] = T[i, 0, 3]
        out[i, 1] = T[i, 1, 3]
        out[i, 2] = T[i, 2, 3]
        out[i, 3] = np.arctan2(T[i, 2, 1], T[i, 2, 2])
        out[i, 4] = np.arctan2(-T[i, 2, 0], np.hypot(T[i, 0, 0], T[i, 1, 0]))
        out[i, 5] = np.arctan2(T[i, 1, 0], T[i, 0, 0])


def as_xyzrpy(poses) -> tuple[np.ndarray, bool]:
    """Poses in any supported layout to a C-contiguous ``(N, 6)`` float64 array.

    Returns ``(array, single)``; ``single`` is True when one pose was given. Raises
    :class:`InputError` for NaN/inf, coordinates beyond
    :data:`~reachgrasp.reachability.grid.COORD_LIMIT` or an unsupported shape.
    """
    try:
        a = np.asarray(poses)
    except (TypeError, ValueError):
        a = np.zeros(0, dtype=object)
    if a.dtype.kind not in "iuf":  # strings, objects, ragged lists, complex numbers
        raise InputError(f"poses must be an array of real numbers, got {a.dtype} values")
    p = np.asarray(a, dtype=np.float64)
    single = p.ndim == 1 or p.shape == (4, 4)
    if single:
        p = p[None]
    check_coordinates(p)
    if p.ndim == 3 and p.shape[1:] == (4, 4):
        out = np.empty((p.shape[0], 6))
        _matrices_to_xyzrpy(np.ascontiguousarray(p), out)
    elif p.ndim == 2 and p.shape[1] == 6:
        out = np.ascontiguousarray(p)
    elif p.ndim == 2 and p.shape[1] == 7:
        out = np.empty((p.shape[0], 6))
        out[:, :3] = p[:, :3]
        out[:, 3:] = matrix_to_rpy(quat_to_matrix(p[:, 3:]))
    else:
        raise InputError(f"poses must be (N,4,4), (N,6) xyz+rpy or (N,7) xyz+quat, got {p.shape}")
    return out, single


# fastmath: inputs and the SDF are checked finite; results match the strict build to ~1e-14
@njit(cache=True, nogil=True, fastmath=True, inline="always")
def _lerp_level(val, g, t, half, a, want_grad):
    """Interpolate ``val[:2 half]`` pairwise along axis ``a`` (in place); with ``want_grad``
    keep the axis' differences in ``g[a]`` and interpolate those of later axes."""
    for j in range(half):
        v0 = val[2 * j]
        d = val[2 * j + 1] - v0
        val[j] = v0 + t * d
        if want_grad:
            for b in range(a + 1, 6):
                g0 = g[b, 2 * j]
                g[b, j] = g0 + t * (g[b, 2 * j + 1] - g0)
            g[a, j] = d


@njit(cache=True, nogil=True, fastmath=True, inline="always")
def _axis(p, mn, inv, n, periodic, stride):
    """One coordinate's cell: (offset of its lower node, offset to the upper node, fraction
    ``t`` in [0, 1], excess outside the node range in cells; see the module docstring)."""
    f = (p - mn) * inv
    nf = float(n)
    if periodic:
        if f < 0.0 or f >= nf:
            f = f % nf
        i0 = int(f)
        if i0 >= n:
            i0 = n - 1
        return i0 * stride, (stride if i0 + 1 < n else -(n - 1) * stride), f - i0, 0.0
    if n == 1:
        return 0, 0, 0.0, f
    e = 0.0
    if f < 0.0:
        e = f
        f = 0.0
    elif f > nf - 1.0:
        e = f - (nf - 1.0)
        f = nf - 1.0
    i0 = int(f)
    if i0 > n - 2:
        i0 = n - 2
    return i0 * stride, stride, f - i0, e


@njit(cache=True, nogil=True, fastmath=True)
def _query(P, lo, hi, f, want_grad, vals, grads):
    """Values (and gradients) of rows ``lo:hi`` of ``P`` in the field ``f`` (a
    :class:`FieldArrays`); see the module docstring."""
    sdf, shape, strides, mins, steps, periodic, cap = f
    off = np.empty(32, dtype=np.int64)  # the 64 corners are read as 32 last-axis pairs
    val = np.empty(32)
    g = np.empty((6, 32))
    d1 = np.empty(6, dtype=np.int64)
    tt = np.empty(6)
    ex = np.empty(6)
    live = np.empty(6, dtype=np.bool_)
    inv = np.empty(6)
    for k in range(6):
        inv[k] = 1.0 / steps[k]
    for q in range(lo, hi):
        d2 = 0.0
        base = 0
        for k in range(6):
            b, step, t, e = _axis(P[q, k], mins[k], inv[k], shape[k], periodic[k], strides[k])
            base += b
            d1[k] = step
            tt[k] = t
            ex[k] = e
            # the derivative along a clamped or single-node axis is zero
            live[k] = e == 0.0 and (periodic[k] or shape[k] > 1)
            d2 += e * e
        # offsets of the 32 corners of axes 0-4 (axis 0 in the highest bit); the last axis'
        # pair is read and interpolated at once
        off[0] = base
        m = 1
        for k in range(5):
            s = d1[k]
            for j in range(m - 1, -1, -1):
                b = off[j]
                off[2 * j] = b
                off[2 * j + 1] = b + s
            m *= 2
        s5 = d1[5]
        t5 = tt[5]
        if want_grad:
            for j in range(32):
                v0 = np.float64(sdf[off[j]])  # float64 arithmetic on the float32 field
                dd = np.float64(sdf[off[j] + s5]) - v0
                val[j] = v0 + t5 * dd
                g[5, j] = dd
        else:
            for j in range(32):
                v0 = np.float64(sdf[off[j]])
                val[j] = v0 + t5 * (np.float64(sdf[off[j] + s5]) - v0)
        if want_grad:
            _lerp_level(val, g, tt[4], 16, 4, True)
            _lerp_level(val, g, tt[3], 8, 3, True)
            _lerp_level(val, g, tt[2], 4, 2, True)
            _lerp_level(val, g, tt[1], 2, 1, True)
            _lerp_level(val, g, tt[0], 1, 0, True)
        else:
            _lerp_level(val, g, tt[4], 16, 4, False)
            _lerp_level(val, g, tt[3], 8, 3, False)
            _lerp_level(val, g, tt[2], 4, 2, False)
            _lerp_level(val, g, tt[1], 2, 1, False)
            _lerp_level(val, g, tt[0], 1, 0, False)
        v = val[0]
        if want_grad:
            for k in range(6):
                grads[q, k] = g[k, 0] * inv[k] if live[k] else 0.0
        if d2 > 0.0:
            d = np.sqrt(d2)
            if v > -cap:
                v = -cap
                if want_grad:
                    for k in range(6):
                        grads[q, k] = 0.0
            v -= d
            if want_grad:
                for k in range(6):
                    if ex[k] != 0.0:
                        grads[q, k] -= ex[k] * inv[k] / d
        vals[q] = v


@njit(cache=True, nogil=True, fastmath=True, inline="always")
def _l5(sdf, o, d5, t5):
    v0 = np.float64(sdf[o])
    return v0 + t5 * (np.float64(sdf[o + d5]) - v0)


@njit(cache=True, nogil=True, fastmath=True, inline="always")
def _l4(sdf, o, d4, d5, t4, t5):
    v0 = _l5(sdf, o, d5, t5)
    return v0 + t4 * (_l5(sdf, o + d4, d5, t5) - v0)


@njit(cache=True, nogil=True, fastmath=True, inline="always")
def _l3(sdf, o, d3, d4, d5, t3, t4, t5):
    v0 = _l4(sdf, o, d4, d5, t4, t5)
    return v0 + t3 * (_l4(sdf, o + d3, d4, d5, t4, t5) - v0)


@njit(cache=True, nogil=True, fastmath=True, inline="always")
def _l2(sdf, o, d2, d3, d4, d5, t2, t3, t4, t5):
    v0 = _l3(sdf, o, d3, d4, d5, t3, t4, t5)
    return v0 + t2 * (_l3(sdf, o + d2, d3, d4, d5, t3, t4, t5) - v0)


@njit(cache=True, nogil=True, fastmath=True, inline="always")
def _l1(sdf, o, d1, d2, d3, d4, d5, t1, t2, t3, t4, t5):
    v0 = _l2(sdf, o, d2, d3, d4, d5, t2, t3, t4, t5)
    return v0 + t1 * (_l2(sdf, o + d1, d2, d3, d4, d5, t2, t3, t4, t5) - v0)


@njit(cache=True, nogil=True, fastmath=True)
def query_value(x, y, z, roll, pitch, yaw, f):
    """Value at one pose (x, y, z in m, ZYX roll, pitch, yaw in rad; robot frame) of the field
    ``f`` (a :class:`FieldArrays`), equal to :data:`query_kernel`'s. Scalar code that
    allocates nothing, for kernels that query once per call (the annealing energy)."""
    sdf, shape, strides, mins, steps, periodic, cap = f
    b0, d0, t0, e0 = _axis(x, mins[0], 1.0 / steps[0], shape[0], periodic[0], strides[0])
    b1, d1, t1, e1 = _axis(y, mins[1], 1.0 / steps[1], shape[1], periodic[1], strides[1])
    b2, d2, t2, e2 = _axis(z, mins[2], 1.0 / steps[2], shape[2], periodic[2], strides[2])
    b3, d3, t3, e3 = _axis(roll, mins[3], 1.0 / steps[3], shape[3], periodic[3], strides[3])
    b4, d4, t4, e4 = _axis(pitch, mins[4], 1.0 / steps[4], shape[4], periodic[4], strides[4])
    b5, d5, t5, e5 = _axis(yaw, mins[5], 1.0 / steps[5], shape[5], periodic[5], strides[5])
    o = b0 + b1 + b2 + b3 + b4 + b5
    v0 = _l1(sdf, o, d1, d2, d3, d4, d5, t1, t2, t3, t4, t5)
    v = v0 + t0 * (_l1(sdf, o + d0, d1, d2, d3, d4, d5, t1, t2, t3, t4, t5) - v0)
    dd = e0 * e0 + e1 * e1 + e2 * e2 + e3 * e3 + e4 * e4 + e5 * e5
    if dd > 0.0:
        v = min(v, -cap) - np.sqrt(dd)
    return v


#: Public name of the compiled per-pose kernel, for numba code that queries the field inline:
#: ``query_kernel(P, lo, hi, field.arrays, want_grad, vals, grads)`` fills ``vals[lo:hi]``
#: (and ``grads[lo:hi]`` when ``want_grad``) for rows of the (N, 6) xyz+rpy array ``P``.
query_kernel = _query


@njit(cache=True, parallel=True)
def _query_par(P, f, want_grad, vals, grads, nchunks):
    N = P.shape[0]
    per = (N + nchunks - 1) // nchunks
    for c in prange(nchunks):
        lo = c * per
        hi = min(N, lo + per)
        if lo < hi:
            _query(P, lo, hi, f, want_grad, vals, grads)


@dataclass
class ReachabilityField:
    """A reachability SDF (``spec.shape``, SDF units, positive = reachable) to query.

    ``outside_cap`` (SDF units, > 0): outside the node box the value is at most
    ``-outside_cap - d`` (see module docstring).
    """

    spec: GridSpec
    sdf: np.ndarray
    outside_cap: float = 0.5

    def __post_init__(self):
        s = np.asarray(self.sdf)
        if s.shape != self.spec.shape:
            raise InputError(f"SDF has shape {s.shape}, grid is {self.spec.shape}")
        if not np.all(np.isfinite(s)):
            raise InputError("SDF contains NaN or infinite values")
        if not self.outside_cap > 0:
            raise InputError("outside_cap must be positive")
        self.sdf = np.ascontiguousarray(s, dtype=np.float32)
        self._flat = self.sdf.ravel()
        self._shape = np.array(self.spec.shape, dtype=np.int64)
        self._strides = np.array(self.sdf.strides, dtype=np.int64) // self.sdf.itemsize
        self._mins = self.spec.mins
        self._steps = self.spec.steps
        # int64 flags, as the reachability energy's kernel packs them: one compiled
        # query_value serves both
        self._periodic = np.array(self.spec.periodic, dtype=np.int64)

    @property
    def arrays(self) -> FieldArrays:
        """This field as a :class:`FieldArrays` bundle for :data:`query_kernel`."""
        return FieldArrays(self._flat, self._shape, self._strides, self._mins, self._steps,
                           self._periodic, float(self.outside_cap))

    def _run(self, poses, want_grad: bool):
        P, single = as_xyzrpy(poses)
        N = P.shape[0]
        vals = np.empty(N)
        grads = np.empty((N, 6) if want_grad else (0, 6))
        nchunks = max(1, min(N // 4096, 4 * numba.get_num_threads()))
        if nchunks == 1:
            _query(P, 0, N, self.arrays, want_grad, vals, grads)
        else:
            _query_par(P, self.arrays, want_grad, vals, grads, nchunks)
        if single:
            return (vals[0], grads[0]) if want_grad else vals[0]
        return (vals, grads) if want_grad else vals

    def value(self, poses) -> np.ndarray:
        """Interpolated SDF values ``(N,)`` (float64) at ``poses``."""
        return self._run(poses, False)

    def value_and_gradient(self, poses) -> tuple[np.ndarray, np.ndarray]:
        """Values ``(N,)`` and gradients ``(N, 6)`` w.r.t. x, y, z (per m), r, p, y (per rad)."""
        return self._run(poses, True)
