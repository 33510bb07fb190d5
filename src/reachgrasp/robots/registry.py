"""Bundled robots and loading of any URDF robot with its fixtures.

A :class:`Robot` bundles the kinematic chain (:class:`RobotModel`), the fixed fixtures of its
environment (floor, table, walls; shapes in the base frame, metres) and a collision checker.

Bundled robots (files in ``reachgrasp/robots/data``):

* ``fetch``: fixed base, torso lift + 7-DOF arm; base ``base_link``; reachability link
  ``wrist_roll_link``; tool point ``gripper_link``; fingers held open; floor fixture.
* ``staubli_barrett``: Staubli TX60L on a table inside a walled cell with a Barrett BH8-282 on
  the flange; base ``base_link`` (on the table top); reachability link ``link_6`` (flange);
  tool frame ``bh_grasp_frame``; table and four walls as fixtures.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property
from importlib import resources
from pathlib import Path

import numpy as np

from reachgrasp.errors import ModelError
from reachgrasp.geometry.shapes import Shape, shape_from_dict
from reachgrasp.robots.collision import CollisionModel
from reachgrasp.robots.model import RobotModel

__all__ = ["RobotSpec", "Robot", "BUNDLED", "load_robot", "bundled_names"]


@dataclass(frozen=True)
class RobotSpec:
    """Description of a bundled robot (frames are URDF link names)."""

    name: str
    urdf: str
    srdf: str | None
    base: str
    reach_link: str
    tool_link: str
    defaults: dict[str, float] = field(default_factory=dict)
    fixtures: tuple[dict, ...] = ()
    description: str = ""
    ready: dict[str, float] = field(default_factory=dict)  # named start pose (rad or m)


_WALL_H = 1.5
BUNDLED: dict[str, RobotSpec] = {
    "fetch": RobotSpec(
        name="fetch", urdf="fetch.urdf", srdf="fetch.srdf", base="base_link",
        reach_link="wrist_roll_link", tool_link="gripper_link",
        defaults={"r_gripper_finger_joint": 0.05, "l_gripper_finger_joint": 0.05},
        fixtures=({"type": "box", "name": "floor", "size": [6.0, 6.0, 0.1],
                   "xyz": [0.0, 0.0, -0.05]},),
        description="Fetch mobile manipulator (torso + 7-DOF arm, parallel gripper)",
        # arm raised beside the body, clear of any table in front (fetch_ros "disco" pose)
        ready={"torso_lift_joint": 0.2, "shoulder_pan_joint": 1.32,
               "shoulder_lift_joint": 0.7, "upperarm_roll_joint": 0.0,
               "elbow_flex_joint": -2.0, "forearm_roll_joint": 0.0,
               "wrist_flex_joint": -0.57, "wrist_roll_joint": 0.0}),
    "staubli_barrett": RobotSpec(
        name="staubli_barrett", urdf="staubli_barrett.urdf", srdf="staubli_barrett.srdf",
        base="base_link", reach_link="link_6", tool_link="bh_grasp_frame",
        fixtures=(
            {"type": "box", "name": "table", "size": [1.5, 1.3, 0.05], "xyz": [0.3, 0.0, -0.025]},
            {"type": "box", "name": "wall_back", "size": [0.05, 1.3, _WALL_H],
             "xyz": [-0.45, 0.0, _WALL_H / 2]},
            {"type": "box", "name": "wall_front", "size": [0.05, 1.3, _WALL_H],
             "xyz": [1.05, 0.0, _WALL_H / 2]},
            {"type": "box", "name": "wall_left", "size": [1.5, 0.05, _WALL_H],
             "xyz": [0.3, 0.65, _WALL_H / 2]},
            {"type": "box", "name": "wall_right", "size": [1.5, 0.05, _WALL_H],
             "xyz": [0.3, -0.65, _WALL_H / 2]},
        ),
        description="Staubli TX60L + Barrett BH8-282 on a table in a walled cell",
        # forearm level, palm facing down about 0.6 m above the table
        ready={"joint_1": 0.0, "joint_2": 0.0, "joint_3": 1.57, "joint_4": 0.0,
               "joint_5": 1.57, "joint_6": 0.0}),
}


def bundled_names() -> list[str]:
    return list(BUNDLED)


def _data_path(name: str) -> Path:
    return Path(str(resources.files("reachgrasp.robots") / "data" / name))


@dataclass
class Robot:
    """A robot chain with its environment fixtures; ``collision`` is built on first use."""

    model: RobotModel
    fixtures: list[Shape]
    spec: RobotSpec | None = None
    margin: float = 0.01

    @property
    def name(self) -> str:
        return self.model.name

    @cached_property
    def collision(self) -> CollisionModel:
        return CollisionModel(self.model, self.fixtures, margin=self.margin)

    def ready_configuration(self) -> np.ndarray:
        """The named "ready" start pose ``(dof,)`` in ``model.joint_names`` order (rad or m).

        Joints the spec does not name (and robots without a spec) take the default
        configuration (zero clipped to the limits); named joints outside this chain (a model
        loaded with a nearer tip) are left out."""
        m = self.model
        q = np.clip(np.zeros(m.dof), m.lower, m.upper)
        ready = self.spec.ready if self.spec is not None else {}
        for i, n in enumerate(m.joint_names):
            if n in ready:
                q[i] = float(ready[n])
        if not m.within_limits(q):
            raise ModelError(f"ready pose of '{self.name}' is outside the joint limits")
        return q


def load_robot(name_or_path: str, *, tip: str | None = None, base: str | None = None,
               srdf: str | None = None, margin: float = 0.01) -> Robot:
    """Load a bundled robot by name, or any URDF file (then ``base`` and ``tip`` are required).

    ``tip`` defaults to the bundled robot's reachability link.
    """
    spec = BUNDLED.get(name_or_path)
    if spec is not None:
        model = RobotModel.from_urdf(
            _data_path(spec.urdf), base=base or spec.base, tip=tip or spec.reach_link,
            name=spec.name, srdf=_data_path(spec.srdf) if spec.srdf else None,
            defaults=spec.defaults)
        return Robot(model, [shape_from_dict(d) for d in spec.fixtures], spec, margin)
    p = Path(name_or_path)
    if not p.suffix.lower() == ".urdf" and not p.exists():
        raise ModelError(f"unknown robot '{name_or_path}' (bundled: {', '.join(BUNDLED)}; "
                         "or give a URDF path)")
    if base is None or tip is None:
        raise ModelError("a URDF robot needs --base and --tip link names")
    model = RobotModel.from_urdf(p, base=base, tip=tip, srdf=srdf)
    return Robot(model, [], None, margin)
