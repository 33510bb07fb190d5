"""Hand links that rest on an obstacle at a grasp.

Autograsp stops a closing link at whatever it touches first, the object or an obstacle (a
table, a wall, a box next to the object). A finger stopped by an obstacle holds nothing,
yet the contacts left on the object can still be in force closure in the quality model, and
in physics such a grasp pushes the object away from the blocked finger. Here a link is
*obstructed* when it moves with the hand's DOFs and one of its collision samples lies
within ``tol`` (m) of an obstacle at the final posture. Obstacles are measured as the
legality test sees them (:func:`~reachgrasp.geometry.packing.primitive_distance`: a mesh
obstacle by its oriented bounding box).

Object frame, metres and radians, as :mod:`reachgrasp.grasping.world`.
"""

from __future__ import annotations

import numpy as np

from reachgrasp.geometry.packing import primitive_distance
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
    out = []
    for lk, T, m in zip(hand.links, poses, mask, strict=True):
        if not m or not len(lk.points):
            continue
        P = lk.points @ T[:3, :3].T + T[:3, 3]
        if min(float(np.min(primitive_distance(s, P))) for s in world.obstacles) < tol:
            out.append(lk.name)
    return tuple(out)
