"""Planning scenes: robot, reachability map, hand, target object pose, table and obstacles.

A scene file is YAML (all poses in the robot's base frame, metres, ZYX rpy in radians)::

    name: fetch/demo
    robot: fetch                      # bundled robot name or robot file (its fixtures come
                                      # with it)
    reachability: fetch-paper         # optional: a grid preset or grid file (cached build)
                                      # or a .reach path; default the robot's default grid
    hand: fetch_gripper               # optional: the robot file's hand
    object: {spec: "cylinder:0.0375:0.25", xyz: [0.7, 0.0, 0.72], rpy: [0, 0, 0]}
    table: {type: box, size: [0.8, 1.2, 0.72], xyz: [0.8, 0, 0.36]}     # optional
    obstacles:                        # runtime obstacles (not in the offline map)
      - {type: box, name: box1, size: [0.1, 0.1, 0.3], xyz: [0.6, 0.25, 0.87]}

The object frame is the mesh frame of ``object.spec`` (for the primitives, the centre of the
base, z up). Relative paths are resolved against the scene file's folder. Bundled scenes are
named ``ROBOT/NAME`` (see :func:`bundled_scenes`). The hand and its mount (``hand_link`` and
the hand root's pose in it, ``hand_mount``) default to the robot description's ``hand``.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path

import numpy as np

from reachgrasp.errors import InputError
from reachgrasp.geometry.shapes import Shape, shape_from_dict
from reachgrasp.transforms import check_finite, pose_from_xyz_rpy

__all__ = ["Scene", "load_scene", "bundled_scenes"]


@dataclass
class Scene:
    """A grasping scene; ``object_pose`` and all shapes are in the robot base frame."""

    name: str
    robot: str
    reachability: str
    hand: str
    hand_link: str
    object_spec: str
    object_pose: np.ndarray
    table: Shape | None = None
    obstacles: list[Shape] = field(default_factory=list)
    source: Path | None = None
    hand_mount: np.ndarray = field(default_factory=lambda: np.eye(4))  # root in hand_link

    def world_shapes(self) -> list[Shape]:
        """Table (if any) and runtime obstacles, robot base frame."""
        return ([self.table] if self.table is not None else []) + list(self.obstacles)


def _pose(d: dict, what: str) -> np.ndarray:
    xyz = check_finite(f"{what} xyz", d.get("xyz", [0, 0, 0]))
    rpy = check_finite(f"{what} rpy", d.get("rpy", [0, 0, 0]))
    if xyz.shape != (3,) or rpy.shape != (3,):
        raise InputError(f"{what}: xyz and rpy need 3 numbers each")
    return pose_from_xyz_rpy(xyz, rpy)


def scene_from_dict(d: dict, base_dir: Path | None = None, name: str = "") -> Scene:
    """Build a :class:`Scene` from a parsed scene mapping (see module docstring)."""
    from reachgrasp.errors import ModelError
    from reachgrasp.robots.registry import BUNDLED, resolve_spec

    if not isinstance(d, dict):
        raise InputError("a scene must be a mapping")
    robot = str(d.get("robot", ""))
    if not robot:
        raise InputError(f"scene needs 'robot' (bundled: {', '.join(BUNDLED)}; or a robot "
                         "file .yaml)")
    if robot not in BUNDLED and not robot.lower().endswith((".yaml", ".yml")):
        raise InputError(f"scene robot '{robot}' is not a bundled robot "
                         f"({', '.join(BUNDLED)}) or a robot file (.yaml)")
    try:
        rspec = resolve_spec(robot, base_dir)
    except ModelError as exc:
        raise InputError(f"scene robot: {exc}") from None
    if robot not in BUNDLED:
        robot = str(rspec.source)  # the robot file, absolute
    mount = rspec.hand
    if "hand" not in d and mount is None:
        raise InputError(f"scene needs 'hand': robot '{rspec.name}' names no hand")
    hand = str(d.get("hand", mount.hand if mount else ""))
    if "hand" in d and base_dir is not None and hand.endswith((".yaml", ".yml")) \
            and not Path(hand).is_absolute():
        hand = str(base_dir / hand)  # a hand file next to the scene
    if "hand_link" not in d and mount is None:
        raise InputError(f"scene needs 'hand_link': robot '{rspec.name}' names no hand mount")
    hand_link = str(d.get("hand_link", mount.link if mount else ""))
    hand_mount = mount.pose if mount is not None and "hand_link" not in d else np.eye(4)
    obj = d.get("object")
    if not isinstance(obj, dict) or "spec" not in obj:
        raise InputError("scene needs 'object' with a 'spec' (e.g. ycb:006_mustard_bottle)")
    spec = str(obj["spec"])
    if base_dir is not None and ":" not in spec and (base_dir / spec).is_file():
        spec = str(base_dir / spec)  # a mesh file next to the scene
    reach = str(d.get("reachability") or "")
    if reach.endswith((".reach", ".yaml", ".yml")) and base_dir is not None \
            and not Path(reach).is_absolute():
        reach = str(base_dir / reach)
    table = shape_from_dict(d["table"], base_dir) if d.get("table") else None
    obstacles = [shape_from_dict(o, base_dir) for o in d.get("obstacles") or []]
    for i, o in enumerate(obstacles):
        if not o.name:
            o.name = f"obstacle{i}"
    if table is not None and not table.name:
        table.name = "table"
    scene = Scene(name=str(d.get("name", name)), robot=robot, reachability=reach,
                  hand=hand, hand_link=hand_link, object_spec=spec,
                  object_pose=_pose(obj, "object"), table=table, obstacles=obstacles,
                  source=base_dir, hand_mount=hand_mount)
    _check_object_clear(scene)
    return scene


def _check_object_clear(scene: Scene) -> None:
    """The object's origin and centre must not lie inside the table or an obstacle."""
    p = scene.object_pose[:3, 3]
    for s in scene.obstacles:
        if float(s.signed_distance(p[None])[0]) < 0:
            raise InputError(f"scene '{scene.name}': the object is inside obstacle "
                             f"'{s.name}'")
    if scene.table is not None and float(scene.table.signed_distance(p[None])[0]) < -0.01:
        raise InputError(f"scene '{scene.name}': the object is inside the table")


def load_scene(name_or_path: str) -> Scene:
    """Load a scene file, or a bundled scene by name (``fetch/crowded``)."""
    import yaml

    p = Path(name_or_path)
    if not p.is_file():
        bundled = bundled_scenes()
        if name_or_path in bundled:
            p = bundled[name_or_path]
        else:
            raise InputError(f"scene '{name_or_path}' is neither a file nor a bundled scene "
                             "(see 'reachgrasp scenes')")
    try:
        data = yaml.safe_load(p.read_text())
    except yaml.YAMLError as exc:
        raise InputError(f"cannot parse scene {p}: {str(exc).splitlines()[0]}") from None
    default = f"{p.parent.name}/{p.stem}"
    return scene_from_dict(data, p.parent, name=default)


def bundled_scenes() -> dict[str, Path]:
    """Bundled scene names (``robot/name``) to their files."""
    root = Path(str(resources.files("reachgrasp.workspace") / "scenes"))
    out = {}
    if root.is_dir():
        for f in sorted(root.glob("*/*.yaml")):
            out[f"{f.parent.name}/{f.stem}"] = f
    return out
