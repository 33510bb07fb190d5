"""Hand links that rest on an obstacle at a grasp.

Autograsp stops a closing link at whatever it touches first, the object or an obstacle (a
table, a wall, a box next to the object). A finger stopped by an obstacle holds nothing,
yet the contacts left on the object can still be in force closure in the quality model, and
in physics such a grasp pushes the object away from the blocked finger. Here a link is
*obstructed* when it moves with the hand's DOFs and one of its collision samples lies
within ``tol`` (m) of an obstacle at the final posture. Obstacles are measured as the
legality test sees them (the packed primitives of :class:`~reachgrasp.grasping.world.
CollisionWorld`: a mesh obstacle by its oriented bounding box), in one compiled pass that
skips an obstacle when the link's bounding sphere is farther than ``tol`` from it.

Object frame, metres and radians, as :mod:`reachgrasp.grasping.world`.
"""

from __future__ import annotations

import numba as nb
import numpy as np

from reachgrasp.geometry.kernels import posed_sdf
from reachgrasp.geometry.rigid import transform_point
from reachgrasp.grasping.contacts import CONTACT_TOL
from reachgrasp.grasping.world import CollisionWorld, hand_link_poses

__all__ = ["moving_links", "obstructed_links"]


def moving_links(hand) -> np.ndarray:
    """``(n_links,)`` bool: links whose pose relative to the root changes with the DOFs."""
    lo = hand_link_poses(hand, np.eye(4), hand.joint_values(hand.dof_limits[:, 0]))
    hi = hand_link_poses(hand, np.eye(4), hand.joint_values(hand.dof_limits[:, 1]))
    return np.abs(lo - hi).reshape(len(hand.links), -1).max(axis=1) > 1e-9


def obstructed_links(hand, world: CollisionWorld, T_hand: np.ndarray, q: np.ndarray,
                     tol: float = CONTACT_TOL, moving: np.ndarray | None = None
                     ) -> tuple[str, ...]:
    """Names of the moving links within ``tol`` (m) of an obstacle of ``world`` with the
    hand root at ``T_hand`` (4x4, object frame) and joint values ``q``; ``moving``: the
    :func:`moving_links` mask, if already known."""
    if not world.obstacles:
        return ()
    mask = moving_links(hand) if moving is None else moving
    poses = hand_link_poses(hand, T_hand, q)
    near = np.zeros(len(hand.links), dtype=np.bool_)
    _near_obstacles(poses, np.ascontiguousarray(mask, dtype=np.bool_), hand.arrays.samples,
                    hand.arrays.points_start, world.arrays.obstacles, float(tol), near)
    return tuple(lk.name for lk, n in zip(hand.links, near, strict=True) if n)


@nb.njit(cache=True, nogil=True)
def _near_obstacles(poses, mask, samples, start, obstacles, tol, out):
    """``out[l]`` = True when link ``l`` (``mask[l]`` set) has a sample within ``tol`` (m) of
    a packed obstacle; an obstacle farther than ``tol`` from the link's bounding sphere is
    skipped (the primitives' distances are exact, so the skip changes no answer)."""
    pts = samples.points
    kind, inv, prm = obstacles
    for li in range(poses.shape[0]):
        if not mask[li] or start[li + 1] == start[li]:
            continue
        T = poses[li]
        cx, cy, cz = transform_point(T, samples.sphere_center[li])
        r = samples.sphere_radius[li]
        for k in range(kind.shape[0]):
            if posed_sdf(kind[k], inv[k], prm[k], cx, cy, cz) - r >= tol:
                continue
            for i in range(start[li], start[li + 1]):
                x, y, z = transform_point(T, pts[i])
                if posed_sdf(kind[k], inv[k], prm[k], x, y, z) < tol:
                    out[li] = True
                    break
            if out[li]:
                break
