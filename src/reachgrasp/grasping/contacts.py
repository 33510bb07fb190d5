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

from reachgrasp.grasping.distance_grid import grid_distance_gradient
from reachgrasp.grasping.objects import GraspObject, friction
from reachgrasp.grasping.world import CollisionWorld, hand_link_poses

__all__ = ["CONTACT_TOL", "Contact", "VirtualContactGeometry", "vc_geometry",
           "virtual_contacts", "hand_mu", "real_contacts"]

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


def real_contacts(hand, world: CollisionWorld, poses: np.ndarray,
                  contact_tol: float = CONTACT_TOL, kmax: int = 4) -> list[Contact]:
    """Contacts of the hand at link frames ``poses (nl, 4, 4)``: per link whose samples come
    within ``contact_tol`` (m) of the object, up to ``kmax`` spread-out points of its patch
    (farthest-point selection starting at the deepest sample)."""
    obj = world.obj
    out: list[Contact] = []
    start = hand.arrays.points_start
    for li, lk in enumerate(hand.links):
        s, e = start[li], start[li + 1]
        if e == s:
            continue
        P = lk.points @ poses[li, :3, :3].T + poses[li, :3, 3]
        dist, grad = obj.query(P)
        touch = np.flatnonzero(dist < contact_tol)
        if touch.size == 0:
            continue
        mu = friction(lk.material, obj.material)
        chosen = [touch[np.argmin(dist[touch])]]
        while len(chosen) < kmax:
            dd = np.min(np.linalg.norm(P[touch][:, None, :] - P[chosen][None, :, :], axis=2),
                        axis=1)
            k = int(np.argmax(dd))
            if dd[k] < 0.004:
                break
            chosen.append(touch[k])
        for i in chosen:
            n_out = grad[i]
            point = P[i] - dist[i] * n_out
            out.append(Contact(point=point, normal=-n_out, link=lk.name, mu=mu))
    return out
