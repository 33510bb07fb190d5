"""Origin-to-boundary distance of a convex hull in up to 6 dimensions (compiled): the 6-D
epsilon without the whole hull.

:func:`hull_epsilon_nd` answers "how far is the origin from the boundary of conv(P)?" the
way :func:`~reachgrasp.grasping.hull3d.hull_epsilon_3d` does in 3-D: it starts from a
full-dimensional simplex of points of ``P`` and grows the polytope only where it is nearest
the origin. Each round takes the facet with the smallest offset (signed distance of its plane
from the origin, normal pointing out), asks for the point of ``P`` farthest along its normal
and, when that point lies beyond the plane, replaces every facet the point sees by the cone
from the point over their horizon. When no point lies beyond the nearest facet, its plane
supports the whole hull: its offset is the answer if positive, and the origin is not
strictly inside otherwise (-1).

Why the answer is exact: the grown polytope Q lies inside conv(P). When the nearest facet of
Q (offset d > 0) supports conv(P), every facet of Q has offset >= d, so the origin is inside
Q and d is its distance to Q's boundary, a lower bound for conv(P); the supporting plane at
distance d is an upper bound. A 6-D grasp wrench hull of ~100 points has thousands of facets;
the expansion typically builds a hundred or so.

Numerical trouble (a facet normal that cannot be computed, more facets than the buffer, more
than 4,096 points) returns NaN, and the caller falls back to qhull. Relative tolerance 1e-10
of the point set's scale; units are those of ``P``.
"""

from __future__ import annotations

import numba as nb
import numpy as np

__all__ = ["hull_epsilon_nd", "MAX_FACETS"]

MAX_FACETS = 8192
_MAX_POINTS = 4096  # ridge keys pack d - 1 <= 5 point indices into 12 bits each


@nb.njit(cache=True, inline="always")
def _dot(P, i, N, f):
    acc = 0.0
    for a in range(P.shape[1]):
        acc += P[i, a] * N[f, a]
    return acc


@nb.njit(cache=True, inline="always")
def _reject(v, B, k, passes):
    """``v`` minus its projections on the orthonormal rows ``B[:k]``, ``passes`` times over
    (two for a vector kept in the basis: Gram-Schmidt's loss of orthogonality)."""
    for _ in range(passes):
        for s in range(k):
            proj = 0.0
            for a in range(v.shape[0]):
                proj += v[a] * B[s, a]
            for a in range(v.shape[0]):
                v[a] -= proj * B[s, a]


@nb.njit(cache=True, inline="always")
def _sq_norm(v):
    acc = 0.0
    for a in range(v.shape[0]):
        acc += v[a] * v[a]
    return acc


@nb.njit(cache=True)
def _facet(P, verts, c, tol, n_out):
    """Unit normal of the hyperplane through ``P[verts]`` (``d`` points) into ``n_out``,
    pointing away from the interior point ``c``; returns the plane's offset, or NaN when the
    points do not span a hyperplane or ``c`` lies on it."""
    d = P.shape[1]
    Q = np.empty((d - 1, d))
    for r in range(d - 1):  # Gram-Schmidt of the edge vectors from verts[0]
        for a in range(d):
            Q[r, a] = P[verts[r + 1], a] - P[verts[0], a]
        _reject(Q[r], Q, r, 2)
        ln = np.sqrt(_sq_norm(Q[r]))
        if ln <= tol:
            return np.nan
        for a in range(d):
            Q[r, a] /= ln
    # the normal: the coordinate axis least covered by the edges, made orthogonal to them
    best, best_cover = 0, np.inf
    for a in range(d):
        cover = 0.0
        for r in range(d - 1):
            cover += Q[r, a] * Q[r, a]
        if cover < best_cover:
            best, best_cover = a, cover
    for a in range(d):
        n_out[a] = 1.0 if a == best else 0.0
    _reject(n_out, Q, d - 1, 2)
    ln = np.sqrt(_sq_norm(n_out))
    if ln <= 1e-6:
        return np.nan
    off = 0.0
    side = 0.0
    for a in range(d):
        n_out[a] /= ln
        off += n_out[a] * P[verts[0], a]
        side += n_out[a] * c[a]
    if abs(side - off) <= tol:
        return np.nan
    if side > off:
        for a in range(d):
            n_out[a] = -n_out[a]
        off = -off
    return off


