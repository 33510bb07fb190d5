"""Reachability-aware planning in a scene, and the truth check of every grasp by real IK.

:func:`prepare` turns a :class:`~reachgrasp.grasping.scene.Scene` into everything planning
needs: the robot, its reachability map (plain and with the scene's table and obstacles
embedded), the hand-to-reachability-link transform taken from the robot model, and a
collision checker of the full scene (robot fixtures, table, obstacles, and the target object;
the hand's links are not checked against the scene shapes: the planner's legality test does
that with the real finger posture).

:func:`verify` runs the collision-aware IK for the reachability link of each grasp, seeded
from the stored joint solution of the nearest map cell; this, never the map, decides
``ik_reachable``.
"""

from __future__ import annotations

import dataclasses
import time
from dataclasses import dataclass

import numpy as np

from reachgrasp.errors import FileFormatError, InputError
from reachgrasp.grasping.scene import Scene
from reachgrasp.reachability.field import ReachabilityField
from reachgrasp.reachability.storage import ReachabilityMap
from reachgrasp.robots.collision import CollisionModel
from reachgrasp.robots.geometry import Mesh, Shape
from reachgrasp.robots.ik import IKResult, IKSolver
from reachgrasp.robots.registry import Robot, load_robot
from reachgrasp.transforms import invert, pose_to_xyz_rpy

__all__ = ["PreparedScene", "prepare", "verify", "plan_scene", "hand_to_link", "result_dict"]


@dataclass
class PreparedScene:
    """A scene ready for planning (frames: robot base frame unless stated)."""

    scene: Scene
    robot: Robot
    rmap: ReachabilityMap  # as built offline
    rmap_embedded: ReachabilityMap  # table + obstacles embedded
    hand_to_link: np.ndarray  # reachability link pose in the hand root frame
    collision: CollisionModel  # full scene checker for the truth IK
    obj: object  # GraspObject
    embed_seconds: float
    solver: IKSolver | None = None  # truth IK in the full scene, built on first use
    hand: object = None  # the scene's Hand, loaded on first use
    arm_rule: bool = True  # obstacles also embedded where the stored arm configurations hit

    def loaded_hand(self):
        """The scene's hand (loaded once; plans reuse it)."""
        if self.hand is None:
            from reachgrasp.grasping.hands import load_hand

            self.hand = load_hand(self.scene.hand)
        return self.hand

    def field(self, embed: bool = True) -> ReachabilityField:
        return (self.rmap_embedded if embed else self.rmap).field()


def hand_to_link(robot: Robot, hand_link: str) -> np.ndarray:
    """Pose of the reachability link (the model tip) in the frame of ``hand_link`` (4x4)."""
    m = robot.model
    k_h, off_h = m.frame_of(hand_link)
    k_t = m.n_frames - 1
    if k_h != k_t:
        raise InputError(f"hand link '{hand_link}' does not move rigidly with the "
                         f"reachability link '{m.tip}'")
    return invert(off_h) @ m.tip_offset


def _load_map(scene: Scene, robot: Robot) -> ReachabilityMap:
    from reachgrasp.reachability.cache import cached_map
    from reachgrasp.reachability.storage import load

    if scene.reachability.endswith(".reach"):
        rmap = load(scene.reachability)
    else:
        rmap = cached_map(scene.robot, scene.reachability)
    if rmap.robot != robot.name or rmap.model_hash != robot.model.model_hash:
        raise FileFormatError(f"reachability file {scene.reachability} was built for robot "
                              f"'{rmap.robot}' (model {rmap.model_hash[:12]}), not for the "
                              f"scene's '{robot.name}' (model {robot.model.model_hash[:12]})")
    if rmap.spec.link != robot.model.tip:
        raise FileFormatError(f"reachability file is for link '{rmap.spec.link}', the robot's "
                              f"reachability link is '{robot.model.tip}'")
    return rmap


def _object_shape(scene: Scene, obj) -> Shape:
    shape = Mesh.from_trimesh(obj.mesh, pose=scene.object_pose, name="object")
    return shape


