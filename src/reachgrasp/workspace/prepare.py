"""A scene made ready for planning: robot, maps (plain and embedded), object, scene checker.

:func:`prepare` turns a :class:`~reachgrasp.workspace.scene.Scene` into everything planning
needs: the robot, its reachability map (plain and with the scene's table and obstacles
embedded), the hand-to-reachability-link transform taken from the robot model, and a
collision checker of the full scene (robot fixtures, table, obstacles, and the target object;
the hand's links are not checked against the scene shapes: the planner's legality test does
that with the real finger posture). Frames: the robot base frame.
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np

from reachgrasp.errors import FileFormatError, InputError
from reachgrasp.geometry.shapes import Mesh
from reachgrasp.grasping.hands import Hand, load_hand
from reachgrasp.grasping.objects import GraspObject, load_object
from reachgrasp.reachability.cache import cached_map
from reachgrasp.reachability.field import ReachabilityField
from reachgrasp.reachability.obstacles import embed_obstacles
from reachgrasp.reachability.storage import ReachabilityMap, load
from reachgrasp.robots.collision import CollisionModel
from reachgrasp.robots.ik import IKSolver
from reachgrasp.robots.registry import Robot, load_robot
from reachgrasp.transforms import invert
from reachgrasp.workspace.scene import Scene

__all__ = ["PreparedScene", "prepare", "hand_to_link"]


@dataclass
class PreparedScene:
    """A scene ready for planning (frames: robot base frame unless stated).

    ``rmap`` is the map as built offline, ``rmap_embedded`` the same with the table and
    obstacles embedded; ``hand_to_link`` the reachability link's pose in the hand root frame
    (4x4); ``collision`` the full-scene checker of the truth IK; ``embed_seconds`` the time
    the embedding took.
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
    _solver: IKSolver | None = None
    _hand: Hand | None = None

    def loaded_hand(self) -> Hand:
        """The scene's hand (loaded once; plans reuse it)."""
        if self._hand is None:
            self._hand = load_hand(self.scene.hand)
        return self._hand

    def solver(self) -> IKSolver:
        """The truth IK in the full scene (built on first use)."""
        if self._solver is None:
            self._solver = IKSolver(self.robot.model, self.collision)
        return self._solver

    def field(self, embed: bool = True) -> ReachabilityField:
        """The reachability field, with the scene embedded (default) or plain."""
        return (self.rmap_embedded if embed else self.rmap).field()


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


def _load_map(scene: Scene, robot: Robot) -> ReachabilityMap:
    if scene.reachability.endswith(".reach"):
        rmap = load(scene.reachability)
    else:  # a preset or grid file, or the robot's default grid
        rmap = cached_map(robot, scene.reachability or None)
    if rmap.robot != robot.name or rmap.model_hash != robot.model.model_hash:
        raise FileFormatError(f"reachability file {scene.reachability} was built for robot "
                              f"'{rmap.robot}' (model {rmap.model_hash[:12]}), not for the "
                              f"scene's '{robot.name}' (model {robot.model.model_hash[:12]})")
    if rmap.spec.link != robot.model.tip:
        raise FileFormatError(f"reachability file is for link '{rmap.spec.link}', the robot's "
                              f"reachability link is '{robot.model.tip}'")
    return rmap


def prepare(scene: Scene, rmap: ReachabilityMap | None = None, margin: float = 0.0,
            arm_rule: bool = True) -> PreparedScene:
    """Load robot, map and object of ``scene``; embed its table and obstacles.

    The table and obstacles are embedded by position (the paper's rule: cells whose link
    position lies inside them, grown by ``margin`` m). With ``arm_rule`` (on by default) every
    cell whose stored arm configuration hits the table or an obstacle is solved again in the
    scene and dropped if the IK finds no collision-free configuration (rule (c) of
    :mod:`reachgrasp.reachability.obstacles`).
    """
    robot = load_robot(scene.robot)
    if rmap is None:
        rmap = _load_map(scene, robot)
    H = hand_to_link(robot, scene.hand_link, scene.hand_mount)
    obj = load_object(scene.object_spec)
    shapes = scene.world_shapes()
    obj_shape = Mesh.from_trimesh(obj.mesh, pose=scene.object_pose, name="object")
    # The hand's contact with the object, table and obstacles is the planner's legality test,
    # done with the real finger posture; the truth IK checks everything else (arm links
    # against the scene, self-collision, the robot's own fixtures).
    last = robot.model.n_frames - 1
    names = ["object"] + [s.name for s in shapes]
    ignore = {frozenset((g.link, f"fixture:{n}")) for g in robot.model.link_geometry
              if g.frame == last for n in names}
    col = robot.collision.with_fixtures(shapes + [obj_shape], ignore=ignore)
    # arm rule against the table and obstacles, not the object: grid nodes near the object put
    # the wrist into it, which would block cells whose in-between grasp poses are fine
    arm = (col, names[1:]) if arm_rule else None
    t = time.perf_counter()
    embedded = rmap
    if shapes:  # table and obstacles by position (the paper's rule), one pass, one SDF
        embedded = embed_obstacles(embedded, shapes, margin=margin, arm=arm)
    embed_s = time.perf_counter() - t
    return PreparedScene(scene, robot, rmap, embedded, H, col, obj, embed_s,
                         arm_rule=bool(arm_rule))
