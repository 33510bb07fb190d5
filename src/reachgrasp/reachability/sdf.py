"""Signed distance field of a binary 6-D reachability map.

Metric (the paper's Eq. 1). A pose difference ``(dxyz, drpy)`` has length::

    d = sqrt( |dxyz / res_trans|^2 + (r * |drpy / res_rot|)^2 )

so the result is in *translation-resolution units* ("grid cells": with the default
``res_trans`` = the grid step, one translation step is 1.0, the reference's skfmm ``dx=1``
convention) and ``r`` scales rotational distance: one rotation resolution step counts as ``r``
translation steps (``r = 1``: one translation step is as far as one rotation step, exactly the
reference's ``dx=1`` on all six axes). The printed Eq. 1 is ambiguous about whether ``r``
multiplies the rotational term or its square; for the paper's chosen ``r = 1`` both agree.
With ``res_trans=None`` / ``res_rot=None`` each axis uses its own grid step, so the per-axis
cell spacing is ``(1, 1, 1, r, r, r)``; explicit resolutions give spacing
``step / res_trans`` on x, y, z and ``r * step / res_rot`` on roll, pitch, yaw.
Angle axes that span a full turn are periodic.

Sign and boundary convention: positive at reachable cells, negative at unreachable ones. The
boundary sits half a cell spacing from the boundary cells, as in scikit-fmm's zero level set
of ``binary - 0.5``: a reachable cell gets ``D_out - h`` and an unreachable one
``-(D_in - h)``, where ``D_out`` / ``D_in`` is the exact Euclidean distance (in the metric
above) to the nearest unreachable / reachable cell centre and ``h = min(spacing) / 2``. Since
every other-class cell is at least ``min(spacing)`` away, the sign always equals the map.
Its agreement with scikit-fmm (same sign, sub-cell differences; FMM is only first-order
accurate off the grid axes) is measured by ``benchmarks/sdf.py`` (figures in the README).

Degenerate maps: an all-reachable map is ``+L`` everywhere and an all-unreachable one ``-L``,
with ``L`` the grid diagonal in the same units (finite, never a crash).

Methods: ``"edt"`` (default) is an exact separable Euclidean distance transform
(Felzenszwalb-Huttenlocher lower envelope of parabolas per axis; periodic axes by tiling each
line with half a period on either side, or brute force on rings of <= 16 cells), numba-compiled
and parallel over lines. ``"fmm"`` calls scikit-fmm
(``skfmm.distance(binary - 0.5, dx=spacing, periodic=...)``), the reference's method.
Both return float32.
"""

from __future__ import annotations

import time

import numba
import numpy as np
from numba import njit, prange

from reachgrasp.errors import InputError
from reachgrasp.reachability.grid import GridSpec

__all__ = ["compute_sdf", "axis_spacing", "METHODS"]

METHODS = ("edt", "fmm")
_INF = np.inf
_RING_MAX = 16  # periodic lines up to this length use the brute-force O(n^2) pass


def axis_spacing(spec: GridSpec, ratio: float = 1.0, res_trans: float | None = None,
                 res_rot: float | None = None) -> np.ndarray:
    """Per-axis cell spacing in SDF units (see module docstring). The ratio and every
    spacing must lie in [1e-3, 1e3]: beyond, distances in float32 lose all but the largest
    axis (or overflow)."""
    if not np.isfinite(ratio) or ratio <= 0:
        raise InputError(f"metric ratio must be a positive number, got {ratio}")
    if not 1e-3 <= ratio <= 1e3:
        raise InputError(f"metric ratio {ratio:g} is outside [0.001, 1000]")
    for name, v in (("res_trans", res_trans), ("res_rot", res_rot)):
        if v is not None and (not np.isfinite(v) or v <= 0):
            raise InputError(f"{name} must be a positive number, got {v}")
    st = spec.steps
    sp = np.empty(6)
    sp[:3] = 1.0 if res_trans is None else st[:3] / res_trans
    sp[3:] = ratio * (1.0 if res_rot is None else st[3:] / res_rot)
    if not np.all((sp >= 1e-3) & (sp <= 1e3)):
        raise InputError(f"SDF cell spacing {sp.min():g} .. {sp.max():g} is outside "
                         "[0.001, 1000] (check res_trans, res_rot and the ratio)")
    return sp


