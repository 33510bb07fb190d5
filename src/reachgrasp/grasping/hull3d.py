"""Origin-to-boundary distance of a 3-D convex hull, compiled (the potential energy's ``gq``).

:func:`hull_epsilon_3d` answers "how far is the origin from the boundary of conv(P)?" without
building the whole hull: it starts from a tetrahedron of extreme points and, as the expanding
polytope algorithm (EPA) does, only grows the polytope where it is nearest the origin. Each
round takes the nearest face, asks for the point of ``P`` farthest along its normal (the
support point) and adds it; when no point lies beyond that face's plane, the plane supports
the whole hull and its offset is the answer. A face whose plane supports the hull and does not
have the origin strictly inside proves that the origin is outside: -1.

:func:`hull_epsilon_3d_full` inserts every point (an incremental hull) and serves as the
fallback for degenerate inputs and as the tests' second reference besides qhull. Both are exact
up to a relative tolerance of 1e-10 of the point-set scale. Units are those of ``P``.

:func:`origin_in_hull` (any dimension) is the 6-D epsilon's cheap pre-test: a phase-1 simplex
that can prove the origin outside the hull before qhull is asked for the whole 6-D hull.
"""

from __future__ import annotations

import numba as nb
import numpy as np

__all__ = ["hull_epsilon_3d", "hull_epsilon_3d_full", "origin_in_hull"]


@nb.njit(cache=True)
def _plane(P, a, b, c):
    """Unit normal, offset and twice the area of the triangle ``P[a], P[b], P[c]``."""
    ux, uy, uz = P[b, 0] - P[a, 0], P[b, 1] - P[a, 1], P[b, 2] - P[a, 2]
    vx, vy, vz = P[c, 0] - P[a, 0], P[c, 1] - P[a, 1], P[c, 2] - P[a, 2]
    nx = uy * vz - uz * vy
    ny = uz * vx - ux * vz
    nz = ux * vy - uy * vx
    n = np.sqrt(nx * nx + ny * ny + nz * nz)
    if n < 1e-300:
        return 0.0, 0.0, 0.0, 0.0, 0.0
    nx /= n
    ny /= n
    nz /= n
    return nx, ny, nz, nx * P[a, 0] + ny * P[a, 1] + nz * P[a, 2], n


@nb.njit(cache=True)
def _start(P, tol, scale):
    """A full-dimensional tetrahedron ``(i0, i1, i2, i3)`` of extreme points, or ``i0 = -1``
    when the points are (within ``tol``) collinear or coplanar."""
    m = P.shape[0]
    i0 = 0
    for i in range(m):
        if P[i, 0] < P[i0, 0]:
            i0 = i
    i1 = i0
    best = -1.0
    for i in range(m):
        d = (P[i, 0] - P[i0, 0]) ** 2 + (P[i, 1] - P[i0, 1]) ** 2 + (P[i, 2] - P[i0, 2]) ** 2
        if d > best:
            best = d
            i1 = i
    if best <= tol * tol:
        return -1, 0, 0, 0
    i2 = i0
    best = -1.0
    for i in range(m):
        ar = _plane(P, i0, i1, i)[4]
        if ar > best:
            best = ar
            i2 = i
    if best <= tol * scale:
        return -1, 0, 0, 0
    nx, ny, nz, off, _ = _plane(P, i0, i1, i2)
    i3 = i0
    best = -1.0
    for i in range(m):
        d = abs(nx * P[i, 0] + ny * P[i, 1] + nz * P[i, 2] - off)
        if d > best:
            best = d
            i3 = i
    if best <= tol:
        return -1, 0, 0, 0
    return i0, i1, i2, i3


