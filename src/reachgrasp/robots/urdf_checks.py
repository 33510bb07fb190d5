"""Checks of a parsed URDF (a :class:`~reachgrasp.robots.urdf.UrdfRobot`) before a
:class:`RobotModel` is built from it.

URDF describes a tree: unique link and joint names, one parent joint per link, no cycles,
joints of the six URDF types with finite origins and, where they move, a non-zero finite
axis; a mimic joint follows a real, non-mimic joint. Collision primitives have positive
finite sizes. Every failure is a one-line :class:`~reachgrasp.errors.ModelError`.
"""

from __future__ import annotations

import numpy as np

from reachgrasp.errors import ModelError

__all__ = ["check_tree", "check_primitive", "URDF_TYPES", "MOVING_TYPES"]

#: The joint types of the URDF specification; ``floating`` and ``planar`` joints are held
#: at their default pose (they cannot be chain variables).
URDF_TYPES = ("revolute", "continuous", "prismatic", "fixed", "floating", "planar")
MOVING_TYPES = ("revolute", "continuous", "prismatic")


def _finite(v) -> bool:
    try:
        a = np.asarray(v, dtype=float)
    except (TypeError, ValueError):
        return False
    return bool(np.all(np.isfinite(a)))


def check_tree(robot) -> None:
    """Raise :class:`ModelError` unless the links and joints of ``robot`` form a URDF tree."""
    link_names = [lk.name for lk in robot.links]
    dup = {n for n in link_names if link_names.count(n) > 1}
    if dup:
        raise ModelError(f"URDF has two links named '{sorted(dup)[0]}'")
    joint_names = [j.name for j in robot.joints]
    dup = {n for n in joint_names if joint_names.count(n) > 1}
    if dup:
        raise ModelError(f"URDF has two joints named '{sorted(dup)[0]}'")
    joints = {j.name: j for j in robot.joints}
    parent_of: dict[str, str] = {}
    for j in robot.joints:
        if j.type not in URDF_TYPES:
            raise ModelError(f"joint '{j.name}' has unknown type '{j.type}' "
                             f"(URDF: {', '.join(URDF_TYPES)})")
        if j.child in parent_of:
            raise ModelError(f"link '{j.child}' has two parent joints")
        if j.child == j.parent:
            raise ModelError(f"joint '{j.name}' connects link '{j.child}' to itself")
        parent_of[j.child] = j.parent
        if j.origin is not None and not _finite(j.origin):
            raise ModelError(f"joint '{j.name}' has a non-finite origin")
        if j.type in MOVING_TYPES:
            axis = np.asarray(j.axis if j.axis is not None else (1, 0, 0), dtype=float)
            if axis.shape != (3,) or not np.all(np.isfinite(axis)) \
                    or np.linalg.norm(axis) < 1e-9:
                raise ModelError(f"joint '{j.name}' ({j.type}) needs a non-zero finite axis, "
                                 f"got {' '.join(f'{v:g}' for v in np.ravel(axis))}")
        if j.mimic is not None:
            master = joints.get(j.mimic.joint)
            if master is None:
                raise ModelError(f"joint '{j.name}' mimics unknown joint '{j.mimic.joint}'")
            if master is j or master.mimic is not None:
                raise ModelError(f"joint '{j.name}' mimics '{master.name}', which is not an "
                                 "independent joint")
            for key in ("multiplier", "offset"):
                v = getattr(j.mimic, key)
                if v is not None and not _finite(v):
                    raise ModelError(f"joint '{j.name}' has a non-finite mimic {key}")
    for start in parent_of:  # walk up from every link: a cycle returns to a seen link
        seen = {start}
        cur = start
        while cur in parent_of:
            cur = parent_of[cur]
            if cur in seen:
                raise ModelError(f"the URDF joints form a cycle through link '{cur}'")
            seen.add(cur)
    if link_names and all(n in parent_of for n in link_names):
        raise ModelError("the URDF has no root link (every link has a parent joint)")


def check_primitive(link: str, kind: str, sizes) -> None:
    """Raise unless a collision primitive's sizes (m) are positive and finite."""
    a = np.atleast_1d(np.asarray(sizes, dtype=float))
    if not np.all(np.isfinite(a)) or np.any(a <= 0):
        raise ModelError(f"link '{link}': {kind} collision size "
                         f"{' '.join(f'{v:g}' for v in a)} must be positive and finite")
