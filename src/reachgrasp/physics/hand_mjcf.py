"""The hand of a hand YAML (:class:`~reachgrasp.grasping.hands.Hand`) as MJCF bodies and servos.

Bodies are named ``hand_<link>`` and joints ``hand_<joint>``; the root body is the hand root
frame. A joint's body sits at the joint origin in its parent link, so the child frame is
``parent @ origin @ Motion(axis, q)``, as in the hand file. Servos (position actuators with
force limits) follow ``hand.coupling`` of the parameters: ``per_joint`` puts one servo on every
moving joint, its target ``ratio * dof + offset`` from the DOF command; ``rigid`` puts one
servo on each DOF's first joint and holds the DOF's other joints to it by equality
constraints.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from reachgrasp.physics.mjcf import MJCF, fmt, pose_attrs, shape_volume

__all__ = ["HandHandles", "add_hand", "handles"]


@dataclass(frozen=True)
class HandHandles:
    """Names in the generated model: ``root`` body, ``joints`` (moving hand joints, hand
    order), ``actuators`` with, per actuator, its joint index in ``hand.joints``."""

    root: str
    joints: tuple[str, ...]
    joint_index: tuple[int, ...]
    actuators: tuple[str, ...]
    actuator_joint: tuple[int, ...]
    floating: bool


def _body_xml(doc: MJCF, hand, link: int, T: np.ndarray, joint, children: dict,
              masses: dict, gravcomp: str, top_extra: str) -> list[str]:
    lk = hand.links[link]
    lines = [f'<body name="hand_{lk.name}" {pose_attrs(T)} {gravcomp}>']
    lines.append(top_extra)
    if joint is not None and joint.type != "fixed":
        hp = doc.params.hand.for_hand(hand.name)
        servo = hp.prismatic if joint.type == "prismatic" else hp.revolute
        kind = "slide" if joint.type == "prismatic" else "hinge"
        lo, hi = joint.limits
        lines.append(f'<joint name="hand_{joint.name}" type="{kind}" axis="{fmt(joint.axis)}" '
                     f'range="{lo:.9g} {hi:.9g}" damping="{servo.damping:.9g}" '
                     f'armature="{servo.armature:.9g}"/>')
    vol = sum(shape_volume(s) for s in lk.shapes)
    density = ""
    if lk.name in masses and vol > 0:
        density = f'density="{float(masses[lk.name]) / vol:.9g}"'
    for i, s in enumerate(lk.shapes):
        lines.append(doc.geom(s, "hand", f"hand_{lk.name}_{i}", extra=density))
    if not lk.shapes:  # a moving body needs mass
        lines.append('<inertial pos="0 0 0" mass="0.001" diaginertia="1e-7 1e-7 1e-7"/>')
    for j in children.get(link, []):
        jt = hand.joints[j]
        lines += _body_xml(doc, hand, jt.child, jt.origin, jt, children, masses, gravcomp, "")
    lines.append("</body>")
    return lines


def add_hand(doc: MJCF, hand, T_parent_root: np.ndarray, floating: bool) -> list[str]:
    """MJCF lines of the hand body tree posed at ``T_parent_root``; servos and equalities are
    added to ``doc``. ``floating``: the root gets a free joint and a weld to a mocap body
    ``hand_target`` (add that body's lines to the world too: returned first)."""
    hp = doc.params.hand.for_hand(hand.name)
    children: dict[int, list[int]] = {}
    for j, jt in enumerate(hand.joints):
        children.setdefault(jt.parent, []).append(j)
    gravcomp = 'gravcomp="1"' if hp.gravity_compensation else ""
    top = '<freejoint name="hand_free"/>' if floating else ""
    body = _body_xml(doc, hand, 0, T_parent_root, None, children,
                     doc.params.hand.link_mass(hand.name), gravcomp, top)
    out = []
    if floating:
        out.append(f'<body name="hand_target" mocap="true" {pose_attrs(T_parent_root)}/>')
        doc.equality.append(f'<weld body1="hand_target" body2="hand_{hand.links[0].name}" '
                            f'relpose="0 0 0 1 0 0 0" solref="{fmt(hp.weld_solref)}"/>')
    _servos(doc, hand, hp)
    return out + body


def _driven(hand, coupling: str) -> tuple[list[int], list[int], dict[int, int]]:
    """Moving joints, the joints that get a servo, and each DOF's first joint."""
    moving = [j for j, jt in enumerate(hand.joints) if jt.type != "fixed" and jt.dof >= 0]
    first: dict[int, int] = {}
    for j in moving:
        first.setdefault(hand.joints[j].dof, j)
    driven = moving if coupling == "per_joint" else sorted(first.values())
    return moving, driven, first


def _servos(doc: MJCF, hand, hp) -> None:
    moving, driven, first = _driven(hand, hp.coupling)
    if hp.coupling == "rigid":
        for j in moving:
            m = first[hand.joints[j].dof]
            if j == m:
                continue
            jt, jm = hand.joints[j], hand.joints[m]
            c1 = jt.ratio / jm.ratio
            c0 = jt.offset - c1 * jm.offset
            doc.equality.append(f'<joint joint1="hand_{jt.name}" joint2="hand_{jm.name}" '
                                f'polycoef="{c0:.9g} {c1:.9g} 0 0 0"/>')
    for j in driven:
        jt = hand.joints[j]
        servo = hp.prismatic if jt.type == "prismatic" else hp.revolute
        lo, hi = jt.limits
        doc.actuators.append(
            f'<position name="servo_{jt.name}" joint="hand_{jt.name}" kp="{servo.kp:.9g}" '
            f'ctrlrange="{lo:.9g} {hi:.9g}" forcerange="{-servo.force_limit:.9g} '
            f'{servo.force_limit:.9g}"/>')


def handles(hand, floating: bool, coupling: str) -> HandHandles:
    """Names of the bodies, joints and actuators :func:`add_hand` generates."""
    moving, driven, _ = _driven(hand, coupling)
    return HandHandles(root=f"hand_{hand.links[0].name}",
                       joints=tuple(f"hand_{hand.joints[j].name}" for j in moving),
                       joint_index=tuple(moving),
                       actuators=tuple(f"servo_{hand.joints[j].name}" for j in driven),
                       actuator_joint=tuple(driven), floating=floating)
