"""Hand-made grasps of the test scene's cylinder (tests/scene_helpers.py) for the execution
tests, as grasps.json entries."""

from __future__ import annotations

import numpy as np

SCENE = "test/one"


def side_pose(dx: float = 0.0, dz: float = 0.15) -> np.ndarray:
    """Fetch gripper root (``gripper_link``, approach +x, fingers along y) in the cylinder's
    frame (origin at its base, z up): pad centre 1 cm before the axis at height ``dz``, moved
    ``dx`` along the approach."""
    T = np.eye(4)
    T[:3, 3] = [-0.01 + dx, 0.0, dz]
    return T


def grasp_entry(ps, pose_object: np.ndarray, q=None, dofs=0.05) -> dict:
    """A grasps.json entry (world pose from the scene's object pose)."""
    return {"pose_object": pose_object.tolist(),
            "pose_world": (ps.scene.object_pose @ pose_object).tolist(),
            "dofs": [dofs], "pregrasp_dofs": [dofs], "q": q,
            "joint_names": list(ps.robot.model.joint_names)}


def grasps_file(ps, entries: list[dict], **over) -> dict:
    d = {"scene": ps.scene.name, "robot": ps.robot.name, "hand": ps.scene.hand,
         "joint_names": list(ps.robot.model.joint_names), "grasps": entries}
    d.update(over)
    return d
