"""Autograsp (with the Barrett's breakaway) and the approach to contact."""

import numpy as np
import pytest
import yaml
from hypothesis import given, settings
from hypothesis import strategies as st

from reachgrasp.grasping.autograsp import approach_to_contact, autograsp
from reachgrasp.grasping.hands import HANDS_DIR, load_hand
from reachgrasp.grasping.objects import load_object
from reachgrasp.grasping.quality import epsilon_6d
from reachgrasp.grasping.world import CollisionWorld, hand_link_poses, is_legal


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


@pytest.fixture(scope="module")
def fetch_free(tmp_path_factory):
    """The Fetch gripper with its fingers stopping independently (no centring)."""
    d = yaml.safe_load((HANDS_DIR / "fetch_gripper.yaml").read_text())
    d["dofs"][0]["centring"] = False
    p = tmp_path_factory.mktemp("hand") / "fetch_free.yaml"
    p.write_text(yaml.safe_dump(d))
    return load_hand(p)


@settings(max_examples=12, deadline=None)
@given(offset=st.floats(-0.012, 0.012))
def test_fetch_fingers_close_symmetrically_and_recentre(fetch, fetch_free, box, offset):
    """One motor: both fingers end at one value and the hand slides along the finger axis by
    half the difference of the independent stops, each finger where it stopped alone."""
    world = CollisionWorld(box)
    T = fetch_pose_over_box()
    T[1, 3], T[2, 3] = offset, 0.10  # hand y is object y
    free = autograsp(fetch_free, world, T, np.array([0.05]))
    ag = autograsp(fetch, world, T, np.array([0.05]))
    r, l_ = free.joints
    assert ag.joints[0] == ag.joints[1] == pytest.approx(0.5 * (r + l_))
    assert ag.dofs[0] == pytest.approx(ag.joints[0])
    np.testing.assert_allclose(ag.pose[:3, 3] - T[:3, 3], [0, 0.5 * (r - l_), 0], atol=1e-12)
    assert abs(ag.pose[1, 3]) < 1.5e-3  # re-centred on the box (its centre is y = 0)
    np.testing.assert_allclose(hand_link_poses(fetch, ag.pose, ag.joints)[1:],
                               hand_link_poses(fetch_free, free.pose, free.joints)[1:],
                               atol=1e-12)
    assert {c.link for c in ag.contacts} == {"r_gripper_finger_link", "l_gripper_finger_link"}
    assert is_legal(fetch, world, ag.pose, ag.joints)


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


@pytest.mark.parametrize("hand_name", ["barrett", "fetch_gripper"])
def test_penetrating_memo_equals_a_fresh_check_of_every_link(hand_name):
    """The autograsp's collision test remembers each link's answer while its pose stays
    the same: along random closing sequences (some joints held, as stopped joints are),
    the flags equal ``link_collides`` of every link, and the early exit answers the same."""
    from reachgrasp.grasping.autograsp import _penetrating
    from reachgrasp.grasping.world import link_collides

    hand = load_hand(hand_name)
    world = CollisionWorld(load_object("cylinder:0.04:0.2"))
    rng = np.random.default_rng(3)
    nl = len(hand.links)
    poses, bad = np.empty((nl, 4, 4)), np.empty(nl, dtype=np.bool_)
    hits = 0
    for _ in range(30):
        T = np.eye(4)
        T[:3, :3] = np.linalg.qr(rng.normal(size=(3, 3)))[0]
        T[:3, 3] = rng.normal(0, 0.06, 3)
        memo = (np.zeros(nl, dtype=np.bool_), np.empty((nl, 4, 4)), np.zeros(nl, dtype=np.bool_))
        d = rng.uniform(hand.dof_limits[:, 0], hand.dof_limits[:, 1])
        for _ in range(8):
            held = rng.random(hand.n_dofs) < 0.5
            d = np.where(held, d, rng.uniform(hand.dof_limits[:, 0], hand.dof_limits[:, 1]))
            q = hand.joint_values(d)
            every = bool(rng.random() < 0.5)
            got = _penetrating(T, q, hand.arrays, world.arrays, poses, bad, memo, every)
            ref = hand_link_poses(hand, T, q)
            flags = [link_collides(ref, li, hand.arrays.samples, world.arrays)
                     for li in range(nl)]
            assert got == any(flags)
            if every:
                assert list(bad) == flags
            hits += got
    assert hits > 10
