"""A room for base-placement tests: a table in a nook, free on one side only."""

from __future__ import annotations

import numpy as np

TABLE = (2.0, 1.0)  # table centre (world, m)


def _turn(yaw: float, xy) -> list[float]:
    """``xy`` turned by ``yaw`` about the table centre."""
    c, s = np.cos(yaw), np.sin(yaw)
    dx, dy = xy[0] - TABLE[0], xy[1] - TABLE[1]
    return [float(TABLE[0] + c * dx - s * dy), float(TABLE[1] + s * dx + c * dy)]


def _box(name, size, xy, z, yaw):
    return {"type": "box", "name": name, "size": size, "xyz": [*_turn(yaw, xy), z],
            "rpy": [0, 0, float(yaw)]}


def nook(reach, yaw: float = 0.0, region=None) -> dict:
    """A table in a nook: walls close on three sides (closer than the base's footprint),
    only the side facing -x (turned by ``yaw`` about the table centre) free."""
    tx, ty = TABLE
    walls = [_box("wall_back", [0.1, 1.3, 1.2], (tx + 0.40, ty), 0.6, yaw),
             _box("wall_left", [0.9, 0.1, 1.2], (tx + 0.05, ty + 0.55), 0.6, yaw),
             _box("wall_right", [0.9, 0.1, 1.2], (tx + 0.05, ty - 0.55), 0.6, yaw)]
    return {"name": "test/nook", "robot": "fetch", "reachability": str(reach),
            "frame": "world",
            "base": {"region": region or {"x": [0.6, 3.4], "y": [-0.4, 2.4]}, "yaw": "free"},
            "object": {"spec": "cylinder:0.0375:0.25", "xyz": [*_turn(yaw, (tx - 0.12, ty)),
                                                                0.6]},
            "table": _box("table", [0.5, 0.9, 0.6], (tx, ty), 0.3, yaw),
            "obstacles": walls}
