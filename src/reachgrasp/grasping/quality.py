"""Grasp quality: Ferrari-Canny epsilon and volume with L1 (union) grasp wrench space.

Point contacts with Coulomb friction; each cone is linearised with ``n_edges`` (default 8)
edges ``f_j = n + mu (cos(j 2pi/8) t_x + sin(j 2pi/8) t_y)`` with ``n`` the unit contact normal
pointing INTO the object (the direction the hand pushes). Torques are ``(r x f) / rho`` with
``r = p - centre of mass`` and ``rho`` the object's max radius, so wrenches are unitless.
The grasp wrench space is the convex hull (qhull ``QJ``) of the union of all edge wrenches;
epsilon is the distance from the origin to the nearest facet, ``-1`` when the origin is not
strictly inside or the hull is degenerate. Units: points in metres (only ratios to ``rho``
matter), epsilon/volume unitless.
"""

from __future__ import annotations

from dataclasses import dataclass

import numba as nb
import numpy as np
from scipy.spatial import ConvexHull, QhullError

__all__ = [
    "GraspQuality",
    "tangent_basis",
    "friction_edges",
    "contact_wrenches",
    "hull_epsilon_volume",
    "epsilon_6d",
    "epsilon_3d_forces",
    "NOT_FORCE_CLOSURE",
    "hull_epsilon_3d",
]

NOT_FORCE_CLOSURE = -1.0


@dataclass(frozen=True)
class GraspQuality:
    """Epsilon (> 0 means force closure, -1 otherwise) and hull volume (0 if degenerate)."""

    epsilon: float
    volume: float

    @property
    def force_closure(self) -> bool:
        return self.epsilon > 0.0