@nb.njit(cache=True)
def _insert(P, p, F, N, nf, vis, edges, cx, cy, cz, tol):
    """Add point ``p`` to the polytope of faces ``F[:nf]`` (vertex indices) with outward planes
    ``N[:nf]`` (normal, offset), seen from the interior point ``c``. Returns the new face
    count (unchanged when ``p`` is within ``tol`` of the polytope), or -1 when the arrays are
    full."""
    nv = 0
    for f in range(nf):
        if N[f, 0] * P[p, 0] + N[f, 1] * P[p, 1] + N[f, 2] * P[p, 2] - N[f, 3] > tol:
            vis[nv] = f
            nv += 1
    if nv == 0:
        return nf
    ne = 0
    for q in range(nv):
        f = vis[q]
        for e in range(3):
            edges[ne, 0] = F[f, e]
            edges[ne, 1] = F[f, (e + 1) % 3]
            ne += 1
        F[f, 0] = -1  # dropped below
    k = 0  # compact the faces still seen as hull faces
    for f in range(nf):
        if F[f, 0] >= 0:
            if k != f:
                F[k, 0], F[k, 1], F[k, 2] = F[f, 0], F[f, 1], F[f, 2]
                N[k, 0], N[k, 1], N[k, 2], N[k, 3] = N[f, 0], N[f, 1], N[f, 2], N[f, 3]
            k += 1
    nf = k
    if nf + ne > F.shape[0]:
        return -1
    for e in range(ne):  # horizon edges (their twin belongs to no visible face) get a new face
        a, b = edges[e, 0], edges[e, 1]
        horizon = True
        for e2 in range(ne):
            if edges[e2, 0] == b and edges[e2, 1] == a:
                horizon = False
                break
        if not horizon:
            continue
        nx, ny, nz, off, ar = _plane(P, a, b, p)
        if ar <= 0.0:
            continue
        if nx * cx + ny * cy + nz * cz - off > 0:
            nx, ny, nz, off = -nx, -ny, -nz, -off
        F[nf, 0], F[nf, 1], F[nf, 2] = a, b, p
        N[nf, 0], N[nf, 1], N[nf, 2], N[nf, 3] = nx, ny, nz, off
        nf += 1
    return nf


@nb.njit(cache=True)
def _setup(P):
    """Scale tolerance, face arrays holding the start tetrahedron's four faces (``nf = 0``
    when the points are degenerate) with the insertion's scratch arrays, the tetrahedron's
    centre and its vertices."""
    m = P.shape[0]
    scale = 0.0
    for i in range(m):
        for k in range(3):
            scale = max(scale, abs(P[i, k]))
    tol = 1e-10 * scale
    cap = 16 * m + 64
    F = np.empty((cap, 3), dtype=np.int64)
    N = np.empty((cap, 4))
    vis = np.empty(cap, dtype=np.int64)
    edges = np.empty((3 * cap, 2), dtype=np.int64)
    if m < 4 or scale <= 0.0:
        return tol, F, N, vis, edges, 0, 0.0, 0.0, 0.0, (0, 0, 0, 0)
    i0, i1, i2, i3 = _start(P, tol, scale)
    if i0 < 0:
        return tol, F, N, vis, edges, 0, 0.0, 0.0, 0.0, (0, 0, 0, 0)
    cx = 0.25 * (P[i0, 0] + P[i1, 0] + P[i2, 0] + P[i3, 0])
    cy = 0.25 * (P[i0, 1] + P[i1, 1] + P[i2, 1] + P[i3, 1])
    cz = 0.25 * (P[i0, 2] + P[i1, 2] + P[i2, 2] + P[i3, 2])
    init = ((i0, i1, i2), (i0, i1, i3), (i0, i2, i3), (i1, i2, i3))
    for t in range(4):
        a, b, c = init[t]
        nx, ny, nz, off, _ = _plane(P, a, b, c)
        if nx * cx + ny * cy + nz * cz - off > 0:  # orient outward
            b, c = c, b
            nx, ny, nz, off = -nx, -ny, -nz, -off
        F[t, 0], F[t, 1], F[t, 2] = a, b, c
        N[t, 0], N[t, 1], N[t, 2], N[t, 3] = nx, ny, nz, off
    return tol, F, N, vis, edges, 4, cx, cy, cz, (i0, i1, i2, i3)


@nb.njit(cache=True, nogil=True)
def hull_epsilon_3d_full(P):
    """:func:`hull_epsilon_3d` by building the whole hull (every point inserted)."""
    tol, F, N, vis, edges, nf, cx, cy, cz, start = _setup(P)
    if nf == 0:
        return -1.0
    m = P.shape[0]
    # far points first: the hull grows fast and most later points test as interior
    key = np.empty(m)
    for i in range(m):
        key[i] = -((P[i, 0] - cx) ** 2 + (P[i, 1] - cy) ** 2 + (P[i, 2] - cz) ** 2)
    order = np.argsort(key)
    for oi in range(m):
        p = order[oi]
        if p == start[0] or p == start[1] or p == start[2] or p == start[3]:
            continue
        nf = _insert(P, p, F, N, nf, vis, edges, cx, cy, cz, tol)
        if nf < 0:
            return -1.0
    eps = np.inf
    for f in range(nf):
        eps = min(eps, N[f, 3])
    return eps if eps > tol else -1.0


