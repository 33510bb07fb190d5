"""Named ready poses of the bundled robots: inside the limits and collision-free, alone and
in every bundled scene (table, obstacles and the target object by its bounding box)."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from reachgrasp.errors import ModelError
from reachgrasp.geometry.shapes import Mesh
from reachgrasp.grasping.objects import load_object
from reachgrasp.robots.collision import CollisionModel
from reachgrasp.robots.registry import BUNDLED, Robot, load_robot
from reachgrasp.workspace.scene import bundled_scenes, load_scene


@pytest.mark.parametrize("name", list(BUNDLED))
def test_ready_pose_is_collision_free_in_every_bundled_scene(name):
    robot = load_robot(name)
    q = robot.ready_configuration()
    assert q.shape == (robot.model.dof,) and robot.model.within_limits(q)
    assert set(robot.spec.ready) == set(robot.model.joint_names)
    assert not robot.collision.in_collision(q)
    objects, shapes = {}, []
    scenes = [load_scene(s) for s in bundled_scenes() if s.startswith(name + "/")]
    assert scenes
    for sc in scenes:  # all scenes' shapes in one model, each named after its scene
        if sc.object_spec not in objects:
            objects[sc.object_spec] = load_object(sc.object_spec, pitch=0.02)  # mesh only
        obj = Mesh.from_trimesh(objects[sc.object_spec].mesh, pose=sc.object_pose)
        for i, shp in enumerate(sc.world_shapes() + [obj]):
            shapes.append(replace(shp, name=f"{sc.name}:{i}"))
    # the robot against those shapes only (its self pairs are checked above)
    col = CollisionModel(robot.model, shapes, margin=robot.margin, disable_default=False)
    col = col.against_fixtures([s.name for s in shapes])
    assert not col.in_collision(q)


def test_ready_pose_defaults_and_errors(fetch):
    bare = Robot(fetch.model, [], None)
    np.testing.assert_array_equal(bare.ready_configuration(),
                                  np.clip(0.0, fetch.model.lower, fetch.model.upper))
    short = load_robot("fetch", tip="shoulder_lift_link")  # a shorter chain: its joints only
    np.testing.assert_array_equal(short.ready_configuration(),
                                  [fetch.spec.ready[n] for n in short.model.joint_names])
    far = Robot(fetch.model, [], replace(fetch.spec, ready={"torso_lift_joint": 2.0}))
    with pytest.raises(ModelError, match="outside the joint limits"):
        far.ready_configuration()