def prepare(scene: Scene, rmap: ReachabilityMap | None = None, margin: float = 0.0,
            hand_rule: bool = False, arm_rule: bool = True) -> PreparedScene:
    """Load robot, map and object of ``scene``; embed its table and obstacles.

    The table and obstacles are embedded by position (the paper's rule: cells whose link
    position lies inside them, grown by ``margin``); with ``hand_rule`` the obstacles also
    block every pose where the hand's open geometry would hit them (stricter; on the coarse
    paper grids it blocks good grasps too, so it is off by default). With ``arm_rule`` (on by
    default) every cell whose stored arm configuration hits the table or an obstacle is solved
    again in the scene and dropped if the IK finds no collision-free configuration (rule (c)
    of :mod:`reachgrasp.reachability.obstacles`).
    """
    from reachgrasp.grasping.objects import load_object
    from reachgrasp.reachability.obstacles import embed_obstacles

    robot = load_robot(scene.robot)
    if rmap is None:
        rmap = _load_map(scene, robot)
    H = hand_to_link(robot, scene.hand_link)
    obj = load_object(scene.object_spec)
    shapes = scene.world_shapes()
    obj_shape = _object_shape(scene, obj)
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
    if scene.obstacles and hand_rule:
        # The paper's rule for the table: positions inside it are unreachable. Hand-table
        # contact is the planner's legality test (with the real finger posture).
        if scene.table is not None:
            embedded = embed_obstacles(embedded, [scene.table], margin=margin)
        # Our rule for runtime obstacles: also every (position, orientation) where the hand
        # (the robot's own hand geometry, its covering spheres) would hit the obstacle.
        hand_links = [g.link for g in robot.model.link_geometry if g.frame == last]
        frames, centres, radii = robot.collision.spheres_of(hand_links)
        # spheres live in the last chain frame; express them in the reachability link frame
        Tinv = invert(robot.model.tip_offset)
        c_link = centres @ Tinv[:3, :3].T + Tinv[:3, 3]
        embedded = embed_obstacles(embedded, scene.obstacles, margin=margin,
                                   hand=(c_link, radii - robot.collision.margin), arm=arm)
    elif shapes:
        # table and obstacles by position (the paper's rule), one pass, one SDF
        embedded = embed_obstacles(embedded, shapes, margin=margin, arm=arm)
    embed_s = time.perf_counter() - t
    return PreparedScene(scene, robot, rmap, embedded, H, col, obj, embed_s,
                         arm_rule=bool(arm_rule))


def verify(ps: PreparedScene, link_poses: np.ndarray, seed: int = 0) -> IKResult:
    """Collision-aware IK in the full scene for reachability-link poses ``(N, 4, 4)``."""
    T = np.asarray(link_poses, float).reshape(-1, 4, 4)
    spec = ps.rmap.spec
    seeds = np.full((len(T), ps.robot.model.dof), np.nan)
    if len(T):
        idx = spec.nearest_index(pose_to_xyz_rpy(T))
        for i, k in enumerate(np.atleast_1d(idx)):
            q = ps.rmap.joint_solution(int(k))
            if q is not None:
                seeds[i] = q
    if ps.solver is None:
        ps.solver = IKSolver(ps.robot.model, ps.collision)
    return ps.solver.solve(T, seeds=seeds, seed=seed)


