"""Fixtures of the physics tests: hand-made grasps of an upright cylinder (object frame)."""

from __future__ import annotations

import pytest
from physics_helpers import frame


@pytest.fixture(scope="session")
def side_grasp() -> dict:
    """Fetch gripper, open, pads either side of the cylinder at 15 cm height, approaching
    along +x: the gripper_link origin (pad centre) 1 cm before the axis, so the palm face
    is 4.5 mm from the surface and the object is centred between the pads."""
    return {"pose_object": frame([1, 0, 0], [0, 1, 0], [-0.01, 0.0, 0.15]), "dofs": [0.05]}


@pytest.fixture(scope="session")
def params():
    from reachgrasp.physics.params import load_params

    return load_params()
