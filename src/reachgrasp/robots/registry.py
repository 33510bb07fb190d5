"""Robots: bundled description files and loading of any robot file or URDF.

A :class:`Robot` bundles the kinematic chain (:class:`RobotModel`), the fixed fixtures of its
environment (floor, table, walls; shapes in the base frame, metres), its description
(:class:`~reachgrasp.robots.description.RobotSpec`) and a collision checker.

Bundled robots are description files in ``reachgrasp/robots/data`` (``*.yaml``), read like
any user's file (see :mod:`reachgrasp.robots.description`):

* ``fetch``: fixed base, torso lift + 7-DOF arm; base ``base_link``; reachability link
  ``wrist_roll_link``; tool point ``gripper_link``; fingers held open; floor fixture.
* ``staubli_barrett``: Staubli TX60L on a table inside a walled cell with a Barrett BH8-282 on
  the flange; base ``base_link`` (on the table top); reachability link ``link_6`` (flange);
  tool frame ``bh_grasp_frame``; table and four walls as fixtures.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property
from importlib import resources
from pathlib import Path

import numpy as np

from reachgrasp.errors import ModelError
from reachgrasp.geometry.shapes import Shape, shape_from_dict
from reachgrasp.robots.collision import CollisionModel
from reachgrasp.robots.description import HandMount, RobotSpec, load_description
from reachgrasp.robots.model import RobotModel

__all__ = ["RobotSpec", "HandMount", "Robot", "BUNDLED", "load_robot", "bundled_names",
           "resolve_spec", "is_robot_file"]


def _data_dir() -> Path:
    return Path(str(resources.files("reachgrasp.robots") / "data"))


def _data_path(name: str) -> Path:
    return _data_dir() / name


def _bundled() -> dict[str, RobotSpec]:
    specs = [load_description(p) for p in sorted(_data_dir().glob("*.yaml"))]
    return {s.name: s for s in specs}


#: The bundled robots' descriptions by name (read from ``robots/data/*.yaml``).
BUNDLED: dict[str, RobotSpec] = _bundled()


def bundled_names() -> list[str]:
    return list(BUNDLED)


def is_robot_file(name_or_path: str) -> bool:
    """True for a path to a robot description file (``.yaml`` / ``.yml``)."""
    return str(name_or_path).lower().endswith((".yaml", ".yml"))


def resolve_spec(name_or_path: str, base_dir: Path | None = None) -> RobotSpec:
    """The description of a bundled robot (by name) or of a robot file (a path, relative
    to ``base_dir`` when given and not absolute)."""
    spec = BUNDLED.get(name_or_path)
    if spec is not None:
        return spec
    if not is_robot_file(name_or_path):
        raise ModelError(f"unknown robot '{name_or_path}' (bundled: {', '.join(BUNDLED)}; "
                         "or give a robot file .yaml or a URDF path)")
    p = Path(name_or_path).expanduser()
    if base_dir is not None and not p.is_absolute():
        p = base_dir / p
    return load_description(p)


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


def load_robot(name_or_path: str | RobotSpec, *, tip: str | None = None,
               base: str | None = None, srdf: str | None = None,
               margin: float | None = None) -> Robot:
    """Load a bundled robot by name, a robot description file (``.yaml``), a parsed
    :class:`RobotSpec`, or a bare URDF file (then ``base`` and ``tip`` are required).

    ``tip`` defaults to the description's reachability link, ``base`` to its base, ``srdf``
    to its SRDF, ``margin`` (collision margin, m) to its margin (0.01 for a bare URDF).

    Example::

        import reachgrasp as rg

        robot = rg.load_robot("fetch")          # or "my_robot.yaml", or a URDF with base/tip
        robot.model.joint_names, robot.model.tip     # the arm chain; the reachability link
        q = robot.ready_configuration()              # the start pose (rad, joint_names order)
    """
    if isinstance(name_or_path, RobotSpec) or name_or_path in BUNDLED \
            or is_robot_file(name_or_path):
        spec = name_or_path if isinstance(name_or_path, RobotSpec) \
            else resolve_spec(name_or_path)
        return _from_spec(spec, tip=tip, base=base, srdf=srdf, margin=margin)
    p = Path(name_or_path)
    if not p.suffix.lower() == ".urdf" and not p.exists():
        raise ModelError(f"unknown robot '{name_or_path}' (bundled: {', '.join(BUNDLED)}; "
                         "or give a robot file .yaml or a URDF path)")
    if base is None or tip is None:
        raise ModelError("a URDF robot needs --base and --tip link names (or write a robot "
                         "file: reachgrasp robots init)")
    model = RobotModel.from_urdf(p, base=base, tip=tip, srdf=srdf)
    return Robot(model, [], None, 0.01 if margin is None else margin)


def _from_spec(spec: RobotSpec, *, tip: str | None, base: str | None, srdf: str | None,
               margin: float | None) -> Robot:
    bundled = BUNDLED.get(spec.name) is spec
    try:
        model = RobotModel.from_urdf(spec.urdf, base=base or spec.base,
                                     tip=tip or spec.reach_link, name=spec.name,
                                     srdf=srdf or spec.srdf, defaults=spec.defaults)
        model.narrow_limits({k: v for k, v in spec.limits.items()
                             if k in model.joint_names or k not in model.urdf_joint_names})
        _check_links(spec, model)
        fixtures = [shape_from_dict(dict(d), spec.base_dir) for d in spec.fixtures]
    except ModelError as exc:
        if bundled:
            raise
        raise ModelError(f"robot file {spec.source}: {exc}") from None
    except Exception as exc:  # InputError of a fixture
        raise ModelError(f"robot file {spec.source}: fixture: {exc}") from None
    return Robot(model, fixtures, spec, spec.margin if margin is None else margin)


def _check_links(spec: RobotSpec, model: RobotModel) -> None:
    links = set(model.link_names())
    named = [("tool", spec.tool_link)] + ([("hand", spec.hand.link)] if spec.hand else [])
    for what, link in named:
        if link not in links:
            raise ModelError(f"unknown {what} link '{link}' (links: {', '.join(sorted(links))})")
    joints = set(model.urdf_joint_names)
    for jn in spec.ready:
        if jn not in joints:
            raise ModelError(f"ready pose names unknown joint '{jn}'")
