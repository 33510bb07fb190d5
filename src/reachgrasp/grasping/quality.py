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

import functools
from dataclasses import dataclass

import numba as nb
import numpy as np

from reachgrasp.grasping.hull3d import hull_epsilon_3d, origin_in_hull
from reachgrasp.grasping.hull_nd import hull_epsilon_nd

__all__ = [
    "GraspQuality",
    "tangent_basis",
    "friction_edges",
    "contact_wrenches",
    "hull_epsilon_volume",
    "epsilon_6d",
    "soft_finger_wrenches",
    "wrench_epsilon",
    "epsilon_3d_forces",
    "NOT_FORCE_CLOSURE",
    "hull_epsilon_3d",
    "origin_in_hull",
]

NOT_FORCE_CLOSURE = -1.0


@dataclass(frozen=True)
class GraspQuality:
    """Epsilon (> 0 means force closure, -1 otherwise) and hull volume (0 if degenerate,
    NaN when not computed)."""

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
    """All edge wrenches ``(n * n_edges, 6)``: force, torque / max_radius (compiled; the same
    numbers as :func:`friction_edges` and the cross product in NumPy)."""
    p = np.ascontiguousarray(np.asarray(points, dtype=float).reshape(-1, 3))
    n = np.ascontiguousarray(np.asarray(normals, dtype=float).reshape(-1, 3))
    mu = np.ascontiguousarray(np.broadcast_to(np.asarray(mu, dtype=float), (n.shape[0],)))
    if tangents is None:
        tx = ty = np.empty((0, 3))
    else:
        tx = np.ascontiguousarray(np.asarray(tangents[0], float).reshape(-1, 3))
        ty = np.ascontiguousarray(np.asarray(tangents[1], float).reshape(-1, 3))
    c, s = _edge_angles(int(n_edges))
    out = np.empty((n.shape[0] * int(n_edges), 6))
    _wrenches(p, n, mu, np.asarray(center_of_mass, dtype=float), float(max_radius), c, s,
              tx, ty, out)
    return out


@functools.lru_cache(maxsize=8)
def _edge_angles(n_edges: int) -> tuple[np.ndarray, np.ndarray]:
    """Cosines and sines of the cone edges' angles (read-only, shared)."""
    ang = 2.0 * np.pi * np.arange(n_edges) / n_edges
    c, s = np.cos(ang), np.sin(ang)
    c.flags.writeable = s.flags.writeable = False
    return c, s


@nb.njit(cache=True, nogil=True)
def _wrenches(p, n, mu, com, rho, c, s, tx, ty, out):
    """:func:`contact_wrenches` into ``out``: the unit normal, its tangents (given ones when
    ``tx`` has rows, else :func:`tangent_basis`'s), the cone edges and their torques."""
    m = c.shape[0]
    for i in range(n.shape[0]):
        ln = np.sqrt(n[i, 0] * n[i, 0] + n[i, 1] * n[i, 1] + n[i, 2] * n[i, 2])
        n0, n1, n2 = n[i, 0] / ln, n[i, 1] / ln, n[i, 2] / ln
        if tx.shape[0]:
            a0, a1, a2 = tx[i, 0], tx[i, 1], tx[i, 2]
            b0, b1, b2 = ty[i, 0], ty[i, 1], ty[i, 2]
        else:
            r0, r1, r2 = (1.0, 0.0, 0.0) if abs(n0) < 0.9 else (0.0, 1.0, 0.0)
            a0, a1, a2 = n1 * r2 - n2 * r1, n2 * r0 - n0 * r2, n0 * r1 - n1 * r0
            la = np.sqrt(a0 * a0 + a1 * a1 + a2 * a2)
            a0, a1, a2 = a0 / la, a1 / la, a2 / la
            b0, b1, b2 = n1 * a2 - n2 * a1, n2 * a0 - n0 * a2, n0 * a1 - n1 * a0
        q0, q1, q2 = p[i, 0] - com[0], p[i, 1] - com[1], p[i, 2] - com[2]
        for j in range(m):
            f0 = n0 + mu[i] * (c[j] * a0 + s[j] * b0)
            f1 = n1 + mu[i] * (c[j] * a1 + s[j] * b1)
            f2 = n2 + mu[i] * (c[j] * a2 + s[j] * b2)
            k = i * m + j
            out[k, 0], out[k, 1], out[k, 2] = f0, f1, f2
            out[k, 3] = (q1 * f2 - q2 * f1) / rho
            out[k, 4] = (q2 * f0 - q0 * f2) / rho
            out[k, 5] = (q0 * f1 - q1 * f0) / rho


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
    from scipy.spatial import ConvexHull, QhullError  # only here: a slow import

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
               volume_always: bool = False, volume: bool = True) -> GraspQuality:
    """6-D L1 epsilon/volume of frictional point contacts (points/normals in one frame).

    With ``volume`` the whole hull is built (qhull) for both numbers; without it, epsilon
    comes from the nearest-facet expansion of :func:`~reachgrasp.grasping.hull_nd.
    hull_epsilon_nd` (the same value within 1e-9, a small fraction of the cost; qhull when
    it cannot decide) and the volume is NaN. Grasps that are not in force closure report
    volume 0 unless ``volume_always`` (the 6-D hull is then skipped when a 3-D projection
    already excludes the origin)."""
    p = np.asarray(points, dtype=float).reshape(-1, 3)
    if p.shape[0] < 2:
        return GraspQuality(NOT_FORCE_CLOSURE, 0.0)
    w = contact_wrenches(p, normals, mu, center_of_mass, max_radius, n_edges, tangents)
    return wrench_epsilon(w, volume_always, volume)