def _diagonal(shape, spacing, periodic) -> float:
    ext = [(n / 2.0 if p else n - 1.0) * s for n, s, p in zip(shape, spacing, periodic,
                                                               strict=True)]
    return float(max(np.sqrt(np.sum(np.square(ext))), 1.0))


@njit(cache=True, nogil=True)
def _dt_line(f, n, w, periodic, out, pos, fv, z):
    """1-D squared distance transform of ``f`` (n,) with spacing ``w`` into ``out``."""
    # periodic: sites at -half .. n - 1 + half cover every image within n / 2 of an output
    half = n // 2 + 1 if periodic else 0
    m = n + 2 * half
    off = half
    k = -1
    for j in range(m):
        fq = f[(j - off + n * half) % n]
        if fq == _INF:
            continue
        s = (j - off) * w
        x = -_INF
        while k >= 0:
            sv = pos[k]
            x = ((fq + s * s) - (fv[k] + sv * sv)) / (2.0 * (s - sv))
            if x <= z[k]:
                k -= 1
            else:
                break
        if k < 0:
            k = 0
            z[0] = -_INF
        else:
            k += 1
            z[k] = x
        pos[k] = s
        fv[k] = fq
    if k < 0:
        for p in range(n):
            out[p] = _INF
        return
    z[k + 1] = _INF
    kk = 0
    for p in range(n):
        x = p * w
        while z[kk + 1] < x:
            kk += 1
        d = x - pos[kk]
        out[p] = d * d + fv[kk]


@njit(cache=True, nogil=True)
def _dt_ring_small(f, n, cost, out):
    """Brute-force 1-D pass on a short periodic line; ``cost[d]`` = (wrap distance d * w)^2."""
    for p in range(n):
        best = f[p]
        for q in range(n):
            d = p - q
            if d < 0:
                d = -d
            v = f[q] + cost[d]
            if v < best:
                best = v
        out[p] = best


@njit(cache=True, nogil=True)
def _ring_cost(n, w, periodic, cost):
    for d in range(n):
        dd = (min(d, n - d) if periodic else d) * w
        cost[d] = dd * dd


@njit(cache=True, nogil=True)
def _line_scratch(n, w, periodic):
    """Work arrays of :func:`_lines` for lines of length ``n`` (one set per parallel chunk):
    ``f``, ``out``, ``pos``, ``fv``, ``z`` and the ring cost of spacing ``w``."""
    m = 2 * n + 2
    cost = np.empty(n)
    _ring_cost(n, w, periodic, cost)
    return np.empty(n), np.empty(n), np.empty(m + 1), np.empty(m + 1), np.empty(m + 2), cost


@njit(cache=True, nogil=True)
def _lines(D1, D2, start, n, B, w, periodic, lo, hi, f, out, pos, fv, z, cost):
    """Pass over lines ``lo..hi`` of the ``(A, n, B)`` view of ``D1``/``D2`` at ``start``."""
    for line in range(lo, hi):
        a = line // B
        b = line - a * B
        base = start + a * n * B + b
        for D in (D1, D2):
            for i in range(n):
                f[i] = D[base + i * B]
            if periodic and n <= _RING_MAX:
                _dt_ring_small(f, n, cost, out)
            else:
                _dt_line(f, n, w, periodic, out, pos, fv, z)
            for i in range(n):
                D[base + i * B] = out[i]


@njit(cache=True, parallel=True)
def _edt_pass(D1, D2, A, n, B, w, periodic, nchunks):
    """One axis pass in place on the flat arrays ``D1``, ``D2`` viewed as ``(A, n, B)``."""
    L = A * B
    per = (L + nchunks - 1) // nchunks
    for c in prange(nchunks):
        f, out, pos, fv, z, cost = _line_scratch(n, w, periodic)
        lo = c * per
        hi = min(L, lo + per)
        _lines(D1, D2, 0, n, B, w, periodic, lo, hi, f, out, pos, fv, z, cost)


