"""Virtual contacts (GraspIt's pre-contact points) and the real contacts of a closed hand.

All in the OBJECT frame (metres). A virtual contact is a point on a link with an outward
normal; its geometry is the distance to the object surface and the cosine between its normal
and the direction to the closest surface point. Real contacts are the link samples touching
the object after autograsp, with normals pointing INTO the object.
"""

from __future__ import annotations

from dataclasses import dataclass

import numba as nb
import numpy as np

from reachgrasp.geometry.rigid import transform_point
from reachgrasp.grasping.distance_grid import (
    grid_distance,
    grid_distance_gradient,
    grid_lower_bound,
)
from reachgrasp.grasping.objects import GraspObject, friction
from reachgrasp.grasping.world import CollisionWorld, hand_link_poses

__all__ = ["CONTACT_TOL", "Contact", "VirtualContactGeometry", "vc_geometry",
           "virtual_contacts", "hand_mu", "real_contacts", "near_clusters", "sample_distances",
           "spread_contacts"]

CONTACT_TOL = 0.002      # m: a link sample this close to the object is touching


@dataclass(frozen=True)
class Contact:
    """A real contact: ``point`` on the object surface and unit ``normal`` pointing INTO the
    object (direction of the normal force), both in the object frame (m); ``mu`` friction."""

    point: np.ndarray
    normal: np.ndarray
    link: str
    mu: float

    def to_dict(self) -> dict:
        return {"point": [float(x) for x in self.point], "normal": [float(x) for x in self.normal],
                "link": self.link, "mu": float(self.mu)}


@dataclass
class VirtualContactGeometry:
    """Virtual contacts of one state in the object frame: ``distance`` (m), ``cos`` (normal vs.
    direction to the closest surface point), ``points`` and unit ``normals`` (nc, 3), ``mu``."""

    distance: np.ndarray
    cos: np.ndarray
    points: np.ndarray
    normals: np.ndarray
    mu: np.ndarray


@nb.njit(cache=True, fastmath=True)
def vc_geometry(poses, vcs, grid, out_d, out_cos, out_p, out_n):
    """Virtual contacts ``vcs`` (:class:`VirtualContactArrays`) of the hand at link frames
    ``poses`` against the object's distance ``grid``: distance (m, >= 0) to the surface,
    cosine between the contact normal and the direction to the closest surface point,
    position and normal, all in the object frame."""
    lo, pitch, vals, grad = grid
    vc_link, vc_point, vc_normal = vcs
    for c in range(vc_link.shape[0]):
        T = poses[vc_link[c]]
        px, py, pz = vc_point[c, 0], vc_point[c, 1], vc_point[c, 2]
        x = T[0, 0] * px + T[0, 1] * py + T[0, 2] * pz + T[0, 3]
        y = T[1, 0] * px + T[1, 1] * py + T[1, 2] * pz + T[1, 3]
        z = T[2, 0] * px + T[2, 1] * py + T[2, 2] * pz + T[2, 3]
        nx0, ny0, nz0 = vc_normal[c, 0], vc_normal[c, 1], vc_normal[c, 2]
        nx = T[0, 0] * nx0 + T[0, 1] * ny0 + T[0, 2] * nz0
        ny = T[1, 0] * nx0 + T[1, 1] * ny0 + T[1, 2] * nz0
        nz = T[2, 0] * nx0 + T[2, 1] * ny0 + T[2, 2] * nz0
        d, gx, gy, gz = grid_distance_gradient(x, y, z, lo, pitch, vals, grad)
        out_p[c, 0] = x
        out_p[c, 1] = y
        out_p[c, 2] = z
        out_n[c, 0] = nx
        out_n[c, 1] = ny
        out_n[c, 2] = nz
        if d >= 0.0:  # direction toward the closest surface point is -grad
            out_d[c] = d
            out_cos[c] = -(nx * gx + ny * gy + nz * gz)
        else:  # inside: the closest surface point lies along +grad
            out_d[c] = -d
            out_cos[c] = nx * gx + ny * gy + nz * gz


