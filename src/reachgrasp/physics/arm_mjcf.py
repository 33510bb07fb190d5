"""A robot arm (:class:`~reachgrasp.robots.model.RobotModel`) as MJCF, with our hand attached.

One body per chain frame (``arm_<frame link>``), nested in chain order; body k sits at the
chain's fixed origin before joint k (URDF fixed joints folded in) and carries the collision
primitives of every link rigidly attached to that frame. The chain's last frame keeps only the
reachability link's own geometry: the robot's rigid hand model is replaced by the articulated
hand of the hand file, whose root is placed where the robot's ``hand_link`` is. Every chain
variable gets a position servo (``arm_servo_<joint>``); mimic joints in the chain follow their
master by equality constraints. Frame 0 (the base) is fixed in the world.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from reachgrasp.physics.hand_mjcf import add_hand
from reachgrasp.physics.mjcf import MJCF, fmt, pose_attrs
from reachgrasp.robots.model import JOINT_PRISMATIC

__all__ = ["ArmHandles", "add_arm"]


@dataclass(frozen=True)
class ArmHandles:
    """Generated names: ``joints`` (one per chain variable, ``joint_names`` order) and their
    ``actuators``; ``chain``: every chain joint as (name, variable, mult, offset), value =
    offset + mult * q[variable]; ``tip_body`` is the last chain frame's body."""

    joints: tuple[str, ...]
    actuators: tuple[str, ...]
    chain: tuple[tuple[str, int, float, float], ...]
    tip_body: str


def add_arm(doc: MJCF, model, hand, hand_link: str,
            mount: np.ndarray | None = None) -> ArmHandles:
    """Append the arm (base in the world frame) and the hand on its last frame to ``doc``;
    the hand root is ``mount`` (4x4, default identity) in ``hand_link``'s frame."""
    a = doc.params.arm
    last = model.n_frames - 1
    by_frame: dict[int, list] = {}
    for g in model.link_geometry:
        if g.frame == last and g.link != model.tip:
            continue  # the robot's own hand model: replaced by the hand file
        by_frame.setdefault(g.frame, []).append(g)
    for i, g in enumerate(by_frame.get(0, [])):
        for k, s in enumerate(g.shapes):
            doc.world.append(doc.geom(s, "arm", f"arm_{g.link}_{i}_{k}", T_extra=g.offset))
    gravcomp = 'gravcomp="1"' if a.gravity_compensation else ""
    k_hand, T_hand = model.frame_of(hand_link)
    if mount is not None:
        T_hand = T_hand @ mount
    if k_hand != last:
        from reachgrasp.errors import ModelError

        raise ModelError(f"hand link '{hand_link}' does not move with the last chain frame")
    names = model.joint_names
    lines: list[str] = []
    master: dict[int, str] = {}
    chain = []
    for j in range(len(model.origins)):
        frame = j + 1
        link = model.frame_links[frame]
        lines.append(f'<body name="arm_{link}" {pose_attrs(model.origins[j])} {gravcomp}>')
        v = int(model.var[j])
        prismatic = int(model.kinds[j]) == JOINT_PRISMATIC
        kind = "slide" if prismatic else "hinge"
        jname = f"arm_j{j}_{names[v]}"
        chain.append((jname, v, float(model.mult[j]), float(model.offset[j])))
        if model.continuous[v]:
            rng = 'limited="false"'
        else:
            lo = model.offset[j] + model.mult[j] * model.lower[v]
            hi = model.offset[j] + model.mult[j] * model.upper[v]
            rng = f'range="{min(lo, hi):.9g} {max(lo, hi):.9g}"'
        lines.append(f'<joint name="{jname}" type="{kind}" axis="{fmt(model.axes[j])}" {rng} '
                     f'armature="{a.armature:.9g}"/>')
        if v in master:
            doc.equality.append(f'<joint joint1="{jname}" joint2="{master[v]}" '
                                f'polycoef="{model.offset[j]:.9g} {model.mult[j]:.9g} 0 0 0"/>')
        else:
            master[v] = jname
        geoms = by_frame.get(frame, [])
        for i, g in enumerate(geoms):
            for k, s in enumerate(g.shapes):
                lines.append(doc.geom(s, "arm", f"arm_{g.link}_{i}_{k}", T_extra=g.offset))
        if not geoms:
            lines.append('<inertial pos="0 0 0" mass="0.01" diaginertia="1e-5 1e-5 1e-5"/>')
        if frame == last:
            lines += add_hand(doc, hand, T_hand, floating=False)
    lines += ["</body>"] * len(model.origins)
    doc.world.append("\n".join(lines))
    acts = []
    for v, name in enumerate(names):
        jname = master[v]
        prismatic = model.joints[v].kind == "prismatic"
        kp = a.kp_prismatic if prismatic else a.kp_revolute
        kv = a.kv_prismatic if prismatic else a.kv_revolute
        aname = f"arm_servo_{name}"
        lim = "" if model.continuous[v] else \
            f' ctrlrange="{model.lower[v]:.9g} {model.upper[v]:.9g}"'
        doc.actuators.append(f'<position name="{aname}" joint="{jname}" kp="{kp:.9g}" '
                             f'kv="{kv:.9g}"{lim}/>')
        acts.append(aname)
    return ArmHandles(tuple(master[v] for v in range(len(names))), tuple(acts), tuple(chain),
                      f"arm_{model.frame_links[last]}")

