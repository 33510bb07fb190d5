"""Shared pieces of the physics tests: an upright cylinder and a pose builder (object frame)."""

from __future__ import annotations

import numpy as np

CYLINDER = "cylinder:0.0375:0.25"  # r 37.5 mm, 250 mm tall, stands on z = 0


def frame(x_axis, y_axis, xyz) -> np.ndarray:
    """4x4 pose with the given x and y axes (z = x cross y) and origin."""
    T = np.eye(4)
    T[:3, 0], T[:3, 1] = x_axis, y_axis
    T[:3, 2] = np.cross(x_axis, y_axis)
    T[:3, 3] = xyz
    return T