def plan_scene(ps: PreparedScene, energy: str = "reachability", embed: bool = True,
               steps: int = 10000, seed: int = 0, config=None, energy_options: dict | None =
               None, select: str = "energy"):
    """Plan grasps in the scene and attach the truth check to each grasp.

    ``select="energy"`` returns the planner's grasps (for the reachability energy those inside
    the map's reachable region first, then force closure, then energy), the paper's method.
    ``select="verified"`` asks the planner for twice as many grasps, runs the truth IK on all
    of them and returns the IK-reachable ones first (then force closure,
    then energy): the same annealing, with the IK check moved before the selection.

    Returns the planner's :class:`~reachgrasp.grasping.results.PlanResult`;
    ``extras["truth"][i]`` holds grasp i's ``pose_robot`` (reachability link pose, robot
    frame, nested lists), ``sdf`` (field value), ``ik_reachable`` and ``q`` (or None);
    ``extras`` also hold the timings. :func:`result_dict` merges them into the JSON form.
    """
    from reachgrasp.grasping.energies import get_energy
    from reachgrasp.grasping.energies.reachability import ReachabilityEnergy
    from reachgrasp.grasping.planner import GraspPlanner, PlannerConfig

    field = ps.field(embed)
    opts = dict(energy_options or {})
    if energy in ("reachability", "sa_ours"):
        en = ReachabilityEnergy(field=field, hand_to_link=ps.hand_to_link, **opts)
    else:
        en = get_energy(energy, **opts)
    Tinv = invert(ps.scene.object_pose)
    obstacles = [dataclasses.replace(s, pose=Tinv @ s.pose) for s in ps.scene.world_shapes()]
    if select not in ("energy", "verified"):
        raise InputError(f"unknown selection '{select}' (energy or verified)")
    cfg = config or PlannerConfig(steps=steps, seed=seed)
    cfg = dataclasses.replace(cfg, steps=steps, seed=seed)
    want = cfg.best_size
    if select == "verified":
        cfg = dataclasses.replace(cfg, best_size=2 * want,
                                  candidates=max(cfg.candidates, 2 * want))
    planner = GraspPlanner(ps.loaded_hand(), ps.obj, en, obstacles=obstacles,
                           object_pose_world=ps.scene.object_pose, config=cfg)
    res = planner.plan()
    t = time.perf_counter()
    link = np.array([g.pose_world @ ps.hand_to_link for g in res.grasps]).reshape(-1, 4, 4)
    sdf_plain = field.value(link) if len(link) else np.zeros(0)
    ik = verify(ps, link, seed=seed)
    if select == "verified":
        order = sorted(range(len(res.grasps)), key=lambda i: (
            not ik.success[i], not res.grasps[i].force_closure, res.grasps[i].energy))[:want]
        res.grasps = [res.grasps[i] for i in order]
        link, sdf_plain = link[order], sdf_plain[order]
        ik = IKResult(ik.success[order], ik.q[order], ik.position_error[order],
                      ik.rotation_error[order], ik.attempts[order])
    verify_s = time.perf_counter() - t
    truth = []
    for i in range(len(res.grasps)):
        truth.append({"pose_robot": link[i].tolist(), "sdf": float(sdf_plain[i]),
                      "ik_reachable": bool(ik.success[i]),
                      "q": [float(v) for v in ik.q[i]] if ik.success[i] else None})
    res.extras["truth"] = truth
    res.extras.update(verify_seconds=verify_s, embed_seconds=ps.embed_seconds,
                      joint_names=ps.robot.model.joint_names,
                      reachable_fraction=float(np.mean(ik.success)) if len(link) else 0.0,
                      scene=ps.scene.name, embedded=bool(embed), selection=select,
                      arm_rule=bool(embed and ps.arm_rule))
    return res


def result_dict(res, ps: PreparedScene) -> dict:
    """JSON form of a scene planning result: the planner's fields plus, per grasp,
    ``pose_robot``, ``sdf``, ``ik_reachable``, ``q`` and ``joint_names``."""
    d = res.to_dict()
    truth = d.pop("truth", None) or res.extras.get("truth", [])
    names = ps.robot.model.joint_names
    for g, t in zip(d["grasps"], truth, strict=True):
        g.update(t)
        g["joint_names"] = names
    d["scene"] = ps.scene.name
    d["selection"] = res.extras.get("selection", "energy")
    d["arm_rule"] = res.extras.get("arm_rule", False)
    d["robot"] = ps.robot.name
    d["reachability_link"] = ps.robot.model.tip
    d["object_pose_robot"] = ps.scene.object_pose.tolist()
    return d