@nb.njit(cache=True)
def _start(P, tol):
    """``d + 1`` affinely independent points of ``P`` (greedy: each the farthest from the
    affine hull of those before), or ``idx[0] = -1`` when ``P`` is flat within ``tol``."""
    m, d = P.shape
    idx = np.empty(d + 1, dtype=np.int64)
    B = np.empty((d, d))
    i0 = 0
    for i in range(m):
        if P[i, 0] < P[i0, 0]:
            i0 = i
    idx[0] = i0
    r = np.empty(d)
    for k in range(d):
        best, best_len = -1, -1.0
        for i in range(m):
            for a in range(d):
                r[a] = P[i, a] - P[i0, a]
            _reject(r, B, k, 1)
            ln = _sq_norm(r)
            if ln > best_len:
                best, best_len = i, ln
        best_len = np.sqrt(best_len)
        if best_len <= 1e3 * tol:
            idx[0] = -1
            return idx
        idx[k + 1] = best
        for a in range(d):
            B[k, a] = P[best, a] - P[i0, a]
        _reject(B[k], B, k, 2)
        ln = np.sqrt(_sq_norm(B[k]))
        for a in range(d):
            B[k, a] /= ln
    return idx


@nb.njit(cache=True, nogil=True)
def hull_epsilon_nd(P):
    """Distance from the origin to the boundary of conv(``P (m, d)``), ``2 <= d <= 6``; -1
    when the origin is not strictly inside or the points are flat; NaN when the expansion
    could not decide (the caller should ask an exact hull)."""
    m, d = P.shape
    if m <= d:
        return -1.0
    if m > _MAX_POINTS or d > 6 or d < 2:
        return np.nan
    scale = 0.0
    for i in range(m):
        for a in range(d):
            scale = max(scale, abs(P[i, a]))
    if scale <= 1e-300:
        return -1.0
    tol = 1e-10 * scale
    idx = _start(P, tol)
    if idx[0] < 0:
        return -1.0
    c = np.zeros(d)
    for k in range(d + 1):
        for a in range(d):
            c[a] += P[idx[k], a] / (d + 1)
    V = np.empty((MAX_FACETS, d), dtype=np.int64)
    N = np.empty((MAX_FACETS, d))
    off = np.empty(MAX_FACETS)
    alive = np.zeros(MAX_FACETS, dtype=np.bool_)
    verts = np.empty(d, dtype=np.int64)
    nf = 0
    for j in range(d + 1):  # the start simplex's facets, vertices sorted
        k = 0
        for i in range(d + 1):
            if i != j:
                verts[k] = idx[i]
                k += 1
        verts.sort()
        o = _facet(P, verts, c, tol, N[nf])
        if np.isnan(o):
            return np.nan
        V[nf] = verts
        off[nf] = o
        alive[nf] = True
        nf += 1
    base = np.int64(_MAX_POINTS)
    keys = np.empty(MAX_FACETS * d, dtype=np.int64)
    ridge = np.empty(d - 1, dtype=np.int64)
    for _ in range(m + 1):
        k = -1
        for f in range(nf):
            if alive[f] and (k < 0 or off[f] < off[k]):
                k = f
        s, best = -1, -np.inf
        for i in range(m):
            h = _dot(P, i, N, k)
            if h > best:
                s, best = i, h
        if best <= off[k] + tol:
            return off[k] if off[k] > 1e-12 else -1.0
        nk = 0  # ridges of the facets s sees; a ridge seen once is on the horizon
        for f in range(nf):
            if alive[f] and _dot(P, s, N, f) > off[f] + tol:
                alive[f] = False
                for j in range(d):
                    key = np.int64(0)
                    for i in range(d):
                        if i != j:
                            key = key * base + V[f, i]
                    keys[nk] = key
                    nk += 1
        srt = np.sort(keys[:nk])
        if nf + nk > MAX_FACETS:  # compact the live facets first
            w = 0
            for f in range(nf):
                if alive[f]:
                    V[w] = V[f]
                    N[w] = N[f]
                    off[w] = off[f]
                    alive[w] = True
                    w += 1
            for f in range(w, nf):
                alive[f] = False
            nf = w
            if nf + nk > MAX_FACETS:
                return np.nan
        i = 0
        while i < nk:
            j = i + 1
            while j < nk and srt[j] == srt[i]:
                j += 1
            if j - i == 1:  # a horizon ridge: the new facet is it plus s, sorted
                key = srt[i]
                for r in range(d - 2, -1, -1):
                    ridge[r] = key % base
                    key //= base
                w = 0
                placed = False
                for r in range(d - 1):
                    if not placed and s < ridge[r]:
                        verts[w] = s
                        w += 1
                        placed = True
                    verts[w] = ridge[r]
                    w += 1
                if not placed:
                    verts[w] = s
                o = _facet(P, verts, c, tol, N[nf])
                if np.isnan(o):
                    return np.nan
                V[nf] = verts
                off[nf] = o
                alive[nf] = True
                nf += 1
            i = j
    return np.nan