def soft_finger_wrenches(points: np.ndarray, normals: np.ndarray, mu: np.ndarray | float,
                         center_of_mass: np.ndarray, max_radius: float, patch_radius: float,
                         n_edges: int = 8) -> np.ndarray:
    """Wrenches ``(n * (n_edges + 2), 6)`` of soft-finger contacts: the point-contact cone
    edges of :func:`contact_wrenches`, then per contact two pure-torsion edges, the unit
    normal force with a moment ``+-gamma n`` about the normal, ``gamma = (3 pi / 16) mu a``
    (m; the largest friction moment per newton of a circular Hertzian patch of radius
    ``patch_radius`` = a, m; GraspIt's soft finger linearised), torques over ``max_radius``
    as for the edges. ``patch_radius`` 0 gives point contacts plus redundant edges."""
    p = np.asarray(points, dtype=float).reshape(-1, 3)
    n = np.asarray(normals, dtype=float).reshape(-1, 3)
    n = n / np.linalg.norm(n, axis=1, keepdims=True)
    mu_a = np.broadcast_to(np.asarray(mu, dtype=float), (n.shape[0],))
    edges = contact_wrenches(p, n, mu_a, center_of_mass, max_radius, n_edges)
    gamma = (3.0 * np.pi / 16.0) * mu_a * float(patch_radius)
    base = np.cross(p - np.asarray(center_of_mass, dtype=float), n)
    tors = np.empty((n.shape[0], 2, 6))
    tors[:, :, :3] = n[:, None, :]
    tors[:, 0, 3:] = (base + gamma[:, None] * n) / max_radius
    tors[:, 1, 3:] = (base - gamma[:, None] * n) / max_radius
    return np.concatenate([edges.reshape(n.shape[0], n_edges, 6), tors],
                          axis=1).reshape(-1, 6)


def wrench_epsilon(w: np.ndarray, volume_always: bool = False,
                   volume: bool = True) -> GraspQuality:
    """Epsilon/volume of the grasp wrench hull of the wrenches ``w (m, 6)`` (unitless, as
    from :func:`contact_wrenches`); ``volume`` and ``volume_always`` as in
    :func:`epsilon_6d`."""
    # necessary conditions first (cheap): the origin must be inside the force-only and the
    # torque-only projections of the wrench hull
    if (hull_epsilon_3d(np.ascontiguousarray(w[:, :3])) <= 0
            or hull_epsilon_3d(np.ascontiguousarray(w[:, 3:])) <= 0
            or not origin_in_hull(np.ascontiguousarray(w))):
        vol = hull_epsilon_volume(w).volume if volume_always else 0.0
        return GraspQuality(NOT_FORCE_CLOSURE, vol)
    if not volume:
        eps = float(hull_epsilon_nd(w))
        if not np.isnan(eps):
            return GraspQuality(eps if eps > 1e-12 else NOT_FORCE_CLOSURE, float("nan"))
    return hull_epsilon_volume(w)


def epsilon_3d_forces(forces: np.ndarray) -> float:
    """Force-only 3-D L1 epsilon of the hull of ``forces (m, 3)``; -1 if not closure."""
    f = np.ascontiguousarray(np.asarray(forces, dtype=float).reshape(-1, 3))
    if f.shape[0] < 4:
        return NOT_FORCE_CLOSURE
    return float(hull_epsilon_3d(f))