@nb.njit(cache=True, nogil=True)
def hull_epsilon_3d(P):
    """Distance from the origin to the boundary of the convex hull of ``P (m, 3)``.

    Returns -1 when the hull is flat or the origin is not strictly inside it.
    """
    tol, F, N, vis, edges, nf, cx, cy, cz, _ = _setup(P)
    if nf == 0:
        return -1.0
    m = P.shape[0]
    for _ in range(m + 1):  # each round adds a new vertex
        fmin = 0
        for f in range(1, nf):
            if N[f, 3] < N[fmin, 3]:
                fmin = f
        nx, ny, nz, off = N[fmin, 0], N[fmin, 1], N[fmin, 2], N[fmin, 3]
        ps = 0
        h = -np.inf
        for i in range(m):
            d = nx * P[i, 0] + ny * P[i, 1] + nz * P[i, 2]
            if d > h:
                h = d
                ps = i
        if h - off <= tol:  # the nearest face's plane supports the whole hull
            return off if off > tol else -1.0
        nf = _insert(P, ps, F, N, nf, vis, edges, cx, cy, cz, tol)
        if nf <= 0:
            break
    return hull_epsilon_3d_full(P)  # degenerate faces stalled the expansion


@nb.njit(cache=True, nogil=True)
def origin_in_hull(P):
    """False only when the origin is certified outside conv(``P (m, d)``).

    Phase 1 of the simplex method, Bland's rule, on ``P.T @ l = 0``, ``sum(l) = 1``,
    ``l >= 0``. When the artificial variables keep a positive optimum, the final duals give
    a direction ``u`` with ``u . p < 0`` for every point, which is checked directly: the
    origin is then strictly separated from the hull. Every other outcome (inside, on the
    boundary, an uncertified or numerically doubtful answer) returns True and leaves the
    decision to an exact hull.
    """
    m, d = P.shape
    rows = d + 1
    cols = m + rows  # weights, then one artificial per row
    tab = np.zeros((rows, cols + 1))
    for r in range(d):
        for i in range(m):
            tab[r, i] = P[i, r]
    for i in range(m):
        tab[d, i] = 1.0
    tab[d, cols] = 1.0  # right-hand sides: 0 (d rows) and 1, all >= 0
    for r in range(rows):
        tab[r, m + r] = 1.0
    basis = np.empty(rows, dtype=np.int64)
    for r in range(rows):
        basis[r] = m + r
    scale = 1.0
    for i in range(m):
        for r in range(d):
            scale = max(scale, abs(P[i, r]))
    tol = 1e-9 * scale
    cost = np.zeros(cols + 1)  # reduced costs of sum(artificials); duals start at 1
    for j in range(m):
        acc = 0.0
        for r in range(rows):
            acc += tab[r, j]
        cost[j] = -acc
    cost[cols] = -1.0
    for _ in range(50 * (cols + rows)):
        enter = -1
        for j in range(cols):  # Bland: the lowest index with a negative reduced cost
            if cost[j] < -tol:
                enter = j
                break
        if enter < 0:
            break
        leave = -1
        best = np.inf
        for r in range(rows):
            a = tab[r, enter]
            if a > tol:
                ratio = tab[r, cols] / a
                if leave < 0 or ratio < best or (ratio == best and basis[r] < basis[leave]):
                    best = ratio
                    leave = r
        if leave < 0:
            return True  # cannot happen in phase 1; do not decide
        piv = tab[leave, enter]
        for j in range(cols + 1):
            tab[leave, j] /= piv
        for r in range(rows):
            if r != leave:
                f = tab[r, enter]
                if f != 0.0:
                    for j in range(cols + 1):
                        tab[r, j] -= f * tab[leave, j]
        f = cost[enter]
        for j in range(cols + 1):
            cost[j] -= f * tab[leave, j]
        basis[leave] = enter
    if -cost[cols] <= 1e-7:  # the artificials' optimum: (nearly) feasible
        return True
    # duals y_r = 1 - reduced cost of artificial r; u = y[:d] separates if u . p < 0 for all
    un = 0.0
    for r in range(d):
        un += (1.0 - cost[m + r]) ** 2
    un = np.sqrt(un)
    if un == 0.0:
        return True
    for i in range(m):
        h = 0.0
        for r in range(d):
            h += (1.0 - cost[m + r]) * P[i, r]
        if h >= -1e-9 * un * scale:
            return True  # no certificate
    return False
