"""Named ready poses of the bundled robots: inside the limits and collision-free, alone and
in every bundled scene (table, obstacles and the target object by its bounding box)."""

from __future__ import annotations

import numpy as np
import pytest

from reachgrasp.errors import ModelError
from reachgrasp.grasping.objects import load_object
from reachgrasp.grasping.scene import bundled_scenes, load_scene
from reachgrasp.robots.geometry import Mesh
from reachgrasp.robots.registry import BUNDLED, Robot, load_robot


@pytest.mark.parametrize("name", list(BUNDLED))
def test_ready_pose_is_collision_free_in_every_bundled_scene(name):
    robot = load_robot(name)
    q = robot.ready_configuration()
    assert q.shape == (robot.model.dof,) and robot.model.within_limits(q)
    assert set(robot.spec.ready) == set(robot.model.joint_names)
    assert not robot.collision.in_collision(q)
    objects = {}
    scenes = [load_scene(s) for s in bundled_scenes() if s.startswith(name + "/")]
    assert scenes
    for sc in scenes:
        if sc.object_spec not in objects:
            objects[sc.object_spec] = load_object(sc.object_spec)
        obj = Mesh.from_trimesh(objects[sc.object_spec].mesh, pose=sc.object_pose, name="o")
        col = robot.collision.with_fixtures(sc.world_shapes() + [obj])
        assert not col.in_collision(q), (sc.name, col.colliding_pairs(q))


def test_ready_pose_defaults_and_errors(fetch):
    bare = Robot(fetch.model, [], None)
    np.testing.assert_array_equal(bare.ready_configuration(),
                                  np.clip(0.0, fetch.model.lower, fetch.model.upper))
    from dataclasses import replace

    bad = Robot(fetch.model, [], replace(fetch.spec, ready={"head_pan_joint": 0.0}))
    with pytest.raises(ModelError, match="outside the arm chain: head_pan_joint"):
        bad.ready_configuration()
    far = Robot(fetch.model, [], replace(fetch.spec, ready={"torso_lift_joint": 2.0}))
    with pytest.raises(ModelError, match="outside the joint limits"):
        far.ready_configuration()
