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

A mobile robot (its robot file has ``mobile``) may be given a free base instead: with
``frame: world`` the object, table and obstacles are in the world frame, and ``base`` says
where the base may stand (base origin on the floor, x and y in m; yaw in rad, ``free`` or
``[lo, hi]``); :mod:`reachgrasp.workspace.base_placement` chooses it::

    frame: world
    base: {region: {x: [-1.5, 2.0], y: [-0.6, 3.0]}, yaw: free}

Unknown keys are an error that names them.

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

__all__ = ["Scene", "BaseRegion", "load_scene", "bundled_scenes", "SCENE_KEYS"]

#: the keys of a scene file (module docstring)
SCENE_KEYS = ("name", "robot", "reachability", "hand", "hand_link", "object", "table",
              "obstacles", "frame", "base")
_OBJECT_KEYS = ("spec", "xyz", "rpy")


@dataclass(frozen=True)
class BaseRegion:
    """Where a mobile base may stand: its origin in ``x`` and ``y`` (m, world frame, lo and
    hi) and its yaw in ``yaw`` (rad, lo and hi; ``None``: free)."""

    x: tuple[float, float]
    y: tuple[float, float]
    yaw: tuple[float, float] | None = None

    def to_dict(self) -> dict:
        return {"region": {"x": list(self.x), "y": list(self.y)},
                "yaw": "free" if self.yaw is None else list(self.yaw)}


@dataclass
class Scene:
    """A grasping scene; ``object_pose`` and all shapes are in the robot base frame, or with
    ``frame == "world"`` in the world frame, the base free in ``base`` (a mobile robot)."""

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
    frame: str = "robot"
    base: BaseRegion | None = None

    def world_shapes(self) -> list[Shape]:
        """Table (if any) and runtime obstacles, robot base frame."""
        return ([self.table] if self.table is not None else []) + list(self.obstacles)


def _pose(d: dict, what: str) -> np.ndarray:
    xyz = check_finite(f"{what} xyz", d.get("xyz", [0, 0, 0]))
    rpy = check_finite(f"{what} rpy", d.get("rpy", [0, 0, 0]))
    if xyz.shape != (3,) or rpy.shape != (3,):
        raise InputError(f"{what}: xyz and rpy need 3 numbers each")
    return pose_from_xyz_rpy(xyz, rpy)


def _unknown(d: dict, known: tuple[str, ...], what: str) -> None:
    extra = [str(k) for k in d if k not in known]
    if extra:
        raise InputError(f"{what}: unknown keys: {', '.join(sorted(extra))} (known: "
                         f"{', '.join(known)})")


def _interval(v, what: str, lo_max: float | None = None) -> tuple[float, float]:
    ok = isinstance(v, (list, tuple)) and len(v) == 2 and all(
        isinstance(x, (int, float)) and not isinstance(x, bool) for x in v)
    if not ok or not all(np.isfinite(v)) or not v[0] <= v[1]:
        raise InputError(f"{what} must be [lo, hi] with finite lo <= hi, got {v!r}")
    if lo_max is not None and v[1] - v[0] > lo_max:
        raise InputError(f"{what} spans more than {lo_max:.4g} (use 'free'), got {v!r}")
    return float(v[0]), float(v[1])


def _base_region(d, rspec) -> BaseRegion:
    """The scene's ``base`` (see module docstring) for a robot of spec ``rspec``."""
    if rspec.mobile is None:
        raise InputError(f"scene 'base': robot '{rspec.name}' is fixed-base (its robot file "
                         "has no 'mobile'), so its base cannot be placed")
    if not isinstance(d, dict):
        raise InputError(f"scene 'base' must be a mapping {{region: {{x, y}}, yaw}}, got {d!r}")
    _unknown(d, ("region", "yaw"), "scene 'base'")
    reg = d.get("region")
    if not isinstance(reg, dict) or "x" not in reg or "y" not in reg:
        raise InputError("scene 'base' needs 'region: {x: [lo, hi], y: [lo, hi]}' (m)")
    _unknown(reg, ("x", "y"), "scene 'base' region")
    x = _interval(reg["x"], "scene base region 'x'")
    y = _interval(reg["y"], "scene base region 'y'")
    yaw_v = d.get("yaw", "free")
    yaw = None if yaw_v == "free" else _interval(yaw_v, "scene base 'yaw'", 2 * np.pi)
    return BaseRegion(x, y, yaw)


def scene_from_dict(d: dict, base_dir: Path | None = None, name: str = "") -> Scene:
    """Build a :class:`Scene` from a parsed scene mapping (see module docstring)."""
    from reachgrasp.errors import ModelError
    from reachgrasp.robots.registry import BUNDLED, resolve_spec

    if not isinstance(d, dict):
        raise InputError("a scene must be a mapping")
    _unknown(d, SCENE_KEYS, "scene")
    frame = d.get("frame", "robot")
    if frame not in ("robot", "world"):
        raise InputError(f"scene 'frame' must be 'robot' or 'world', got {frame!r}")
    for key in ("name", "robot", "reachability", "hand", "hand_link"):
        if key in d and not isinstance(d[key], str):
            raise InputError(f"scene '{key}' must be a string, got {d[key]!r}")
    if d.get("obstacles") is not None and not isinstance(d["obstacles"], list):
        raise InputError("scene 'obstacles' must be a list of shapes")
    if d.get("table") is not None and not isinstance(d["table"], dict):
        raise InputError("scene 'table' must be a shape mapping")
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
    region = _base_region(d["base"], rspec) if "base" in d else None
    if (frame == "world") != (region is not None):
        raise InputError("a scene with 'frame: world' needs 'base' (where the robot may "
                         "stand), and 'base' needs 'frame: world'")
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
    _unknown(obj, _OBJECT_KEYS, "scene 'object'")
    if not isinstance(obj["spec"], str) or not obj["spec"]:
        raise InputError(f"scene object 'spec' must be a string, got {obj['spec']!r}")
    spec = obj["spec"]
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
                  source=base_dir, hand_mount=hand_mount, frame=str(frame),
                  base=region)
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


