"""Legality, virtual contacts and autograsp (with Barrett breakaway)."""

import numpy as np
import pytest

from reachgrasp.grasping.contacts import (
    CollisionWorld,
    approach_to_contact,
    autograsp,
    is_legal,
    table_plane,
    virtual_contacts,
)
from reachgrasp.grasping.hands import load_hand
from reachgrasp.grasping.objects import load_object
from reachgrasp.grasping.quality import epsilon_6d
from reachgrasp.robots.geometry import Sphere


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


def test_virtual_contact_distances_and_alignment(fetch, box):
    T = fetch_pose_over_box()
    T[2, 3] = 0.10
    vc = virtual_contacts(fetch, box, T, np.array([0.04]))
    # pad contacts (4 first) face the 5 cm wide box sides from 4 cm - 2.5 cm = 1.5 cm away
    assert np.allclose(vc.distance[:4], 0.015, atol=1.5e-3)
    assert np.all(vc.cos[:4] > 0.99)
    assert vc.mu[0] == pytest.approx(1.0)  # rubber pad on plastic


def test_fetch_autograsp_squeezes_both_pads(fetch, box):
    world = CollisionWorld(box)
    T = fetch_pose_over_box()
    T[2, 3] = 0.10
    ag = autograsp(fetch, world, T, np.array([0.05]))
    links = {c.link for c in ag.contacts}
    assert links == {"r_gripper_finger_link", "l_gripper_finger_link"}
    assert np.allclose(ag.joints, 0.025, atol=1.5e-3)
    assert is_legal(fetch, world, T, ag.joints)
    for c in ag.contacts:
        assert abs(abs(c.point[1]) - 0.025) < 1.5e-3
        if c.point[2] < 0.115:  # away from the box's top edge the normal is the side's
            assert np.dot(c.normal, [0, -np.sign(c.point[1]), 0]) > 0.98  # pushes inward
    q = epsilon_6d(np.array([c.point for c in ag.contacts]),
                   np.array([c.normal for c in ag.contacts]),
                   np.array([c.mu for c in ag.contacts]), box.center_of_mass, box.max_radius)
    assert q.epsilon > 0


def test_barrett_breakaway_distal_keeps_closing(barrett):
    # a small bar in the thumb's proximal sweep, near its flexion axis
    bar = load_object("box:0.04:0.01:0.01", pitch=0.002)
    world = CollisionWorld(bar)
    T = np.eye(4)
    T[:3, 3] = [0, 0.06, -0.02]
    ag = autograsp(barrett, world, T, np.zeros(4))
    q = dict(zip([j.name for j in barrett.joints], ag.joints, strict=True))
    assert {c.link for c in ag.contacts} == {"f3_proximal"}
    assert q["f3_prox"] < np.deg2rad(60)  # blocked early
    coupled = (q["f3_prox"] - np.deg2rad(5)) / 3 + np.deg2rad(40)
    assert q["f3_dist"] > coupled + np.deg2rad(20)  # distal kept closing
    assert q["f1_prox"] == pytest.approx(2.513 + np.deg2rad(5), abs=1e-6)  # free fingers close
    assert is_legal(barrett, world, T, ag.joints)


def test_barrett_wraps_a_cylinder_in_force_closure(barrett):
    cyl = load_object("cylinder:0.03:0.3")
    world = CollisionWorld(cyl)
    T = np.eye(4)
    T[:3, :3] = np.column_stack([[0, 0, 1], [0, 1, 0], [-1, 0, 0]])
    T[:3, 3] = [0.032, 0, 0.15]
    assert is_legal(barrett, world, T, barrett.joint_values(np.zeros(4)))
    ag = autograsp(barrett, world, T, np.zeros(4))
    links = {c.link for c in ag.contacts}
    assert {"f1_distal", "f2_distal", "f3_distal"} <= links
    q = epsilon_6d(np.array([c.point for c in ag.contacts]),
                   np.array([c.normal for c in ag.contacts]),
                   np.array([c.mu for c in ag.contacts]), cyl.center_of_mass, cyl.max_radius)
    assert q.epsilon > 0


