"""A scene made ready for planning: robot, maps (plain and embedded), object, scene checker.

:func:`prepare` turns a :class:`~reachgrasp.workspace.scene.Scene` into everything planning
needs: the robot, its reachability map (plain and with the scene's table and obstacles
embedded), the hand-to-reachability-link transform taken from the robot model, and a
collision checker of the full scene (robot fixtures, table, obstacles, and the target object;
the hand's links are not checked against the scene shapes: the planner's legality test does
that with the real finger posture). Frames: the robot base frame.

The embedding (:class:`~reachgrasp.reachability.embedding.SceneEmbedding`) applies the
paper's position rule and our arm rule: a cell stays reachable only with one of its stored
arm configurations checked free of the table and obstacles. A prepared scene follows its
obstacles: :meth:`PreparedScene.add_obstacle`, :meth:`~PreparedScene.move_obstacle` and
:meth:`~PreparedScene.remove_obstacle` update only the affected part of the embedded map and
its SDF, with the same result as preparing the changed scene anew. Robots, maps and hands
are loaded once per process (:mod:`reachgrasp.workspace.resources`).
"""

from __future__ import annotations

import dataclasses
import threading
import time
from dataclasses import dataclass, field

import numpy as np

from reachgrasp.errors import FileFormatError, InputError
from reachgrasp.geometry.shapes import Shape
from reachgrasp.grasping.hands import Hand
from reachgrasp.grasping.objects import GraspObject, load_object
from reachgrasp.reachability.embedding import EmbeddingUpdate, SceneEmbedding
from reachgrasp.reachability.field import ReachabilityField
from reachgrasp.reachability.storage import ReachabilityMap
from reachgrasp.robots.collision import CollisionModel
from reachgrasp.robots.ik import IKSolver
from reachgrasp.robots.registry import Robot
from reachgrasp.transforms import invert
from reachgrasp.workspace import resources
from reachgrasp.workspace.consistency import check_base_clear
from reachgrasp.workspace.scene import (
    Scene,
    check_object_clear,
    check_object_in_workspace,
)

__all__ = ["PreparedScene", "prepare", "hand_to_link", "check_scene_base"]


@dataclass
class PreparedScene:
    """A scene ready for planning (frames: robot base frame unless stated).

    ``rmap`` is the map as built offline, ``rmap_embedded`` the same with the table and
    obstacles embedded; ``hand_to_link`` the reachability link's pose in the hand root frame
    (4x4); ``collision`` the full-scene checker of the truth IK; ``embed_seconds`` the time
    the embedding took; ``embedding`` the live embedding that obstacle updates change.
    """

    scene: Scene
    robot: Robot
    rmap: ReachabilityMap
    rmap_embedded: ReachabilityMap
    hand_to_link: np.ndarray
    collision: CollisionModel
    obj: GraspObject
    embed_seconds: float
    arm_rule: bool = True
    embedding: SceneEmbedding | None = None
    _solver: IKSolver | None = None
    _hand: Hand | None = None
    _lock: threading.RLock = field(default_factory=threading.RLock, repr=False)

    def loaded_hand(self) -> Hand:
        """The scene's hand (loaded once per process)."""
        if self._hand is None:
            self._hand = resources.hand(self.scene.hand)
        return self._hand

    def solver(self) -> IKSolver:
        """The truth IK in the full scene (built on first use)."""
        with self._lock:
            if self._solver is None:
                self._solver = IKSolver(self.robot.model, self.collision)
            return self._solver

    def field(self, embed: bool = True) -> ReachabilityField:
        """The reachability field, with the scene embedded (default) or plain."""
        return (self.rmap_embedded if embed else self.rmap).field()

    def copy(self) -> PreparedScene:
        """A copy whose obstacle updates leave this one untouched (maps, robot, object and
        hand are shared, read-only)."""
        emb = self.embedding.copy() if self.embedding is not None else None
        return dataclasses.replace(self, embedding=emb, _solver=None,
                                   _lock=threading.RLock())

    # ------------------------------------------------------------------ scene updates
    def add_obstacle(self, obstacle: Shape) -> EmbeddingUpdate:
        """Add an obstacle (a named shape, robot base frame) to the scene."""
        return self.update_obstacles(add=[obstacle])

    def move_obstacle(self, name: str, pose: np.ndarray) -> EmbeddingUpdate:
        """Give obstacle ``name`` the pose ``pose`` (4x4, robot base frame)."""
        T = np.asarray(pose, dtype=float)
        if T.shape != (4, 4) or not np.all(np.isfinite(T)):
            raise InputError("an obstacle pose must be a finite 4x4 matrix")
        old = self._obstacle(name)
        return self.update_obstacles(remove=[name], add=[dataclasses.replace(old, pose=T)])

    def remove_obstacle(self, name: str) -> EmbeddingUpdate:
        """Remove obstacle ``name`` from the scene."""
        return self.update_obstacles(remove=[name])

    def _obstacle(self, name: str) -> Shape:
        for o in self.scene.obstacles:
            if o.name == name:
                return o
        known = ", ".join(o.name for o in self.scene.obstacles) or "none"
        raise InputError(f"no obstacle named '{name}' in the scene (known: {known})")

    def update_obstacles(self, remove: list[str] = (),  # type: ignore[assignment]
                         add: list[Shape] = ()) -> EmbeddingUpdate:  # type: ignore[assignment]
        """Remove the obstacles named ``remove`` and add ``add`` (the table stays); the
        embedded map, its SDF, the scene checker and the scene follow."""
        with self._lock:
            for n in remove:
                self._obstacle(n)
            add = list(add)
            for i, o in enumerate(add):
                if not isinstance(o, Shape):
                    raise InputError(f"obstacles must be shapes, got {type(o).__name__}")
                if not o.name:
                    add[i] = dataclasses.replace(o, name=f"obstacle{len(self.scene.obstacles) + i}")
            kept = [o for o in self.scene.obstacles if o.name not in set(remove)]
            names = [o.name for o in kept + add]
            if self.scene.table is not None:
                names.append(self.scene.table.name)
            if len(set(names)) != len(names):
                raise InputError("obstacle names must be unique in a scene")
            scene = dataclasses.replace(self.scene, obstacles=kept + add)
            # the rest was checked before
            check_object_clear(scene, self.obj, only=add)
            check_base_clear(self.robot, add, scene.name)
            if self.embedding is None:
                raise InputError("this prepared scene has no embedding to update")
            up = self.embedding.update(remove=list(remove), add=add)
            self.scene = scene
            self.rmap_embedded = self.embedding.rmap
            self.collision = _scene_checker(self.robot, scene, self.obj)
            self._solver = None
            return up


