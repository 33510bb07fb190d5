"""The hand's world: object and obstacles in the object frame, and the legality test.

Everything here is in the OBJECT frame (metres): the hand pose ``T_hand`` is the root link's
frame in the object frame, obstacles (table, boxes, ...) are posed in the object frame too.
A hand state is illegal when any collision sample of any link lies deeper than
``collision_tol`` inside the object (its distance grid) or an obstacle (the compiled
primitive kernel; a mesh obstacle is its oriented bounding box, see
:mod:`reachgrasp.geometry.packing`).
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass, field
from typing import NamedTuple

import numba as nb
import numpy as np

from reachgrasp.geometry.kernels import posed_sdf
from reachgrasp.geometry.packing import PackedShapes, bounding_spheres, pack_shapes
from reachgrasp.geometry.rigid import compose, compose_joint, transform_point
from reachgrasp.geometry.shapes import Box, Mesh, Shape
from reachgrasp.grasping.distance_grid import GridArrays, grid_distance, grid_lower_bound
from reachgrasp.grasping.objects import GraspObject

__all__ = ["COLLISION_TOL", "WorldArrays", "CollisionWorld", "table_plane", "fk_links",
           "link_collides", "hand_collides", "hand_link_poses", "is_legal"]

COLLISION_TOL = 0.0005   # m of penetration tolerated (grid interpolation noise)


class WorldArrays(NamedTuple):
    """The world for the kernels: the object's distance grid and its
    :attr:`~reachgrasp.grasping.distance_grid.DistanceGrid.block_min`, the packed obstacles,
    their bounding ``spheres (n, 4)``
    (:func:`~reachgrasp.geometry.packing.bounding_spheres`) and the penetration tolerance
    ``tol`` (m)."""

    grid: GridArrays
    block_min: np.ndarray
    obstacles: PackedShapes
    spheres: np.ndarray
    tol: float


@dataclass
class CollisionWorld:
    """The object plus obstacles (shapes posed in the object frame) for legality checks."""

    obj: GraspObject
    obstacles: list[Shape] = field(default_factory=list)
    collision_tol: float = COLLISION_TOL

    def __post_init__(self):
        for s in self.obstacles:
            if isinstance(s, Mesh):
                warnings.warn(f"mesh obstacle '{s.name}' approximated by its oriented "
                              "bounding box", stacklevel=3)
        packed = pack_shapes(self.obstacles)
        g = self.obj.distance_grid
        self.arrays = WorldArrays(g.arrays, g.block_min, packed, bounding_spheres(packed),
                                  float(self.collision_tol))


def table_plane(obj: GraspObject, height: float | None = None, size: float = 2.0) -> Box:
    """A table top (thick box) whose upper face is at ``height`` (default: object's lowest z)."""
    z = float(obj.bounds[0, 2]) if height is None else float(height)
    T = np.eye(4)
    T[:3, 3] = [obj.center_of_mass[0], obj.center_of_mass[1], z - 0.05]
    return Box(pose=T, name="table", size=np.array([size, size, 0.1]))


# --------------------------------------------------------------------------- numba kernels

@nb.njit(cache=True, fastmath=True, nogil=True)
def fk_links(T_root, q, joints, out):
    """Link frames ``out (nl, 4, 4)`` from the root pose and joint values ``q`` (topological
    joints; ``joints`` a :class:`~reachgrasp.grasping.hand_arrays.HandJoints`).

    Allocation-free: each child frame is ``parent @ origin`` multiplied in place by the joint's
    motion (rotation about / translation along the axis; kind 1 revolute, 2 prismatic).
    """
    for a in range(4):
        for b in range(4):
            out[0, a, b] = T_root[a, b]
    for j in range(q.shape[0]):
        C = out[joints.child[j]]
        compose(out[joints.parent[j]], joints.origin[j], C)
        if joints.kind[j] != 0:  # in place: compose_joint reads each row before writing it
            compose_joint(C, 0 if joints.kind[j] == 1 else 1, joints.axis[j], q[j], C)


@nb.njit(cache=True, inline="always")
def _obstacle_bit(k):
    """Mask bit of obstacle ``k`` (obstacles past the 63rd share the last bit)."""
    return 1 << min(k, 63)


@nb.njit(cache=True, fastmath=True)
def link_collides(poses, li, samples, world):
    """True if a sample of link ``li`` lies more than ``world.tol`` inside the object or an
    obstacle (``samples`` a :class:`LinkSamples`, ``world`` a :class:`WorldArrays`).

    Two-level broadphase: the link's bounding sphere, then its sample-cluster spheres; an
    obstacle whose bounding sphere misses the link's is not evaluated at all, and the
    object's block minima (:func:`grid_lower_bound`) rule a sphere or a sample out before
    its distance is interpolated. Each cull only skips what the test after it would pass.
    """
    pts, link_cl, cl_start, cl_center, cl_radius, bs_center, bs_radius = samples
    lo, pitch, vals = world.grid.lo, world.grid.pitch, world.grid.values
    bmin = world.block_min
    shape = vals.shape
    otype, oinv, oprm = world.obstacles
    osph = world.spheres
    tol = world.tol
    if link_cl[li + 1] == link_cl[li]:
        return False
    no = otype.shape[0]
    margin = 0.003  # slack for the approximate grid distance
    T = poses[li]
    cx, cy, cz = transform_point(T, bs_center[li])
    r = bs_radius[li]
    near_obj = (grid_lower_bound(cx, cy, cz, lo, pitch, shape, bmin) - r < margin
                and grid_distance(cx, cy, cz, lo, pitch, vals) - r < margin)
    # obstacles near the link's sphere, then per cluster only those (a table near the hand
    # would otherwise be tested with every other obstacle at every sample); bit k of a mask
    # marks obstacle k, and obstacles past the 63rd are always tested (no allocation here)
    link_obs = 0
    for k in range(no):
        if k >= 63:
            link_obs |= _obstacle_bit(k)
            continue
        dx, dy, dz = cx - osph[k, 0], cy - osph[k, 1], cz - osph[k, 2]
        rr = r + osph[k, 3]
        if dx * dx + dy * dy + dz * dz > rr * rr:
            continue  # disjoint spheres: posed_sdf(centre) - r > 0
        if posed_sdf(otype[k], oinv[k], oprm[k], cx, cy, cz) - r < 0.0:
            link_obs |= _obstacle_bit(k)
    if not near_obj and link_obs == 0:
        return False
    for c in range(link_cl[li], link_cl[li + 1]):
        x, y, z = transform_point(T, cl_center[c])
        rc = cl_radius[c]
        c_obj = False
        if near_obj and grid_lower_bound(x, y, z, lo, pitch, shape, bmin) - rc < margin:
            dc = grid_distance(x, y, z, lo, pitch, vals)
            if dc + rc + margin < -tol:
                return True  # the whole cluster lies deeper than tol inside the object
            c_obj = dc - rc < margin
        cl_obs = 0
        if link_obs != 0:
            for k in range(no):
                if link_obs & _obstacle_bit(k):
                    dk = posed_sdf(otype[k], oinv[k], oprm[k], x, y, z)
                    if dk + rc < -tol:
                        return True  # the whole cluster lies inside the obstacle
                    if dk - rc < 0.0:
                        cl_obs |= _obstacle_bit(k)
        if not c_obj and cl_obs == 0:
            continue
        for i in range(cl_start[c], cl_start[c + 1]):
            x, y, z = transform_point(T, pts[i])
            if c_obj and grid_lower_bound(x, y, z, lo, pitch, shape, bmin) < -tol:
                if grid_distance(x, y, z, lo, pitch, vals) < -tol:
                    return True
            if cl_obs != 0:
                for k in range(no):
                    if (cl_obs & _obstacle_bit(k)
                            and posed_sdf(otype[k], oinv[k], oprm[k], x, y, z) < -tol):
                        return True
    return False


@nb.njit(cache=True, fastmath=True, nogil=True)
def hand_collides(poses, samples, world):
    """True if any link sample lies more than ``world.tol`` inside the object or an
    obstacle."""
    for li in range(poses.shape[0]):
        if link_collides(poses, li, samples, world):
            return True
    return False


# --------------------------------------------------------------------------- Python API

def hand_link_poses(hand, T_hand: np.ndarray, q: np.ndarray) -> np.ndarray:
    """Link frames ``(nl, 4, 4)`` of ``hand`` at root pose ``T_hand`` and joint values ``q``
    (compiled; equal to :meth:`Hand.link_poses`)."""
    out = np.empty((len(hand.links), 4, 4))
    fk_links(np.ascontiguousarray(T_hand, dtype=float), np.ascontiguousarray(q, dtype=float),
             hand.arrays.joints, out)
    return out


def is_legal(hand, world: CollisionWorld, T_hand: np.ndarray, q: np.ndarray) -> bool:
    """True if the hand at ``T_hand`` with joint values ``q`` collides with nothing."""
    poses = hand_link_poses(hand, T_hand, q)
    return not hand_collides(poses, hand.arrays.samples, world.arrays)
