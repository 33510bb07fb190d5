"""Hand-object geometry: forward kinematics, legality, virtual contacts and autograsp.

Everything here is in the OBJECT frame (metres): the hand pose ``T_hand`` is the root link's
frame in the object frame; obstacles (table, boxes, ...) are given in the object frame too.
Legality: a hand state is illegal when any collision sample point of any link is deeper than
``collision_tol`` inside the object or an obstacle. Primitive obstacles are exact (numba
signed distance); mesh obstacles are replaced by their oriented bounding box.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass, field

import numba as nb
import numpy as np

from reachgrasp.grasping.objects import GraspObject, friction
from reachgrasp.grasping.sdf import sdf_dist, sdf_point
from reachgrasp.grasping.search_state import coupled_joints
from reachgrasp.robots.geometry import Box, Capsule, Cylinder, Mesh, Shape, Sphere
from reachgrasp.robots.kinematics import _mul as compose
from reachgrasp.robots.kinematics import _mul_joint as mul_joint
from reachgrasp.transforms import invert

__all__ = ["CollisionWorld", "Contact", "VirtualContactGeometry", "AutograspResult",
           "virtual_contacts", "is_legal", "autograsp", "link_min_distance", "table_plane",
           "hand_mu"]

COLLISION_TOL = 0.0005   # m of penetration tolerated (grid interpolation noise)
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
class CollisionWorld:
    """The object plus obstacles (shapes posed in the object frame) for legality checks."""

    obj: GraspObject
    obstacles: list[Shape] = field(default_factory=list)
    collision_tol: float = COLLISION_TOL

    def __post_init__(self):
        self.prims = _pack_obstacles(self.obstacles)

    @property
    def grid_args(self):
        g = self.obj.sdf
        return g.lo, g.pitch, g.values, g.grad


def table_plane(obj: GraspObject, height: float | None = None, size: float = 2.0) -> Box:
    """A table top (thick box) whose upper face is at ``height`` (default: object's lowest z)."""
    z = float(obj.mesh.bounds[0, 2]) if height is None else float(height)
    T = np.eye(4)
    T[:3, 3] = [obj.center_of_mass[0], obj.center_of_mass[1], z - 0.05]
    return Box(pose=T, name="table", size=np.array([size, size, 0.1]))


def _pack_obstacles(shapes: list[Shape]):
    """Obstacles as (type (m,), inverse poses (m,4,4), params (m,3)) for the numba kernels.

    type 1 box (half sizes), 2 sphere (r), 3 cylinder (r, half length), 4 capsule (r, half l).
    """
    types, invs, params = [], [], []
    for s in shapes:
        if isinstance(s, Box):
            types.append(1)
            params.append(0.5 * np.asarray(s.size, float))
            invs.append(invert(s.pose))
        elif isinstance(s, Sphere):
            types.append(2)
            params.append([s.radius, 0, 0])
            invs.append(invert(s.pose))
        elif isinstance(s, Capsule):
            types.append(4)
            params.append([s.radius, 0.5 * s.length, 0])
            invs.append(invert(s.pose))
        elif isinstance(s, Cylinder):
            types.append(3)
            params.append([s.radius, 0.5 * s.length, 0])
            invs.append(invert(s.pose))
        elif isinstance(s, Mesh):
            warnings.warn(f"mesh obstacle '{s.name}' approximated by its bounding box",
                          stacklevel=3)
            lo, hi = s.mesh.bounds
            T = s.pose.copy()
            T[:3, 3] = T[:3, :3] @ (0.5 * (lo + hi)) + T[:3, 3]
            types.append(1)
            params.append(0.5 * (hi - lo))
            invs.append(invert(T))
        else:  # pragma: no cover
            raise TypeError(f"unsupported obstacle {type(s).__name__}")
    m = len(types)
    return (np.array(types, dtype=np.int64), np.ascontiguousarray(np.array(invs).reshape(m, 4, 4)),
            np.ascontiguousarray(np.array(params, dtype=float).reshape(m, 3)))


# --------------------------------------------------------------------------- numba kernels

@nb.njit(cache=True, fastmath=True, inline="always")
def prim_sdf(kind, inv, prm, x, y, z):
    """Signed distance (m) of a point to one packed primitive obstacle."""
    px = inv[0, 0] * x + inv[0, 1] * y + inv[0, 2] * z + inv[0, 3]
    py = inv[1, 0] * x + inv[1, 1] * y + inv[1, 2] * z + inv[1, 3]
    pz = inv[2, 0] * x + inv[2, 1] * y + inv[2, 2] * z + inv[2, 3]
    if kind == 1:
        qx = abs(px) - prm[0]
        qy = abs(py) - prm[1]
        qz = abs(pz) - prm[2]
        ox = max(qx, 0.0)
        oy = max(qy, 0.0)
        oz = max(qz, 0.0)
        return np.sqrt(ox * ox + oy * oy + oz * oz) + min(max(qx, max(qy, qz)), 0.0)
    if kind == 2:
        return np.sqrt(px * px + py * py + pz * pz) - prm[0]
    if kind == 3:
        dr = np.sqrt(px * px + py * py) - prm[0]
        dz = abs(pz) - prm[1]
        a = max(dr, 0.0)
        b = max(dz, 0.0)
        return np.sqrt(a * a + b * b) + min(max(dr, dz), 0.0)
    zc = min(max(pz, -prm[1]), prm[1])
    dz = pz - zc
    return np.sqrt(px * px + py * py + dz * dz) - prm[0]


@nb.njit(cache=True, fastmath=True)
def fk_links(T_root, q, jtype, jparent, jchild, jorigin, jaxis, out):
    """Link frames ``out (nl, 4, 4)`` from the root pose and joint values (topological joints).

    Allocation-free: each child frame is ``parent @ origin`` multiplied in place by the joint's
    motion (rotation about / translation along ``jaxis``; ``jtype`` 1 revolute, 2 prismatic).
    """
    for a in range(4):
        for b in range(4):
            out[0, a, b] = T_root[a, b]
    for j in range(q.shape[0]):
        C = out[jchild[j]]
        compose(out[jparent[j]], jorigin[j], C)
        if jtype[j] != 0:  # in place: _mul_joint reads each row before writing it
            mul_joint(C, 0 if jtype[j] == 1 else 1, jaxis[j], q[j], C)


@nb.njit(cache=True, fastmath=True, inline="always")
def _tf(T, p, i):
    x = T[0, 0] * p[i, 0] + T[0, 1] * p[i, 1] + T[0, 2] * p[i, 2] + T[0, 3]
    y = T[1, 0] * p[i, 0] + T[1, 1] * p[i, 1] + T[1, 2] * p[i, 2] + T[1, 3]
    z = T[2, 0] * p[i, 0] + T[2, 1] * p[i, 1] + T[2, 2] * p[i, 2] + T[2, 3]
    return x, y, z


@nb.njit(cache=True, fastmath=True, inline="always")
def _obstacle_bound(otype, oinv, oprm, x, y, z, r, cutoff, best):
    """Sphere ``(x, y, z), r`` against the obstacles: ``best`` lowered by the bounds of those
    farther than ``cutoff``, and whether any is nearer (then its points need checking)."""
    near = False
    for k in range(otype.shape[0]):
        dk = prim_sdf(otype[k], oinv[k], oprm[k], x, y, z) - r
        if dk > cutoff:
            if dk < best:
                best = dk
        else:
            near = True
    return best, near


@nb.njit(cache=True, fastmath=True)
def link_min_sdf(poses, pts, link_cl, cl_start, cl_center, cl_radius, bs_center, bs_radius,
                 lo, pitch, vals, grad, otype, oinv, oprm, cutoff, out):
    """Per-link minimum signed distance (m; object and obstacles) of the link samples.

    Exact where it is at most ``cutoff``; beyond it a lower bound may be returned instead:
    links, then sample clusters, whose bounding sphere lies farther than ``cutoff`` (with a
    3 mm slack for the interpolated grid) are not sampled point by point.
    """
    nl = poses.shape[0]
    no = otype.shape[0]
    margin = 0.003
    for li in range(nl):
        if link_cl[li + 1] == link_cl[li]:
            out[li] = 1e9
            continue
        T = poses[li]
        cx, cy, cz = _tf(T, bs_center, li)
        r = bs_radius[li]
        best = 1e9
        d_link_obj = sdf_dist(cx, cy, cz, lo, pitch, vals) - r - margin
        if d_link_obj > cutoff:
            best = d_link_obj
        best, link_obs = _obstacle_bound(otype, oinv, oprm, cx, cy, cz, r, cutoff, best)
        if d_link_obj > cutoff and not link_obs:
            out[li] = best
            continue
        for c in range(link_cl[li], link_cl[li + 1]):
            x, y, z = _tf(T, cl_center, c)
            rc = cl_radius[c]
            c_obj = False
            if d_link_obj <= cutoff:
                dc = sdf_dist(x, y, z, lo, pitch, vals) - rc - margin
                if dc > cutoff:
                    if dc < best:
                        best = dc
                else:
                    c_obj = True
            c_obs = False
            if link_obs:
                best, c_obs = _obstacle_bound(otype, oinv, oprm, x, y, z, rc, cutoff, best)
            if not c_obj and not c_obs:
                continue
            for i in range(cl_start[c], cl_start[c + 1]):
                x, y, z = _tf(T, pts, i)
                if c_obj:
                    d = sdf_point(x, y, z, lo, pitch, vals, grad)[0]
                    if d < best:
                        best = d
                if c_obs:
                    for k in range(no):
                        d = prim_sdf(otype[k], oinv[k], oprm[k], x, y, z)
                        if d < best:
                            best = d
        out[li] = best


@nb.njit(cache=True, inline="always")
def _obstacle_bit(k):
    """Mask bit of obstacle ``k`` (obstacles past the 63rd share the last bit)."""
    return 1 << min(k, 63)


@nb.njit(cache=True, fastmath=True)
def link_collides(poses, li, pts, link_cl, cl_start, cl_center, cl_radius, bs_center, bs_radius,
                  lo, pitch, vals, otype, oinv, oprm, tol):
    """True if a sample of link ``li`` lies more than ``tol`` inside the object or an obstacle.

    Two-level broadphase: the link's bounding sphere, then its sample-cluster spheres.
    """
    if link_cl[li + 1] == link_cl[li]:
        return False
    no = otype.shape[0]
    margin = 0.003  # slack for the approximate grid distance
    T = poses[li]
    cx, cy, cz = _tf(T, bs_center, li)
    r = bs_radius[li]
    near_obj = sdf_dist(cx, cy, cz, lo, pitch, vals) - r < margin
    # obstacles near the link's sphere, then per cluster only those (a table near the hand
    # would otherwise be tested with every other obstacle at every sample); bit k of a mask
    # marks obstacle k, and obstacles past the 63rd are always tested (no allocation here)
    link_obs = 0
    for k in range(no):
        if k >= 63 or prim_sdf(otype[k], oinv[k], oprm[k], cx, cy, cz) - r < 0.0:
            link_obs |= _obstacle_bit(k)
    if not near_obj and link_obs == 0:
        return False
    for c in range(link_cl[li], link_cl[li + 1]):
        x, y, z = _tf(T, cl_center, c)
        rc = cl_radius[c]
        c_obj = False
        if near_obj:
            dc = sdf_dist(x, y, z, lo, pitch, vals)
            if dc + rc + margin < -tol:
                return True  # the whole cluster lies deeper than tol inside the object
            c_obj = dc - rc < margin
        cl_obs = 0
        if link_obs != 0:
            for k in range(no):
                if link_obs & _obstacle_bit(k):
                    dk = prim_sdf(otype[k], oinv[k], oprm[k], x, y, z)
                    if dk + rc < -tol:
                        return True  # the whole cluster lies inside the obstacle
                    if dk - rc < 0.0:
                        cl_obs |= _obstacle_bit(k)
        if not c_obj and cl_obs == 0:
            continue
        for i in range(cl_start[c], cl_start[c + 1]):
            x, y, z = _tf(T, pts, i)
            if c_obj:
                if sdf_dist(x, y, z, lo, pitch, vals) < -tol:
                    return True
            if cl_obs != 0:
                for k in range(no):
                    if (cl_obs & _obstacle_bit(k)
                            and prim_sdf(otype[k], oinv[k], oprm[k], x, y, z) < -tol):
                        return True
    return False


@nb.njit(cache=True, fastmath=True)
def hand_collides(poses, pts, link_cl, cl_start, cl_center, cl_radius, bs_center, bs_radius,
                  lo, pitch, vals, grad, otype, oinv, oprm, tol):
    """True if any link sample lies more than ``tol`` inside the object or an obstacle."""
    for li in range(poses.shape[0]):
        if link_collides(poses, li, pts, link_cl, cl_start, cl_center, cl_radius, bs_center,
                         bs_radius, lo, pitch, vals, otype, oinv, oprm, tol):
            return True
    return False


@nb.njit(cache=True)
def _posture(d, stopped, q, ratio, offset, jdof, jlim, out):
    """Joint values for DOFs ``d`` (couplings, clamped); stopped joints keep ``q``."""
    coupled_joints(d, ratio, offset, jdof, jlim, out)
    for j in range(jdof.shape[0]):
        if stopped[j]:
            out[j] = q[j]


@nb.njit(cache=True)
def _penetrating(T_hand, q, jtype, jparent, jchild, jorigin, jaxis, poses, pts, link_cl,
                 cl_start, cl_center, cl_radius, bs_center, bs_radius, lo, pitch, vals, otype,
                 oinv, oprm, tol, bad):
    """Per-link collision flags ``bad`` at joint values ``q``; returns whether any is set."""
    fk_links(T_hand, q, jtype, jparent, jchild, jorigin, jaxis, poses)
    anyb = False
    for li in range(poses.shape[0]):
        bad[li] = link_collides(poses, li, pts, link_cl, cl_start, cl_center, cl_radius,
                                bs_center, bs_radius, lo, pitch, vals, otype, oinv, oprm, tol)
        anyb |= bad[li]
    return anyb


@nb.njit(cache=True, nogil=True)
def autograsp_kernel(T_hand, d, dlim, closing, dstep, ratio, offset, jdof, jlim, jtype,
                     jparent, jchild, jorigin, jaxis, link_joint, pts, link_cl, cl_start,
                     cl_center, cl_radius, bs_center, bs_radius, lo, pitch, vals, otype, oinv,
                     oprm, tol, q):
    """Close the DOFs ``d`` (in place) along ``closing``; final joint values into ``q``.

    See :func:`autograsp` for the rule (steps, 9 bisections, breakaway per link chain)."""
    nj = jdof.shape[0]
    nd = d.shape[0]
    nl = bs_radius.shape[0]
    stopped = np.empty(nj, dtype=np.bool_)
    for j in range(nj):
        stopped[j] = not (jdof[j] >= 0 and closing[jdof[j]] != 0)
    coupled_joints(d, ratio, offset, jdof, jlim, q)
    d_new = np.empty(nd)
    dm = np.empty(nd)
    qt = np.empty(nj)
    qm = np.empty(nj)
    poses = np.empty((nl, 4, 4))
    bad = np.empty(nl, dtype=np.bool_)
    live = np.empty(nd, dtype=np.bool_)
    for _ in range(400):
        if stopped.all():
            break
        # a DOF keeps advancing while any joint it drives still moves
        live[:] = False
        for j in range(nj):
            if jdof[j] >= 0 and not stopped[j]:
                live[jdof[j]] = True
        for i in range(nd):
            step = closing[i] * dstep[i] if live[i] else 0.0
            d_new[i] = min(max(d[i] + step, dlim[i, 0]), dlim[i, 1])
        _posture(d_new, stopped, q, ratio, offset, jdof, jlim, qt)
        same = True
        for j in range(nj):  # np.allclose(qt, q, atol=1e-12)
            if abs(qt[j] - q[j]) > 1e-12 + 1e-5 * abs(q[j]):
                same = False
        if same:
            break
        args = (jtype, jparent, jchild, jorigin, jaxis, poses, pts, link_cl, cl_start,
                cl_center, cl_radius, bs_center, bs_radius, lo, pitch, vals, otype, oinv, oprm,
                tol, bad)
        if not _penetrating(T_hand, qt, *args):
            q[:] = qt
            d[:] = d_new
            continue
        # bisect the fraction of this step that stays collision-free
        lo_t, hi_t = 0.0, 1.0
        for _ in range(9):
            mid = 0.5 * (lo_t + hi_t)
            for i in range(nd):
                dm[i] = d[i] + mid * (d_new[i] - d[i])
            _posture(dm, stopped, q, ratio, offset, jdof, jlim, qm)
            if _penetrating(T_hand, qm, *args):
                hi_t = mid
            else:
                lo_t = mid
        for i in range(nd):
            dm[i] = d[i] + hi_t * (d_new[i] - d[i])
            d[i] = d[i] + lo_t * (d_new[i] - d[i])
        _posture(d, stopped, q, ratio, offset, jdof, jlim, qm)
        q[:] = qm
        _posture(dm, stopped, q, ratio, offset, jdof, jlim, qm)
        if _penetrating(T_hand, qm, *args):
            for li in range(nl):
                if bad[li]:
                    link = li
                    while link != 0:  # stop the joints from the root to this link
                        j = link_joint[link]
                        stopped[j] = True
                        link = jparent[j]
        else:  # numerical corner case: avoid stalling
            q[:] = qt
            d[:] = d_new


@nb.njit(cache=True, fastmath=True)
def vc_geometry(poses, vc_link, vc_point, vc_normal, lo, pitch, vals, grad,
                out_d, out_cos, out_p, out_n):
    """Virtual contacts in the object frame: distance (m, >= 0) to the surface, cosine between
    the contact normal and the direction to the closest surface point, position, normal."""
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
        d, gx, gy, gz = sdf_point(x, y, z, lo, pitch, vals, grad)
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


# --------------------------------------------------------------------------- Python API

@dataclass
class VirtualContactGeometry:
    """Virtual contacts of one state in the object frame: ``distance`` (m), ``cos`` (normal vs.
    direction to the closest surface point), ``points`` and unit ``normals`` (nc, 3), ``mu``."""

    distance: np.ndarray
    cos: np.ndarray
    points: np.ndarray
    normals: np.ndarray
    mu: np.ndarray


def _poses(hand, T_hand, q):
    A = hand.arrays
    out = np.empty((len(hand.links), 4, 4))
    fk_links(np.ascontiguousarray(T_hand, dtype=float), np.ascontiguousarray(q, dtype=float),
             A["jtype"], A["jparent"], A["jchild"], A["jorigin"], A["jaxis"], out)
    return out


def hand_mu(hand, obj: GraspObject) -> np.ndarray:
    """Friction of each virtual contact's link material against the object material."""
    return np.array([friction(m, obj.material) for m in hand.vc_materials()])


def virtual_contacts(hand, obj: GraspObject, T_hand: np.ndarray, dofs: np.ndarray,
                     q: np.ndarray | None = None) -> VirtualContactGeometry:
    """Geometry of all virtual contacts for the hand at ``T_hand`` with ``dofs``."""
    q = hand.joint_values(dofs) if q is None else q
    poses = _poses(hand, T_hand, q)
    nc = len(hand.vc_link)
    d, c = np.empty(nc), np.empty(nc)
    p, n = np.empty((nc, 3)), np.empty((nc, 3))
    A = hand.arrays
    g = obj.sdf
    vc_geometry(poses, A["vc_link"], A["vc_point"], A["vc_normal"], g.lo, g.pitch, g.values,
                g.grad, d, c, p, n)
    return VirtualContactGeometry(d, c, p, n, hand_mu(hand, obj))


def link_min_distance(hand, world: CollisionWorld, poses: np.ndarray,
                      cutoff: float = 0.01) -> np.ndarray:
    """Per-link minimum signed distance (m) to object/obstacles (lower bound beyond cutoff)."""
    A = hand.arrays
    out = np.empty(len(hand.links))
    link_min_sdf(poses, A["pts"], A["link_cl"], A["cl_start"], A["cl_center"], A["cl_radius"],
                 A["bs_center"], A["bs_radius"], *world.grid_args, *world.prims, cutoff, out)
    return out


def is_legal(hand, world: CollisionWorld, T_hand: np.ndarray, q: np.ndarray) -> bool:
    """True if the hand at ``T_hand`` with joint values ``q`` collides with nothing."""
    A = hand.arrays
    poses = _poses(hand, T_hand, q)
    return not hand_collides(poses, A["pts"], A["link_cl"], A["cl_start"], A["cl_center"],
                             A["cl_radius"], A["bs_center"], A["bs_radius"], *world.grid_args,
                             *world.prims, world.collision_tol)


def approach_to_contact(hand, world: CollisionWorld, T_hand: np.ndarray, q: np.ndarray,
                        step: float = 0.004, max_distance: float = 0.04) -> tuple[np.ndarray,
                                                                                   float]:
    """Move the hand (joint values ``q`` held) along its approach direction in steps of
    ``step`` (m) while it stays collision-free, up to ``max_distance`` (m).

    Returns the last collision-free pose (4x4, the frame of ``T_hand``) and the distance
    moved (m; 0.0 and ``T_hand`` itself when the first step already collides).
    """
    T0 = np.asarray(T_hand, dtype=float)
    d = T0[:3, :3] @ hand.approach[:3, 2]
    best, moved = T0.copy(), 0.0
    for k in range(1, int(round(max_distance / step)) + 1):
        T = T0.copy()
        T[:3, 3] += d * (k * step)
        if not is_legal(hand, world, T, q):
            break
        best, moved = T, k * step
    return best, moved


@dataclass
class AutograspResult:
    """Hand closed until each link touched: DOF and joint values, and the real contacts."""

    dofs: np.ndarray
    joints: np.ndarray
    contacts: list[Contact]


def autograsp(hand, world: CollisionWorld, T_hand: np.ndarray, dofs: np.ndarray,
              step: float | None = None, contact_tol: float = CONTACT_TOL,
              max_points_per_link: int = 4) -> AutograspResult:
    """Close the DOFs along their ``closing`` directions until every moving link touches.

    Each DOF advances in steps; when a link would penetrate, the step is bisected and the
    still-moving joints on the chain to that link stop (breakaway: a blocked proximal link
    stops only its own joint, so the distal joint keeps closing). Contacts are reported per
    touching link as up to ``max_points_per_link`` spread-out points of its contact patch.
    """
    A = hand.arrays
    d = np.clip(np.asarray(dofs, dtype=float).copy(), hand.dof_limits[:, 0], hand.dof_limits[:, 1])
    span = hand.dof_limits[:, 1] - hand.dof_limits[:, 0]
    dstep = span / 25.0 if step is None else np.full(hand.n_dofs, float(step))
    q = np.empty(len(hand.joints))
    T_hand = np.ascontiguousarray(T_hand, dtype=float)
    g_lo, g_pitch, g_vals, _ = world.grid_args
    autograsp_kernel(T_hand, d, hand.dof_limits, np.asarray(hand.dof_closing, float),
                     np.asarray(dstep, float), A["ratio"], A["offset"], A["jdof"], A["jlim"],
                     A["jtype"], A["jparent"], A["jchild"], A["jorigin"], A["jaxis"],
                     A["link_joint"], A["pts"], A["link_cl"], A["cl_start"], A["cl_center"],
                     A["cl_radius"], A["bs_center"], A["bs_radius"], g_lo, g_pitch, g_vals,
                     *world.prims, world.collision_tol, q)
    contacts = _contacts(hand, world, _poses(hand, T_hand, q), contact_tol, max_points_per_link)
    return AutograspResult(d, q, contacts)


def _contacts(hand, world, poses, contact_tol, kmax) -> list[Contact]:
    obj = world.obj
    out: list[Contact] = []
    A = hand.arrays
    for li, lk in enumerate(hand.links):
        s, e = A["pts_start"][li], A["pts_start"][li + 1]
        if e == s:
            continue
        P = lk.points @ poses[li, :3, :3].T + poses[li, :3, 3]
        dist, grad = obj.query(P)
        touch = np.flatnonzero(dist < contact_tol)
        if touch.size == 0:
            continue
        mu = friction(lk.material, obj.material)
        # farthest-point selection over the contact patch, starting at the deepest sample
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