def hand_to_link(robot: Robot, hand_link: str, mount: np.ndarray | None = None) -> np.ndarray:
    """Pose of the reachability link (the model tip) in the hand root frame (4x4); the hand
    root is ``mount`` (4x4, default identity) in the frame of robot link ``hand_link``."""
    m = robot.model
    k_h, off_h = m.frame_of(hand_link)
    k_t = m.n_frames - 1
    if k_h != k_t:
        raise InputError(f"hand link '{hand_link}' does not move rigidly with the "
                         f"reachability link '{m.tip}'")
    root = off_h if mount is None else off_h @ mount
    return invert(root) @ m.tip_offset


def _scene_checker(robot: Robot, scene: Scene, obj: GraspObject) -> CollisionModel:
    """The full-scene checker: the robot with its fixtures, the table, obstacles and object;
    the hand's links (last chain frame) are not checked against the scene shapes."""
    shapes = scene.world_shapes()
    obj_shape = obj.shape(scene.object_pose, "object")
    last = robot.model.n_frames - 1
    names = ["object"] + [s.name for s in shapes]
    ignore = {frozenset((g.link, f"fixture:{n}")) for g in robot.model.link_geometry
              if g.frame == last for n in names}
    return robot.collision.with_fixtures(shapes + [obj_shape], ignore=ignore)


def check_scene_base(robot: Robot, scene: Scene) -> None:
    """Refuse a scene whose table or obstacles overlap a link fixed to the robot's base
    (:mod:`reachgrasp.workspace.consistency`)."""
    what = {scene.table.name: "the table"} if scene.table is not None else {}
    check_base_clear(robot, scene.world_shapes(), scene.name, what)


def prepare(scene: Scene, rmap: ReachabilityMap | None = None, margin: float = 0.0,
            arm_rule: bool = True) -> PreparedScene:
    """Load robot, map and object of ``scene``; embed its table and obstacles.

    The table and obstacles are embedded by position (the paper's rule: cells whose link
    position lies inside them, grown by ``margin`` m). With ``arm_rule`` (on by default) a
    cell stays reachable only if one of its stored arm configurations (the first found at
    build time, then its alternatives, in that order) misses the table and the obstacles; it
    keeps the first such one (:mod:`reachgrasp.reachability.embedding`). ``rmap`` (default:
    the scene's own map, from the cache) replaces the scene's map.

    Example::

        import reachgrasp as rg

        scene = rg.load_scene("fetch/crowded")
        ps = rg.prepare(scene, rg.load_map("fetch", grid="test-coarse"))   # a small map
        ps.embed_seconds, ps.rmap_embedded.n_reachable   # s; cells left by the obstacles
    """
    if scene.base is not None:
        raise InputError(f"scene '{scene.name}' has a free base (frame: world): plan it with "
                         "base placement ('reachgrasp plan --scene', POST /base, "
                         "reachgrasp.workspace.base_placement.place_base)")
    robot = resources.robot(scene.robot)
    if rmap is None:
        rmap = resources.reach_map(scene.robot, scene.reachability)
    elif rmap.robot != robot.name or rmap.model_hash != robot.model.model_hash:
        raise FileFormatError(f"the map was built for robot '{rmap.robot}', not for the "
                              f"scene's '{robot.name}'")
    H = hand_to_link(robot, scene.hand_link, scene.hand_mount)
    check_object_in_workspace(scene, rmap.spec)
    check_scene_base(robot, scene)
    obj = load_object(scene.object_spec)
    check_object_clear(scene, obj, robot.fixtures)
    # The hand's contact with the object, table and obstacles is the planner's legality test,
    # done with the real finger posture; the truth IK checks everything else (arm links
    # against the scene, self-collision, the robot's own fixtures).
    col = _scene_checker(robot, scene, obj)
    # arm rule against the table and obstacles, not the object: grid nodes near the object put
    # the wrist into it, which would block cells whose in-between grasp poses are fine
    arm = resources.arm_index(scene.robot, rmap) if arm_rule else None  # once per map
    sdf0 = resources.sdf_state(rmap)  # once per map
    t = time.perf_counter()
    emb = SceneEmbedding(rmap, scene.world_shapes(), margin=margin, arm=arm, sdf=sdf0)
    embed_s = time.perf_counter() - t
    return PreparedScene(scene, robot, rmap, emb.rmap, H, col, obj, embed_s,
                         arm_rule=bool(arm_rule), embedding=emb)