@njit(cache=True, parallel=True)
def _slab_passes(reach, D1, D2, shape, spacing, periodic):
    """All passes but the first axis's, slab by slab: each slab ``reach[i]`` (contiguous) gets
    its last-axis pass straight from the map, then passes along axes 4, 3, 2, 1 -- one
    parallel region instead of five, on cache-resident data."""
    nslab = shape[0]
    S = reach.size // nslab
    nmax = 1
    for k in range(6):
        nmax = max(nmax, shape[k])
    for s in prange(nslab):
        base = s * S
        m = 2 * nmax + 2
        f = np.empty(nmax)
        out = np.empty(nmax)
        pos = np.empty(m + 1)
        fv = np.empty(m + 1)
        z = np.empty(m + 2)
        cost = np.empty(nmax)
        site = np.empty(nmax, dtype=np.bool_)
        n5 = shape[5]
        w5 = spacing[5]
        for line in range(S // n5):
            lb = base + line * n5
            for i in range(n5):
                site[i] = reach[lb + i]
            _nearest_1d(site, False, n5, periodic[5], w5, out)
            for i in range(n5):
                D1[lb + i] = out[i]
            _nearest_1d(site, True, n5, periodic[5], w5, out)
            for i in range(n5):
                D2[lb + i] = out[i]
        for k in range(4, 0, -1):
            n = shape[k]
            B = 1
            for j in range(k + 1, 6):
                B *= shape[j]
            A = S // (n * B)
            _ring_cost(n, spacing[k], periodic[k], cost)
            _lines(D1, D2, base, n, B, spacing[k], periodic[k], 0, A * B, f, out, pos, fv, z,
                   cost)


@njit(cache=True, nogil=True)
def _nearest_1d(site, want, n, periodic, w, out):
    """Squared 1-D distance (spacing ``w``) from each cell to the nearest ``site == want``."""
    far = 4 * n + 4
    last = -far
    if periodic:
        for i in range(n):
            if site[i] == want:
                last = i - n
    for i in range(n):
        if site[i] == want:
            last = i
        out[i] = i - last
    nxt = far + n
    if periodic:
        for i in range(n - 1, -1, -1):
            if site[i] == want:
                nxt = i + n
    for i in range(n - 1, -1, -1):
        if site[i] == want:
            nxt = i
        d = nxt - i
        if d < out[i]:
            out[i] = d
        if out[i] >= far:
            out[i] = _INF
        else:
            out[i] = (out[i] * w) * (out[i] * w)


@njit(cache=True, parallel=True)
def _first_pass(reach, D1, D2, n, w, periodic, nchunks):
    """Pass along the last (contiguous) axis straight from the map: D1 to unreachable cells,
    D2 to reachable ones."""
    L = reach.size // n
    per = (L + nchunks - 1) // nchunks
    for c in prange(nchunks):
        site = np.empty(n, dtype=np.bool_)
        out = np.empty(n)
        lo = c * per
        hi = min(L, lo + per)
        for line in range(lo, hi):
            base = line * n
            for i in range(n):
                site[i] = reach[base + i]
            _nearest_1d(site, False, n, periodic, w, out)
            for i in range(n):
                D1[base + i] = out[i]
            _nearest_1d(site, True, n, periodic, w, out)
            for i in range(n):
                D2[base + i] = out[i]


@njit(cache=True, parallel=True)
def _combine(reach, d_out, d_in, h, big, res):
    for i in prange(reach.size):
        if reach[i]:
            v = d_out[i]
            res[i] = big if v == _INF else np.sqrt(v) - h
        else:
            v = d_in[i]
            res[i] = -big if v == _INF else -(np.sqrt(v) - h)


def _sq_edts(reach: np.ndarray, spacing: np.ndarray, periodic) -> tuple[np.ndarray, np.ndarray]:
    """Squared distances (float32, flat) from every cell to the nearest unreachable cell
    (``d_out``) and to the nearest reachable cell (``d_in``)."""
    shape = reach.shape
    flat = reach.ravel()
    d_out = np.empty(flat.size, dtype=np.float32)
    d_in = np.empty(flat.size, dtype=np.float32)
    nthreads = numba.get_num_threads()
    # many small chunks, handed out dynamically: robust when another process holds a core
    with numba.parallel_chunksize(1):
        if shape[0] >= 2 * nthreads:  # keep in step with _warm_up's choice
            _slab_passes(flat, d_out, d_in, np.array(shape, dtype=np.int64),
                         np.asarray(spacing, dtype=np.float64), np.array(periodic))
            B = flat.size // shape[0]
            _edt_pass(d_out, d_in, 1, shape[0], B, float(spacing[0]), bool(periodic[0]),
                      max(1, min(B, 32 * nthreads)))
            return d_out, d_in
        L = flat.size // shape[5]
        _first_pass(flat, d_out, d_in, shape[5], float(spacing[5]), bool(periodic[5]),
                    max(1, min(L, 32 * nthreads)))
        for k in range(5):
            n = shape[k]
            A = int(np.prod(shape[:k], dtype=np.int64))
            B = int(np.prod(shape[k + 1:], dtype=np.int64))
            nchunks = max(1, min(A * B, 32 * nthreads))
            _edt_pass(d_out, d_in, A, n, B, float(spacing[k]), bool(periodic[k]), nchunks)
    return d_out, d_in


_WARM: set = set()


def _warm_up(use_slabs: bool) -> None:
    """Compile (or load from cache) the kernels of one code path on a tiny map, once."""
    if use_slabs in _WARM:
        return
    nthreads = numba.get_num_threads()
    r = np.zeros((2 * nthreads if use_slabs else 1, 2, 2, 2, 2, 2), dtype=bool)
    r.flat[0] = True
    d_out, d_in = _sq_edts(r, np.ones(6), (False, False, False, True, True, True))
    _combine(r.ravel(), d_out, d_in, np.float32(0.5), np.float32(1.0),
             np.empty(r.size, dtype=np.float32))
    _WARM.add(use_slabs)


def _fmm(reach: np.ndarray, spacing: np.ndarray, periodic) -> np.ndarray:
    try:
        import skfmm
    except ImportError:
        raise InputError("method 'fmm' needs scikit-fmm (pip install scikit-fmm)") from None
    phi = reach.astype(np.float64) - 0.5
    return skfmm.distance(phi, dx=[float(s) for s in spacing], periodic=list(periodic))


def compute_sdf(reachable: np.ndarray, spec: GridSpec, ratio: float = 1.0, method: str = "edt",
                res_trans: float | None = None, res_rot: float | None = None
                ) -> tuple[np.ndarray, dict]:
    """Signed distance field (float32, ``spec.shape``) of a boolean map, plus an info dict.

    The info dict holds ``method``, ``ratio``, ``res_trans``, ``res_rot`` (None = grid step),
    ``spacing`` (per axis, SDF units), ``offset`` (the half-cell ``h``), ``saturation``
    (the ``L`` used for degenerate maps) and ``seconds`` (wall time of the transform; the
    one-off JIT compilation or cache load of the kernels happens before the clock starts).
    """
    if method not in METHODS:
        raise InputError(f"unknown SDF method '{method}' (expected one of {', '.join(METHODS)})")
    reach = np.asarray(reachable)
    if reach.shape != spec.shape:
        raise InputError(f"reachability map has shape {reach.shape}, grid is {spec.shape}")
    reach = np.ascontiguousarray(reach, dtype=bool)
    spacing = axis_spacing(spec, ratio, res_trans, res_rot)
    periodic = spec.periodic
    big = _diagonal(spec.shape, spacing, periodic)
    h = 0.5 * float(spacing.min())
    if method == "edt":
        _warm_up(spec.shape[0] >= 2 * numba.get_num_threads())
    t0 = time.perf_counter()
    n_in = int(np.count_nonzero(reach))
    if n_in == 0 or n_in == reach.size:
        sdf = np.full(spec.shape, big if n_in else -big, dtype=np.float32)
    elif method == "edt":
        d_out, d_in = _sq_edts(reach, spacing, periodic)
        res = np.empty(reach.size, dtype=np.float32)
        _combine(reach.ravel(), d_out, d_in, np.float32(h), np.float32(big), res)
        del d_out, d_in
        sdf = res.reshape(spec.shape)
    else:
        sdf = np.asarray(_fmm(reach, spacing, periodic), dtype=np.float32)
    seconds = time.perf_counter() - t0
    info = {
        "method": method,
        "ratio": float(ratio),
        "res_trans": None if res_trans is None else float(res_trans),
        "res_rot": None if res_rot is None else float(res_rot),
        "spacing": [float(s) for s in spacing],
        "offset": h if method == "edt" else None,
        "saturation": big,
        "seconds": seconds,
    }
    return sdf, info
