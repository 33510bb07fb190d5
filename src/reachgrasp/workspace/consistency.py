"""A scene's shapes against the robot's links that never move.

The links rigidly fixed to the base (chain frame 0: the Fetch's base and wheels, a UR's
base) are where they are in every configuration, so a table, fixture or obstacle that
overlaps one makes every configuration collide, or (where the pair is not checked) hides a
real collision. :func:`check_base_clear` refuses such a scene with one line naming both.
Overlap is measured both ways on surface samples (``spacing`` m apart) of each shape: the
depth of one's points inside the other's signed distance (base frame, metres).
"""

from __future__ import annotations

import dataclasses

import numpy as np

from reachgrasp.errors import InputError
from reachgrasp.geometry.shapes import Mesh, Shape
from reachgrasp.grasping.sampling import surface_points
from reachgrasp.robots.registry import Robot

__all__ = ["check_base_clear", "base_overlap", "BASE_TOLERANCE"]

#: How deep (m) a scene shape may reach into a base-fixed link (resting contact, rounding).
BASE_TOLERANCE = 0.005


def _points(s: Shape, spacing: float) -> np.ndarray:
    """Surface samples of ``s`` in the frame ``s.pose`` is given in."""
    if isinstance(s, Mesh):
        V = np.asarray(s.mesh.vertices, float)
        return V @ s.pose[:3, :3].T + s.pose[:3, 3]
    return surface_points(s, spacing)


def _depth(a: Shape, b: Shape, spacing: float) -> float:
    """How deep (m, >= 0) the surface samples of either shape lie inside the other."""
    lo_a, hi_a = a.bounds()
    lo_b, hi_b = b.bounds()
    if np.any(lo_a > hi_b) or np.any(lo_b > hi_a):
        return 0.0
    d = 0.0
    for p, q in ((a, b), (b, a)):
        P = _points(p, spacing)
        if len(P):
            d = max(d, -float(np.min(q.signed_distance(P))))
    return d


def base_overlap(robot: Robot, shapes: list[Shape], spacing: float = 0.01
                 ) -> list[tuple[str, str, float]]:
    """(shape name, link, depth m) for every scene shape overlapping a base-fixed link of
    ``robot`` by more than :data:`BASE_TOLERANCE`."""
    out = []
    for g in robot.model.link_geometry:
        if g.frame != 0:
            continue
        for shp in g.shapes:
            placed = dataclasses.replace(shp, pose=g.offset @ shp.pose)
            for s in shapes:
                d = _depth(placed, s, spacing)
                if d > BASE_TOLERANCE:
                    out.append((s.name, g.link, d))
    return out


def check_base_clear(robot: Robot, shapes: list[Shape], scene_name: str,
                     what: dict[str, str] | None = None) -> None:
    """Refuse (one-line :class:`InputError`) a scene whose ``shapes`` (table, obstacles;
    base frame) overlap a base-fixed link; ``what`` names each shape for the message (for
    example ``{"table": "the table"}``)."""
    hits = base_overlap(robot, shapes)
    if not hits:
        return
    name, link, d = max(hits, key=lambda h: h[2])
    label = (what or {}).get(name, f"obstacle '{name}'")
    raise InputError(f"scene '{scene_name}': {label} overlaps the robot's {link} (fixed to "
                     f"the base) by {1000 * d:.0f} mm; move it clear of the robot")