def hand_mu(hand, obj: GraspObject) -> np.ndarray:
    """Friction of each virtual contact's link material against the object material."""
    return np.array([friction(m, obj.material) for m in hand.vc_materials()])


def virtual_contacts(hand, obj: GraspObject, T_hand: np.ndarray, dofs: np.ndarray,
                     q: np.ndarray | None = None) -> VirtualContactGeometry:
    """Geometry of all virtual contacts for the hand at ``T_hand`` with ``dofs``."""
    q = hand.joint_values(dofs) if q is None else q
    poses = hand_link_poses(hand, T_hand, q)
    nc = len(hand.vc_link)
    d, c = np.empty(nc), np.empty(nc)
    p, n = np.empty((nc, 3)), np.empty((nc, 3))
    vc_geometry(poses, hand.arrays.contacts, obj.distance_grid.arrays, d, c, p, n)
    return VirtualContactGeometry(d, c, p, n, hand_mu(hand, obj))


@nb.njit(cache=True, nogil=True)
def near_clusters(poses, samples, grid, tol, slope, near):
    """``near[c]``: whether sample cluster ``c`` (of ``samples``, moved by their link frames
    ``poses``; object frame) may hold a sample within ``tol`` (m) of the object's ``grid``:
    0 no, 1 yes and the cluster lies inside the lattice, 2 yes and it reaches the lattice's
    border. A cluster whose centre lies inside the lattice more than ``tol + slope * radius``
    from the surface (``slope``: :attr:`DistanceGrid.slope_bound`) holds none."""
    _, link_cl, _, cl_center, cl_radius, _, _ = samples
    lo, pitch, vals, grad = grid
    nx, ny, nz = vals.shape
    hi0, hi1, hi2 = lo[0] + (nx - 1) * pitch, lo[1] + (ny - 1) * pitch, lo[2] + (nz - 1) * pitch
    for li in range(poses.shape[0]):
        T = poses[li]
        for c in range(link_cl[li], link_cl[li + 1]):
            x, y, z = transform_point(T, cl_center[c])
            rc = cl_radius[c] + 1e-9
            near[c] = 2
            if (lo[0] + rc <= x <= hi0 - rc and lo[1] + rc <= y <= hi1 - rc
                    and lo[2] + rc <= z <= hi2 - rc):
                dc = grid_distance_gradient(x, y, z, lo, pitch, vals, grad)[0]
                near[c] = 0 if dc - slope * rc > tol + 1e-9 else 1


@nb.njit(cache=True, nogil=True)
def sample_distances(samples, near, points, grid, bmin, tol, out_d, out_g):
    """Distance ``out_d (n,)`` (m) and unit outward gradient ``out_g (n, 3)`` of the object's
    ``grid`` at the link samples ``points (n, 3)`` (object frame) of the clusters flagged
    ``near`` (:func:`near_clusters`) that may lie within ``tol`` (m). The other samples get
    ``out_d = inf``; those of clusters not near are not read, and inside the lattice a
    sample whose value-only interpolation exceeds ``tol`` by 1e-9 m (far beyond the two
    interpolations' rounding difference) gets no gradient query; neither does one whose
    block minimum (``bmin``, :attr:`DistanceGrid.block_min`) already does."""
    _, _, cl_start, _, _, _, _ = samples
    lo, pitch, vals, grad = grid
    shape = vals.shape
    for c in range(near.shape[0]):
        if near[c] == 0:
            for i in range(cl_start[c], cl_start[c + 1]):
                out_d[i] = np.inf
            continue
        for i in range(cl_start[c], cl_start[c + 1]):
            x, y, z = points[i, 0], points[i, 1], points[i, 2]
            if near[c] == 1 and (grid_lower_bound(x, y, z, lo, pitch, shape, bmin) > tol + 1e-9
                                 or grid_distance(x, y, z, lo, pitch, vals) > tol + 1e-9):
                out_d[i] = np.inf
                continue
            d, gx, gy, gz = grid_distance_gradient(x, y, z, lo, pitch, vals, grad)
            out_d[i] = d
            out_g[i, 0] = gx
            out_g[i, 1] = gy
            out_g[i, 2] = gz