@pytest.mark.parametrize("standoff", [0.045, 0.06, 0.075])
def test_approach_to_contact_stops_just_before_the_object(barrett, standoff):
    cyl = load_object("cylinder:0.03:0.3")
    world = CollisionWorld(cyl)
    T = np.eye(4)
    T[:3, :3] = np.column_stack([[0, 0, 1], [0, 1, 0], [-1, 0, 0]])  # palm +z toward -x
    T[:3, 3] = [0.03 + standoff, 0, 0.15]
    q = barrett.joint_values(np.zeros(4))
    T2, moved = approach_to_contact(barrett, world, T, q, step=0.004, max_distance=0.1)
    assert 0 < moved <= standoff + 1e-9  # the palm face may end touching
    np.testing.assert_allclose(T2[:3, :3], T[:3, :3])
    np.testing.assert_allclose(T2[:3, 3] - T[:3, 3], [-moved, 0, 0], atol=1e-12)
    assert is_legal(barrett, world, T2, q)
    T3 = T2.copy()
    T3[0, 3] -= 0.004  # one more step collides
    assert not is_legal(barrett, world, T3, q)
    # already touching: nothing to do
    T4, moved4 = approach_to_contact(barrett, world, T3 + 0.0, q)
    assert moved4 == 0.0 and np.array_equal(T4, T3)


def test_numba_obstacle_distances_match_geometry_shapes():
    from reachgrasp.grasping.contacts import _pack_obstacles, prim_sdf
    from reachgrasp.robots.geometry import Box, Capsule, Cylinder
    from reachgrasp.transforms import pose_from_xyz_rpy

    rng = np.random.default_rng(5)
    shapes = [Box(pose=pose_from_xyz_rpy([0.1, 0, 0.2], [0.3, -0.2, 1.0]),
                  size=np.array([0.2, 0.1, 0.05])),
              Sphere(pose=pose_from_xyz_rpy([0, 0.1, 0], [0, 0, 0]), radius=0.07),
              Cylinder(pose=pose_from_xyz_rpy([0, 0, 0.1], [1.0, 0, 0]), radius=0.04, length=0.3),
              Capsule(pose=pose_from_xyz_rpy([-0.1, 0, 0], [0, 0.5, 0]), radius=0.03, length=0.2)]
    kind, inv, prm = _pack_obstacles(shapes)
    P = rng.uniform(-0.3, 0.4, size=(200, 3))
    for k, s in enumerate(shapes):
        ref = s.signed_distance(P)
        ours = np.array([prim_sdf(kind[k], inv[k], prm[k], *p) for p in P])
        assert np.allclose(ours, ref, atol=1e-12)


def test_link_min_distance_matches_brute_force_within_cutoff(barrett):
    """Culled per-link minimum: exact where <= cutoff, a lower bound above it elsewhere."""
    from reachgrasp.grasping.contacts import _poses, link_min_distance, prim_sdf
    from reachgrasp.grasping.sdf import sdf_point
    from reachgrasp.robots.geometry import Box
    from reachgrasp.transforms import pose_from_xyz_rpy

    obj = load_object("cylinder:0.04:0.2")
    wall = Box(pose=pose_from_xyz_rpy(np.array([0.0, 0.09, 0.0]), np.zeros(3)),
               size=np.array([0.3, 0.02, 0.3]))
    world = CollisionWorld(obj, [wall])
    g = obj.sdf
    rng = np.random.default_rng(3)
    cutoff = 0.01
    checked = 0
    for _ in range(40):
        T = pose_from_xyz_rpy(rng.uniform(-0.12, 0.12, 3), rng.uniform(-np.pi, np.pi, 3))
        q = barrett.joint_values(rng.uniform(barrett.dof_limits[:, 0], barrett.dof_limits[:, 1]))
        poses = _poses(barrett, T, q)
        got = link_min_distance(barrett, world, poses, cutoff=cutoff)
        for li, lk in enumerate(barrett.links):
            if not len(lk.points):
                continue
            P = lk.points @ poses[li, :3, :3].T + poses[li, :3, 3]
            d_obj = min(sdf_point(*p, g.lo, g.pitch, g.values, g.grad)[0] for p in P)
            ot, oi, op = world.prims
            true = min(d_obj, min(prim_sdf(ot[0], oi[0], op[0], *p) for p in P))
            if true <= cutoff:
                assert got[li] == pytest.approx(true, abs=1e-9)
                checked += 1
            else:
                assert cutoff < got[li] <= true + 1e-9
    assert checked > 10


