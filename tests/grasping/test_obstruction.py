"""Fingers resting on an obstacle: found by link, only for links the DOFs move."""

from __future__ import annotations

import numpy as np
import pytest

from reachgrasp.geometry.shapes import Box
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