#: How deep (m) the object may reach into an obstacle or the table and still be "clear":
#: meshes resting on a table touch it, and the distance grids are sampled at 3 mm.
CLEAR_TOLERANCE = 0.005


#: How far (m) the object may lie outside the box of the map's grid positions: about the
#: longest hand's reach from the reachability link to a grasped surface.
WORKSPACE_MARGIN = 0.5


def check_object_in_workspace(scene: Scene, spec, margin: float = WORKSPACE_MARGIN) -> None:
    """Refuse a scene whose object origin lies more than ``margin`` m outside the box of
    the reachability grid's positions (``spec``, a GridSpec): no grasp there can be
    reachable, and planning would return none without saying why."""
    p = scene.object_pose[:3, 3]
    lo, hi = spec.mins[:3], spec.maxs[:3]
    if np.any(p < lo - margin) or np.any(p > hi + margin):
        box = ", ".join(f"{a} {lo[i]:g}..{hi[i]:g}" for i, a in enumerate("xyz"))
        raise InputError(f"scene '{scene.name}': the object at "
                         f"{' '.join(f'{v:.3g}' for v in p)} m is outside the reachability "
                         f"map's workspace ({box} m, +{margin:g} m)")


def object_probes(obj, tolerance: float = CLEAR_TOLERANCE) -> tuple[np.ndarray, np.ndarray]:
    """The points :func:`check_object_clear` tests, in the object frame (m): its vertices
    and 2,000 surface samples, and its distance-grid nodes more than ``tolerance`` inside.
    Computed once per object and tolerance (read-only arrays, kept on the object)."""
    cache = obj.__dict__.setdefault("_probe_cache", {})
    key = float(tolerance)
    if key not in cache:
        surface = np.vstack([np.asarray(obj.vertices, float), obj.surface_samples])
        g = obj.distance_grid
        deep = g.lo + g.pitch * np.argwhere(g.values < -tolerance)
        for a in (surface, deep):
            a.flags.writeable = False
        cache[key] = (surface, deep)
    return cache[key]


def check_object_clear(scene: Scene, obj, fixtures: list[Shape] | None = None,
                       tolerance: float = CLEAR_TOLERANCE, only: list[Shape] | None = None
                       ) -> None:
    """Refuse a scene whose object (a loaded :class:`GraspObject` of ``scene.object_spec``)
    overlaps the table, an obstacle or one of the robot's ``fixtures`` (base frame) by more
    than ``tolerance`` m; with ``only``, just those shapes of the scene (the ones an update
    adds) are checked.

    Both ways: the object's vertices and surface samples against each shape's signed
    distance, and the object's distance-grid nodes more than ``tolerance`` inside it against
    each shape (a small obstacle inside a large object); the points are
    :func:`object_probes`, computed once per object.
    """
    T = scene.object_pose
    surface, deep = object_probes(obj, tolerance)
    shapes = [(s, "the table" if s is scene.table else f"obstacle '{s.name}'")
              for s in (scene.world_shapes() if only is None else only)]
    if only is None:
        shapes += [(f, f"the robot's fixture '{f.name}'") for f in fixtures or []]
    for s, what in shapes:
        for pts in (surface, deep):
            if not len(pts):
                continue
            d = s.signed_distance(pts @ T[:3, :3].T + T[:3, 3])
            depth = -float(d.min()) if pts is surface else (np.inf if d.min() < 0 else 0.0)
            if depth > tolerance:
                how = (f"by {1000 * depth:.0f} mm" if np.isfinite(depth)
                       else f"by more than {1000 * tolerance:g} mm")
                raise InputError(f"scene '{scene.name}': the object overlaps {what} {how} "
                                 "(check their poses and sizes)")


def load_scene(name_or_path: str) -> Scene:
    """Load a scene file, or a bundled scene by name (``fetch/crowded``); poses in the
    robot base frame (metres, radians).

    Example::

        import reachgrasp as rg

        scene = rg.load_scene("fetch/crowded")       # `reachgrasp scenes` lists the bundled
        scene.robot, scene.hand, scene.object_spec   # 'fetch', 'fetch_gripper', 'cylinder:...'
        [s.name for s in scene.obstacles]            # the runtime obstacles
    """
    from reachgrasp.fileio import read_yaml

    p = Path(name_or_path)
    if not p.is_file():
        bundled = bundled_scenes()
        if name_or_path in bundled:
            p = bundled[name_or_path]
        else:
            raise InputError(f"scene '{name_or_path}' is neither a file nor a bundled scene "
                             "(see 'reachgrasp scenes')")
    data = read_yaml(p, "scene")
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
