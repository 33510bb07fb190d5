"""Fingers resting on an obstacle: found by link, only for links the DOFs move."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from reachgrasp.geometry.packing import primitive_distance
from reachgrasp.geometry.shapes import Box, Capsule, Cylinder, Sphere
from reachgrasp.grasping.autograsp import autograsp
from reachgrasp.grasping.hands import load_hand
from reachgrasp.grasping.objects import load_object
from reachgrasp.grasping.obstruction import moving_links, obstructed_links
from reachgrasp.grasping.planner import plan_grasps
from reachgrasp.grasping.world import CollisionWorld, hand_link_poses


@pytest.fixture(scope="module")
def wrap():
    """The Barrett wrapping a cylinder (palm 2 mm from its side), closed without obstacles."""
    hand = load_hand("barrett")
    cyl = load_object("cylinder:0.03:0.3")
    T = np.eye(4)
    T[:3, :3] = np.column_stack([[0, 0, 1], [0, 1, 0], [-1, 0, 0]])
    T[:3, 3] = [0.032, 0, 0.15]
    ag = autograsp(hand, CollisionWorld(cyl), T, np.zeros(4))
    return hand, cyl, T, ag.joints


def _box_at(p, size=0.01) -> Box:
    T = np.eye(4)
    T[:3, 3] = p
    return Box(pose=T, size=np.full(3, size), name="b")


def _link_point(hand, T, q, name) -> np.ndarray:
    """The collision sample of link ``name`` farthest from the object axis (object frame)."""
    i = [lk.name for lk in hand.links].index(name)
    F = hand_link_poses(hand, T, q)[i]
    P = hand.links[i].points @ F[:3, :3].T + F[:3, 3]
    return P[np.argmax(np.hypot(P[:, 0], P[:, 1]))]


def test_only_links_the_dofs_move_count(wrap):
    hand = wrap[0]
    names = [lk.name for lk, m in zip(hand.links, moving_links(hand), strict=True) if m]
    assert "palm" not in names and {"f1_distal", "f2_proximal", "f3_distal"} <= set(names)


def test_a_box_at_a_fingertip_obstructs_that_finger(wrap):
    hand, cyl, T, q = wrap
    tip = _link_point(hand, T, q, "f3_distal")
    world = CollisionWorld(cyl, [_box_at(tip)])
    assert "f3_distal" in obstructed_links(hand, world, T, q)
    assert not {"f1_distal", "f2_distal"} & set(obstructed_links(hand, world, T, q))
    # the palm touching a box is not a blocked finger; a far box and no box obstruct nothing
    palm = _link_point(hand, T, q, "palm")
    assert obstructed_links(hand, CollisionWorld(cyl, [_box_at(palm)]), T, q) == ()
    assert obstructed_links(hand, CollisionWorld(cyl, [_box_at(tip + [1.0, 0, 0])]), T, q) == ()
    assert obstructed_links(hand, CollisionWorld(cyl), T, q) == ()


def _brute_force(hand, world, T, q, tol) -> tuple[str, ...]:
    """Every sample of every moving link against every obstacle (no broad phase)."""
    poses = hand_link_poses(hand, T, q)
    out = []
    for lk, F, m in zip(hand.links, poses, moving_links(hand), strict=True):
        if m and len(lk.points):
            P = lk.points @ F[:3, :3].T + F[:3, 3]
            if min(float(primitive_distance(s, P).min()) for s in world.obstacles) < tol:
                out.append(lk.name)
    return tuple(out)


_KINDS = (lambda T, a: Box(pose=T, size=np.array([a, 2 * a, 0.5 * a]), name="box"),
          lambda T, a: Sphere(pose=T, radius=a, name="sphere"),
          lambda T, a: Cylinder(pose=T, radius=0.5 * a, length=2 * a, name="cyl"),
          lambda T, a: Capsule(pose=T, radius=0.5 * a, length=a, name="cap"))


@settings(max_examples=60, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), n=st.integers(1, 4),
       tol=st.sampled_from([0.0, 0.002, 0.01]))
def test_the_broad_phase_changes_no_answer(wrap, seed, n, tol):
    """Random obstacles of every kind placed at, near or away from hand samples: the
    compiled check names exactly the links a brute-force pass over all samples names."""
    hand, cyl, T, q = wrap
    rng = np.random.default_rng(seed)
    poses = hand_link_poses(hand, T, q)
    obstacles = []
    for k in range(n):
        li = int(rng.integers(len(hand.links)))
        if not len(hand.links[li].points):
            li = 0
        F = poses[li]
        p = hand.links[li].points[int(rng.integers(len(hand.links[li].points)))]
        P = np.eye(4)
        P[:3, :3] = np.linalg.qr(rng.normal(size=(3, 3)))[0]
        P[:3, 3] = F[:3, :3] @ p + F[:3, 3] + rng.normal(0, 0.02, 3)
        obstacles.append(_KINDS[k % 4](P, float(rng.uniform(0.005, 0.04))))
    world = CollisionWorld(cyl, obstacles)
    assert obstructed_links(hand, world, T, q, tol) == _brute_force(hand, world, T, q, tol)


def test_the_planner_puts_obstructed_grasps_after_good_ones():
    """With ``clear_fingers``, a force-closure grasp whose finger rests on an obstacle is not
    a good grasp: it is reported (``obstructed``, the JSON form too) and ranked after the
    good ones; without it nothing is checked (GraspIt's rule)."""
    cyl = load_object("cylinder:0.03:0.3")
    T = np.eye(4)
    T[:3, 3] = [0.0, 0.06, 0.15]  # a wall along the cylinder, 2 cm from its side
    walls = [Box(pose=T, size=np.array([0.5, 0.02, 0.5]), name="w")]
    res = plan_grasps("barrett", cyl, steps=2000, seed=1, obstacles=walls, clear_fingers=True,
                      restarts=0)
    hand = load_hand("barrett")
    world = CollisionWorld(cyl, walls)
    for g in res.grasps:
        want = obstructed_links(hand, world, g.pose_object, g.joints) if g.force_closure else ()
        assert g.obstructed == want
        assert g.to_dict()["obstructed"] == list(want)
    assert any(g.obstructed for g in res.grasps)  # the wall blocks a finger of some grasp
    good = [g.force_closure and not g.obstructed for g in res.grasps]
    assert good == sorted(good, reverse=True)
    plain = plan_grasps("barrett", cyl, steps=300, seed=1, obstacles=walls, restarts=0)
    assert all(g.obstructed == () for g in plain.grasps)
