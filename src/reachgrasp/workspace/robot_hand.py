"""The hand of a hand file as robot links, so that robot checks see it.

A robot whose URDF has no hand (a UR5 with the panda_gripper of a hand file) carries the
hand only in the scene's hand description; checks of the robot alone (``robots check``,
``robots init``'s ready pose) must include it. :func:`with_hand_links` returns a copy of a
:class:`~reachgrasp.robots.model.RobotModel` whose link geometry also holds the hand file's
links at the hand's default opening, rigidly on the chain frame of the mount link (each link
named as in the hand file). A hand whose links the URDF already has (the bundled robots
carry theirs) is left out. Frames: the hand root is ``mount`` (4x4) in the mount link's frame.
"""

from __future__ import annotations

import copy

import numpy as np

from reachgrasp.grasping.hands import Hand
from reachgrasp.robots.model import LinkGeometry, RobotModel

__all__ = ["with_hand_links", "hand_in_urdf"]


def hand_in_urdf(model: RobotModel, hand: Hand) -> bool:
    """True when the URDF already has a link of the hand's names (it carries the hand)."""
    return bool(set(hand.link_names) & set(model.link_names()))


def with_hand_links(model: RobotModel, hand: Hand, link: str,
                    mount: np.ndarray | None = None) -> RobotModel:
    """``model`` with the hand file's links on ``link`` (see module docstring); ``model``
    itself when the URDF already carries the hand."""
    if hand_in_urdf(model, hand):
        return model
    k, off = model.frame_of(link)
    root = off @ (np.eye(4) if mount is None else np.asarray(mount, float))
    poses = hand.fk(root, hand.dof_default)  # hand links in chain frame k
    out = copy.copy(model)
    out.link_geometry = list(model.link_geometry)
    out.link_frame = dict(model.link_frame)
    for lk, T in zip(hand.links, poses, strict=True):
        out.link_frame[lk.name] = (k, T)
        if lk.shapes:
            out.link_geometry.append(LinkGeometry(lk.name, k, T, list(lk.shapes)))
    return out