def link_collision_cases(hand, world, values, seed, n=40):
    """``link_collides`` on ``n`` random hand states (object grid ``values``): yields the
    answer and the link's samples in the object frame, per link."""
    from reachgrasp.grasping.contacts import _poses, link_collides
    from reachgrasp.transforms import pose_from_xyz_rpy

    g, A = world.obj.sdf, hand.arrays
    ot, oi, op = world.prims
    rng = np.random.default_rng(seed)
    for _ in range(n):
        T = pose_from_xyz_rpy(rng.uniform(-0.12, 0.12, 3), rng.uniform(-np.pi, np.pi, 3))
        q = hand.joint_values(rng.uniform(hand.dof_limits[:, 0], hand.dof_limits[:, 1]))
        poses = _poses(hand, T, q)
        for li, lk in enumerate(hand.links):
            got = link_collides(poses, li, A["pts"], A["link_cl"], A["cl_start"],
                                A["cl_center"], A["cl_radius"], A["bs_center"], A["bs_radius"],
                                g.lo, g.pitch, values, ot, oi, op, world.collision_tol)
            yield got, lk.points @ poses[li, :3, :3].T + poses[li, :3, 3]


def wall_box():
    from reachgrasp.robots.geometry import Box
    from reachgrasp.transforms import pose_from_xyz_rpy

    return Box(pose=pose_from_xyz_rpy(np.array([0.0, 0.09, 0.0]), np.zeros(3)),
               size=np.array([0.3, 0.02, 0.3]))


def test_link_collides_matches_brute_force(barrett):
    """Per-link collision flag (the autograsp's test) equals "some sample deeper than tol"."""
    from reachgrasp.grasping.contacts import prim_sdf
    from reachgrasp.grasping.sdf import sdf_dist

    obj = load_object("cylinder:0.04:0.2")
    world = CollisionWorld(obj, [wall_box()])
    g, tol = obj.sdf, world.collision_tol
    ot, oi, op = world.prims
    hits = misses = 0
    for got, P in link_collision_cases(barrett, world, g.values, seed=4):
        true = any(sdf_dist(*p, g.lo, g.pitch, g.values) < -tol
                   or prim_sdf(ot[0], oi[0], op[0], *p) < -tol for p in P)
        assert got == true
        hits += true
        misses += not true
    assert hits > 10 and misses > 10


def test_link_collides_past_the_obstacle_bitmask(barrett):
    """Obstacles past the 63rd (one shared mask bit) are still tested exactly."""
    from reachgrasp.grasping.contacts import prim_sdf
    from reachgrasp.transforms import pose_from_xyz_rpy

    obj = load_object("cylinder:0.04:0.2")
    far = [Sphere(pose=pose_from_xyz_rpy(np.array([5.0 + i, 0, 0]), np.zeros(3)), radius=0.01)
           for i in range(66)]
    world = CollisionWorld(obj, far + [wall_box()] + far[:3])
    tol = world.collision_tol
    ot, oi, op = world.prims
    assert len(ot) == 70
    hits = 0
    far_object = np.full_like(obj.sdf.values, 1.0)  # only the obstacles can be hit
    for got, P in link_collision_cases(barrett, world, far_object, seed=5):
        true = any(prim_sdf(ot[66], oi[66], op[66], *p) < -tol for p in P)
        assert got == true
        hits += true
    assert hits > 5


@pytest.mark.parametrize("obj_spec", ["cylinder:0.0375:0.25", "mug"])
def test_autograsp_ends_touching_without_penetration(barrett, obj_spec):
    obj = load_object(obj_spec)
    world = CollisionWorld(obj)
    rng = np.random.default_rng(6)
    closed = 0
    for _ in range(30):
        T = np.eye(4)
        T[:3, :3] = np.column_stack([[0, 0, 1], [0, 1, 0], [-1, 0, 0]])
        T[:3, 3] = obj.center_of_mass + [rng.uniform(0.035, 0.09), rng.uniform(-0.02, 0.02),
                                         rng.uniform(-0.05, 0.05)]
        d0 = np.zeros(4)
        d0[0] = rng.uniform(0, np.pi)
        if not is_legal(barrett, world, T, barrett.joint_values(d0)):
            continue
        ag = autograsp(barrett, world, T, d0)
        assert is_legal(barrett, world, T, ag.joints)
        assert np.all(ag.dofs >= d0[:] - 1e-12)  # closing only
        closed += bool(ag.contacts)
    assert closed >= 5