@nb.njit(cache=True, nogil=True)
def spread_contacts(points, dist, start, tol, kmax, spacing, out):
    """Per link (samples ``start[l]:start[l + 1]``) whose samples come within ``tol`` (m):
    the deepest sample, then up to ``kmax - 1`` more, each the touching sample farthest from
    those chosen, while that is at least ``spacing`` (m) away. Writes sample indices into
    ``out`` and returns how many, in link order."""
    n = 0
    for li in range(start.shape[0] - 1):
        s, e = start[li], start[li + 1]
        first = n
        best = -1
        for i in range(s, e):
            if dist[i] < tol and (best < 0 or dist[i] < dist[best]):
                best = i
        if best < 0:
            continue
        out[n] = best
        n += 1
        while n - first < kmax:
            far, far_d = -1, -1.0
            for i in range(s, e):
                if not dist[i] < tol:
                    continue
                dd = np.inf
                for j in range(first, n):
                    k = out[j]
                    dx = points[i, 0] - points[k, 0]
                    dy = points[i, 1] - points[k, 1]
                    dz = points[i, 2] - points[k, 2]
                    dd = min(dd, np.sqrt(dx * dx + dy * dy + dz * dz))
                if dd > far_d:
                    far, far_d = i, dd
            if far_d < spacing:
                break
            out[n] = far
            n += 1
    return n


def real_contacts(hand, world: CollisionWorld, poses: np.ndarray,
                  contact_tol: float = CONTACT_TOL, kmax: int = 4) -> list[Contact]:
    """Contacts of the hand at link frames ``poses (nl, 4, 4)``: per link whose samples come
    within ``contact_tol`` (m) of the object, up to ``kmax`` spread-out points of its patch
    (farthest-point selection starting at the deepest sample, points 4 mm apart or more)."""
    obj = world.obj
    start = hand.arrays.points_start
    samples = hand.arrays.samples
    grid = obj.distance_grid
    poses = np.ascontiguousarray(poses, dtype=float)
    near = np.empty(len(samples.cluster_radius), dtype=np.int8)
    near_clusters(poses, samples, grid.arrays, float(contact_tol), grid.slope_bound, near)
    n = int(start[-1])
    P = np.empty((n, 3))
    lc = samples.link_clusters
    for li, lk in enumerate(hand.links):
        # only links with a cluster near the object are read (each link in one product)
        if start[li + 1] > start[li] and near[lc[li]:lc[li + 1]].any():
            P[start[li]:start[li + 1]] = lk.points @ poses[li, :3, :3].T + poses[li, :3, 3]
    dist, grad = np.empty(n), np.empty((n, 3))
    sample_distances(samples, near, P, grid.arrays, grid.block_min, float(contact_tol), dist,
                     grad)
    idx = np.empty(len(hand.links) * max(int(kmax), 1), dtype=np.int64)
    m = spread_contacts(P, dist, start, float(contact_tol), int(kmax), 0.004, idx)
    idx = idx[:m]
    links = np.searchsorted(start, idx, side="right") - 1
    n_out = grad[idx]
    points = P[idx] - dist[idx][:, None] * n_out
    mu = {}
    out: list[Contact] = []
    for k, li in enumerate(links.tolist()):
        lk = hand.links[li]
        if li not in mu:
            mu[li] = friction(lk.material, obj.material)
        out.append(Contact(point=points[k], normal=-n_out[k], link=lk.name, mu=mu[li]))
    return out
