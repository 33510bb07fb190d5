"""The arm-versus-obstacle test agrees with the collision model's own fixture check."""

from __future__ import annotations

import numpy as np

from reachgrasp.geometry.shapes import Box, Cylinder, Sphere
from reachgrasp.reachability.arm_check import ArmChecker, obstacle_arrays
from reachgrasp.transforms import pose_from_xyz_rpy


def _obstacles():
    return [Box(size=np.array([0.5, 0.8, 0.6]), pose=pose_from_xyz_rpy([0.8, 0.1, 0.3], [0, 0, 0]),
                name="table"),
            Cylinder(radius=0.05, length=0.3,
                     pose=pose_from_xyz_rpy([0.5, -0.3, 0.8], [0.3, 0.2, 0.1]), name="can"),
            Sphere(radius=0.1, pose=pose_from_xyz_rpy([0.3, 0.4, 1.0], [0, 0, 0]), name="ball")]


def test_hits_equal_the_collision_models_fixture_pairs(fetch):
    obstacles = _obstacles()
    last = fetch.model.n_frames - 1
    ignore = {frozenset((g.link, f"fixture:{o.name}")) for g in fetch.model.link_geometry
              if g.frame == last for o in obstacles}
    ref = fetch.collision.with_fixtures(obstacles, ignore=ignore).against_fixtures(
        [o.name for o in obstacles])
    rng = np.random.default_rng(0)
    Q = fetch.model.random_configurations(4000, rng)
    chk = ArmChecker(fetch.collision)
    obs = obstacle_arrays(obstacles)
    got = chk.hits(Q, obs)
    want = ref.in_collision(Q)
    assert 0.05 < want.mean() < 0.95
    np.testing.assert_array_equal(got, want)
    # the float32 cull never drops a configuration that hits
    centres = chk.link_centres(Q)
    cand = chk.candidates(centres, np.arange(len(Q)), obs)
    assert np.all(cand[want]) and cand.mean() < 1.0
    # the voxel-bucketed cull visits fewer rows and finds the same candidates
    for cell in (0.05, 0.1, 0.3):
        grid = chk.centre_grid(centres, cell)
        np.testing.assert_array_equal(chk.grid_candidates(centres, grid, obs), cand)
    # one obstacle at a time: a configuration hits the set iff it hits one of them
    each = np.stack([chk.hits(Q, obstacle_arrays([o])) for o in obstacles])
    np.testing.assert_array_equal(each.any(axis=0), want)
