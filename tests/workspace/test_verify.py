"""The truth check by collision-aware IK in the full scene."""

from __future__ import annotations

import numpy as np

from reachgrasp.transforms import pose_from_xyz_rpy
from reachgrasp.workspace.verify import verify


def test_truth_rejects_a_pose_inside_an_obstacle(prepared):
    box = prepared.scene.obstacles[0]
    T = box.pose.copy()
    T[:3, :3] = pose_from_xyz_rpy(np.zeros(3), np.array([0, 0.5, 0]))[:3, :3]
    # the wrist (not the hand) placed inside the obstacle: never reachable
    assert not verify(prepared, T[None]).success[0]


