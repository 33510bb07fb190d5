"""The hand's legality test against the object and obstacles (object frame)."""

import numpy as np
import pytest

from reachgrasp.geometry.kernels import posed_sdf
from reachgrasp.geometry.shapes import Box, Capsule, Cylinder, Mesh, Sphere
from reachgrasp.grasping.distance_grid import DistanceGrid, grid_distance
from reachgrasp.grasping.hands import load_hand
from reachgrasp.grasping.objects import load_object
from reachgrasp.grasping.world import (
    CollisionWorld,
    hand_link_poses,
    is_legal,
    link_collides,
    table_plane,
)
from reachgrasp.transforms import pose_from_xyz_rpy


@pytest.fixture(scope="module")
def fetch():
    return load_hand("fetch_gripper")


@pytest.fixture(scope="module")
def barrett():
    return load_hand("barrett")


@pytest.fixture(scope="module")
def box():
    return load_object("box:0.06:0.05:0.12")


def fetch_pose_over_box():
    """Gripper approach (+x) pointing down (-z), fingers along object y; tests set the height."""
    T = np.eye(4)
    T[:3, :3] = np.column_stack([[0, 0, -1], [0, 1, 0], [1, 0, 0]])
    return T


def test_legality_object_table_and_obstacles(fetch, box):
    world = CollisionWorld(box)
    q_open = fetch.joint_values(np.array([0.05]))
    T = fetch_pose_over_box()
    T[2, 3] = 0.5
    assert is_legal(fetch, world, T, q_open)
    T[2, 3] = 0.10  # pads straddle the 5 cm wide box: legal while open
    assert is_legal(fetch, world, T, q_open)
    assert not is_legal(fetch, world, T, fetch.joint_values(np.array([0.0])))  # closed: inside
    T[2, 3] = 0.05  # palm pushed into the top of the box
    assert not is_legal(fetch, world, T, q_open)
    T2 = T.copy()
    T2[2, 3] = 0.5
    blocked = CollisionWorld(box, [Sphere(pose=T2, radius=0.06)])
    assert not is_legal(fetch, blocked, T2, q_open)
    below = T.copy()
    below[:3, 3] = [0.3, 0, 0.02]  # beside the box but through the table
    assert is_legal(fetch, world, below, q_open)
    assert not is_legal(fetch, CollisionWorld(box, [table_plane(box)]), below, q_open)


def link_collision_cases(hand, world, values, seed, n=40):
    """``link_collides`` on ``n`` random hand states (object grid ``values``): yields the
    answer and the link's samples in the object frame, per link."""
    g = world.obj.distance_grid
    fake = DistanceGrid(g.lo, g.pitch, values, g.grad)
    arrays = world.arrays._replace(grid=fake.arrays, block_min=fake.block_min)
    rng = np.random.default_rng(seed)
    for _ in range(n):
        T = pose_from_xyz_rpy(rng.uniform(-0.12, 0.12, 3), rng.uniform(-np.pi, np.pi, 3))
        q = hand.joint_values(rng.uniform(hand.dof_limits[:, 0], hand.dof_limits[:, 1]))
        poses = hand_link_poses(hand, T, q)
        for li, lk in enumerate(hand.links):
            got = link_collides(poses, li, hand.arrays.samples, arrays)
            yield got, lk.points @ poses[li, :3, :3].T + poses[li, :3, 3]


def wall_box():
    return Box(pose=pose_from_xyz_rpy(np.array([0.0, 0.09, 0.0]), np.zeros(3)),
               size=np.array([0.3, 0.02, 0.3]))


def test_link_collides_matches_brute_force(barrett):
    """Per-link collision flag (the autograsp's test) equals "some sample deeper than tol"."""
    obj = load_object("cylinder:0.04:0.2")
    world = CollisionWorld(obj, [wall_box()])
    g, tol = obj.distance_grid, world.collision_tol
    ot, oi, op = world.arrays.obstacles
    hits = misses = 0
    for got, P in link_collision_cases(barrett, world, g.values, seed=4):
        true = any(grid_distance(*p, g.lo, g.pitch, g.values) < -tol
                   or posed_sdf(ot[0], oi[0], op[0], *p) < -tol for p in P)
        assert got == true
        hits += true
        misses += not true
    assert hits > 10 and misses > 10