def tangent_basis(normals: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Two unit tangents ``(n, 3)`` each, orthogonal to the unit ``normals (n, 3)``."""
    n = np.asarray(normals, dtype=float).reshape(-1, 3)
    ref = np.where(np.abs(n[:, :1]) < 0.9, np.array([[1.0, 0, 0]]), np.array([[0, 1.0, 0]]))
    tx = np.cross(n, ref)
    tx /= np.linalg.norm(tx, axis=1, keepdims=True)
    ty = np.cross(n, tx)
    return tx, ty


def friction_edges(normals: np.ndarray, mu: np.ndarray | float, n_edges: int = 8,
                   tangents: tuple[np.ndarray, np.ndarray] | None = None) -> np.ndarray:
    """Cone edges ``(n, n_edges, 3)`` for unit ``normals (n, 3)`` and friction ``mu``."""
    n = np.asarray(normals, dtype=float).reshape(-1, 3)
    n = n / np.linalg.norm(n, axis=1, keepdims=True)
    mu = np.broadcast_to(np.asarray(mu, dtype=float), (n.shape[0],))
    tx, ty = tangent_basis(n) if tangents is None else (np.asarray(tangents[0], float),
                                                        np.asarray(tangents[1], float))
    ang = 2.0 * np.pi * np.arange(n_edges) / n_edges
    c, s = np.cos(ang), np.sin(ang)
    t = c[None, :, None] * tx[:, None, :] + s[None, :, None] * ty[:, None, :]
    return n[:, None, :] + mu[:, None, None] * t


def contact_wrenches(points: np.ndarray, normals: np.ndarray, mu: np.ndarray | float,
                     center_of_mass: np.ndarray, max_radius: float, n_edges: int = 8,
                     tangents: tuple[np.ndarray, np.ndarray] | None = None) -> np.ndarray:
    """All edge wrenches ``(n * n_edges, 6)``: force, torque / max_radius."""
    p = np.asarray(points, dtype=float).reshape(-1, 3)
    f = friction_edges(normals, mu, n_edges, tangents)
    r = p - np.asarray(center_of_mass, dtype=float)
    tau = np.cross(r[:, None, :], f) / float(max_radius)
    return np.concatenate([f, tau], axis=2).reshape(-1, 6)


def hull_epsilon_volume(points: np.ndarray, check_rank: bool = True) -> GraspQuality:
    """Epsilon and volume of the convex hull of ``points (m, d)`` about the origin.

    ``check_rank`` first rejects point sets spanning less than ``d`` dimensions (exact -1
    instead of a joggled sliver)."""
    pts = np.asarray(points, dtype=float)
    m, d = pts.shape
    if m <= d:
        return GraspQuality(NOT_FORCE_CLOSURE, 0.0)
    if check_rank:
        sv = np.linalg.svd(pts, compute_uv=False)
        if sv[-1] <= 1e-9 * max(sv[0], 1e-300):  # wrenches span a subspace: no closure
            return GraspQuality(NOT_FORCE_CLOSURE, 0.0)
    try:
        hull = ConvexHull(pts, qhull_options="QJ")
    except (QhullError, ValueError):
        return GraspQuality(NOT_FORCE_CLOSURE, 0.0)
    # equations: unit outward normal . x + offset <= 0 inside; origin distance = -offset.
    dist = -hull.equations[:, -1]
    eps = float(dist.min())
    vol = float(hull.volume)
    if not np.isfinite(eps) or eps <= 1e-12:
        return GraspQuality(NOT_FORCE_CLOSURE, vol)
    return GraspQuality(eps, vol)


def epsilon_6d(points: np.ndarray, normals: np.ndarray, mu: np.ndarray | float,
               center_of_mass: np.ndarray, max_radius: float, n_edges: int = 8,
               tangents: tuple[np.ndarray, np.ndarray] | None = None,
               volume_always: bool = False) -> GraspQuality:
    """6-D L1 epsilon/volume of frictional point contacts (points/normals in one frame).

    Grasps that are not in force closure report volume 0 unless ``volume_always`` (the
    6-D hull is then skipped when a 3-D projection already excludes the origin)."""
    p = np.asarray(points, dtype=float).reshape(-1, 3)
    if p.shape[0] < 2:
        return GraspQuality(NOT_FORCE_CLOSURE, 0.0)
    w = contact_wrenches(p, normals, mu, center_of_mass, max_radius, n_edges, tangents)
    # necessary conditions first (cheap): the origin must be inside the force-only and the
    # torque-only projections of the wrench hull
    if (hull_epsilon_3d(np.ascontiguousarray(w[:, :3])) <= 0
            or hull_epsilon_3d(np.ascontiguousarray(w[:, 3:])) <= 0):
        vol = hull_epsilon_volume(w).volume if volume_always else 0.0
        return GraspQuality(NOT_FORCE_CLOSURE, vol)
    return hull_epsilon_volume(w)


def epsilon_3d_forces(forces: np.ndarray) -> float:
    """Force-only 3-D L1 epsilon of the hull of ``forces (m, 3)``; -1 if not closure."""
    f = np.ascontiguousarray(np.asarray(forces, dtype=float).reshape(-1, 3))
    if f.shape[0] < 4:
        return NOT_FORCE_CLOSURE
    return float(hull_epsilon_3d(f))


# --------------------------------------------------------------------------- fast 3-D hull

@nb.njit(cache=True, fastmath=False)
def _plane(P, a, b, c):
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


@nb.njit(cache=True, fastmath=False)
def hull_epsilon_3d(P):
    """Origin-to-boundary distance of the convex hull of ``P (m, 3)`` (incremental hull).

    Returns -1 when the hull is flat or the origin is not strictly inside. Exact up to a
    relative tolerance of 1e-10 of the point-set scale.
    """
    m = P.shape[0]
    if m < 4:
        return -1.0
    scale = 0.0
    for i in range(m):
        for k in range(3):
            scale = max(scale, abs(P[i, k]))
    if scale <= 0.0:
        return -1.0
    tol = 1e-10 * scale
    # initial tetrahedron from extreme points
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
        return -1.0
    i2 = i0
    best = -1.0
    for i in range(m):
        _, _, _, _, ar = _plane(P, i0, i1, i)
        if ar > best:
            best = ar
            i2 = i
    if best <= tol * scale:
        return -1.0
    nx, ny, nz, off, _ = _plane(P, i0, i1, i2)
    i3 = i0
    best = -1.0
    for i in range(m):
        d = abs(nx * P[i, 0] + ny * P[i, 1] + nz * P[i, 2] - off)
        if d > best:
            best = d
            i3 = i
    if best <= tol:
        return -1.0
    cx = 0.25 * (P[i0, 0] + P[i1, 0] + P[i2, 0] + P[i3, 0])
    cy = 0.25 * (P[i0, 1] + P[i1, 1] + P[i2, 1] + P[i3, 1])
    cz = 0.25 * (P[i0, 2] + P[i1, 2] + P[i2, 2] + P[i3, 2])
    cap = 16 * m + 64
    F = np.empty((cap, 3), dtype=np.int64)
    N = np.empty((cap, 4))
    alive = np.zeros(cap, dtype=np.bool_)
    nf = 0
    init = ((i0, i1, i2), (i0, i1, i3), (i0, i2, i3), (i1, i2, i3))
    for t in range(4):
        a, b, c = init[t]
        nx, ny, nz, off, _ = _plane(P, a, b, c)
        if nx * cx + ny * cy + nz * cz - off > 0:  # orient outward
            b, c = c, b
            nx, ny, nz, off = -nx, -ny, -nz, -off
        F[nf, 0], F[nf, 1], F[nf, 2] = a, b, c
        N[nf, 0], N[nf, 1], N[nf, 2], N[nf, 3] = nx, ny, nz, off
        alive[nf] = True
        nf += 1
    vis = np.empty(cap, dtype=np.int64)
    edges = np.empty((3 * cap, 2), dtype=np.int64)
    # far points first: the hull grows fast and most later points test as interior
    key = np.empty(m)
    for i in range(m):
        key[i] = -((P[i, 0] - cx) ** 2 + (P[i, 1] - cy) ** 2 + (P[i, 2] - cz) ** 2)
    order = np.argsort(key)
    for oi in range(m):
        p = order[oi]
        if p == i0 or p == i1 or p == i2 or p == i3:
            continue
        nv = 0
        for f in range(nf):
            h = N[f, 0] * P[p, 0] + N[f, 1] * P[p, 1] + N[f, 2] * P[p, 2] - N[f, 3]
            if alive[f] and h > tol:
                vis[nv] = f
                nv += 1
        if nv == 0:
            continue
        ne = 0
        for q in range(nv):
            f = vis[q]
            for e in range(3):
                edges[ne, 0] = F[f, e]
                edges[ne, 1] = F[f, (e + 1) % 3]
                ne += 1
            alive[f] = False
        # compact: drop the faces just made invisible (keeps the scans over live faces)
        k = 0
        for f in range(nf):
            if alive[f]:
                if k != f:
                    F[k, 0], F[k, 1], F[k, 2] = F[f, 0], F[f, 1], F[f, 2]
                    N[k, 0], N[k, 1], N[k, 2], N[k, 3] = N[f, 0], N[f, 1], N[f, 2], N[f, 3]
                    alive[k] = True
                k += 1
        for f in range(k, nf):
            alive[f] = False
        nf = k
        if nf + ne > cap:
            return -1.0
        for e in range(ne):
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
            alive[nf] = True
            nf += 1
    eps = np.inf
    for f in range(nf):
        if alive[f] and N[f, 3] < eps:
            eps = N[f, 3]
    if eps <= tol:
        return -1.0
    return eps