def _random_obstacles(rng, n):
    out = []
    for i in range(n):
        P = pose_from_xyz_rpy(rng.uniform(-0.15, 0.15, 3), rng.uniform(-np.pi, np.pi, 3))
        a, b, c = rng.uniform(0.01, 0.12, 3)
        out.append([Box(pose=P, size=np.array([a, b, c]) * 2, name=f"o{i}"),
                    Sphere(pose=P, radius=a, name=f"o{i}"),
                    Cylinder(pose=P, radius=a, length=2 * b, name=f"o{i}"),
                    Capsule(pose=P, radius=a, length=2 * b, name=f"o{i}")][i % 4])
    return out


@pytest.mark.parametrize("seed", [11, 12])
def test_link_collides_with_many_obstacles_matches_brute_force(barrett, seed):
    """Obstacles of every kind around the hand (the bounding-sphere and cluster culls
    decide which are evaluated): the flag equals "some sample deeper than tol inside an
    obstacle", over every link of random hand states."""
    obj = load_object("cylinder:0.04:0.2")
    rng = np.random.default_rng(seed)
    world = CollisionWorld(obj, _random_obstacles(rng, 8))
    tol = world.collision_tol
    far_object = np.full_like(obj.distance_grid.values, 1.0)  # only the obstacles can be hit
    hits = misses = 0
    for got, P in link_collision_cases(barrett, world, far_object, seed=seed, n=60):
        true = min(float(s.signed_distance(P).min()) for s in world.obstacles) < -tol
        assert got == true
        hits += true
        misses += not true
    assert hits > 20 and misses > 20


def test_link_collides_past_the_obstacle_bitmask(barrett):
    """Obstacles past the 63rd (one shared mask bit) are still tested exactly."""
    obj = load_object("cylinder:0.04:0.2")
    far = [Sphere(pose=pose_from_xyz_rpy(np.array([5.0 + i, 0, 0]), np.zeros(3)), radius=0.01)
           for i in range(66)]
    world = CollisionWorld(obj, far + [wall_box()] + far[:3])
    tol = world.collision_tol
    ot, oi, op = world.arrays.obstacles
    assert len(ot) == 70
    hits = 0
    far_object = np.full_like(obj.distance_grid.values, 1.0)  # only the obstacles can be hit
    for got, P in link_collision_cases(barrett, world, far_object, seed=5):
        true = any(posed_sdf(ot[66], oi[66], op[66], *p) < -tol for p in P)
        assert got == true
        hits += true
    assert hits > 5




def test_mesh_obstacle_is_its_oriented_bounding_box(fetch, box):
    """A mesh obstacle blocks the hand exactly where its oriented bounding box does."""
    import trimesh

    slab = trimesh.creation.box(extents=[0.3, 0.02, 0.3])
    R = pose_from_xyz_rpy(np.zeros(3), np.array([0.0, 0.0, 0.6]))
    slab.apply_transform(R)  # rotated in its own frame: its AABB is larger than its OBB
    pose = pose_from_xyz_rpy(np.array([0.0, 0.2, 0.1]), np.zeros(3))
    with pytest.warns(UserWarning, match="oriented bounding box"):
        world_mesh = CollisionWorld(box, [Mesh.from_trimesh(slab, pose=pose, name="slab")])
    world_box = CollisionWorld(box, [Box(pose=pose @ R, size=np.array([0.3, 0.02, 0.3]))])
    rng = np.random.default_rng(0)
    q_open = fetch.joint_values(np.array([0.05]))
    same = hits = 0
    for _ in range(60):
        T = pose_from_xyz_rpy(rng.uniform([-0.2, 0.0, 0.0], [0.2, 0.4, 0.3]),
                              rng.uniform(-np.pi, np.pi, 3))
        a, b = is_legal(fetch, world_mesh, T, q_open), is_legal(fetch, world_box, T, q_open)
        same += a == b
        hits += not a
    assert same == 60 and hits > 5
