"""Everything motion planning needs from a prepared scene, built once per scene.

:func:`motion_scene` turns a :class:`~reachgrasp.workspace.prepare.PreparedScene` into
a :class:`MotionScene`: one collision model, the hand's surface, IK solvers and the start
configuration.

The collision model is the robot's own (:class:`~reachgrasp.robots.collision.CollisionModel`,
covering spheres grown by its margin): self-collision, the robot's fixtures, the scene's
table and runtime obstacles, and the target object (its mesh, by its oriented bounding box)
against every moving link, the hand links included at the opening the robot holds them (the
bundled robots carry their hand in the URDF, fingers open). Only the hand links against the
target object are left to an exact test instead: points on the hand's surface looked up in
the object's signed-distance grid. The hand's surface is, for a grasp that gives its
pre-grasp DOF values (``pregrasp_dofs`` of grasps.json), the scene's hand description at that
opening; otherwise the robot's own hand links. Three checkers differ only in the hand-object
clearance they demand:

* ``free`` (start to pre-grasp): at least ``object_clearance``;
* ``approach`` (pre-grasp to the last approach step): no contact;
* ``arrive`` (the last approach step): contact allowed, at most ``end_penetration`` deep.

Frames: robot base frame, metres; configurations in ``model.joint_names`` order.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from reachgrasp.errors import InputError
from reachgrasp.geometry.shapes import Mesh
from reachgrasp.grasping.hands import surface_points
from reachgrasp.motion.config import MotionConfig
from reachgrasp.motion.validity import Checker, HandSurface, bounding_groups
from reachgrasp.robots.collision import CollisionModel
from reachgrasp.robots.ik import IKSettings, IKSolver
from reachgrasp.transforms import invert
from reachgrasp.workspace.prepare import PreparedScene

__all__ = ["MotionScene", "Checkers", "HandParts", "motion_scene", "hand_links"]

OBJECT = "object"


@dataclass(frozen=True)
class Checkers:
    """The three checkers of one hand surface (see module docstring)."""

    free: Checker
    approach: Checker
    arrive: Checker


@dataclass
class MotionScene:
    """A prepared scene with the motion planner's models (see module docstring)."""

    prepared: PreparedScene
    config: MotionConfig
    start: np.ndarray  # (dof,) start configuration
    start_name: str
    collision: CollisionModel  # everything but hand vs target object
    robot_hand: Checkers  # checkers with the robot's own hand links as the hand surface
    goal_ik: IKSolver  # collision-aware IK against ``collision`` (pre-grasp goals)
    track_ik: IKSolver  # seed-only IK without collision checks (approach waypoints)
    approach_dir: np.ndarray  # (3,) approach direction in the hand root frame (unit)
    hand_offset: np.ndarray  # (4, 4) hand root frame in the chain's last frame
    hand_parts: HandParts  # the hand description's links (points in link frames)
    # the collision model's fixtures but the target: the robot's collision model carries
    # its own hand links at their opening, the hand description at another opening is
    # checked against these
    obstacles: tuple = ()

    @property
    def model(self):
        return self.prepared.robot.model

    @property
    def hand_to_link(self) -> np.ndarray:
        return self.prepared.hand_to_link

    def opened(self, hand_dofs: np.ndarray, t: float) -> np.ndarray:
        """Hand DOF values moved the fraction ``t`` from ``hand_dofs`` toward fully open
        (every closing DOF at the limit opposite its closing direction; held DOFs kept)."""
        hand = self.prepared.loaded_hand()
        d = np.asarray(hand_dofs, dtype=float).reshape(-1)
        c = np.asarray(hand.dof_closing, dtype=float)
        lim = np.asarray(hand.dof_limits, dtype=float)
        if d.shape != c.shape:
            raise InputError(f"hand '{hand.name}' needs {len(c)} pre-grasp DOF values, got "
                             f"{d.size}")
        full = np.where(c > 0, lim[:, 0], np.where(c < 0, lim[:, 1], d))
        return d + float(t) * (full - d)

    def checkers(self, hand_dofs: np.ndarray | None = None) -> Checkers:
        """Checkers with the hand description at ``hand_dofs`` (its DOF values), or with the
        robot's own hand links when None."""
        if hand_dofs is None:
            return self.robot_hand
        poses = _description_poses(self.prepared.loaded_hand(), hand_dofs, self.hand_offset)
        surf = self.hand_parts.placed(poses, self.prepared, self.obstacles,
                                      self.config.obstacle_clearance)
        return _checkers(self.robot_hand.free, surf, self.config)


def start_contact(ms: MotionScene, hand_dofs: np.ndarray | None) -> str:
    """``"LINK with SHAPE"``: a hand link (of the hand description at ``hand_dofs``, or the
    robot's own hand links when None) that the start configuration puts inside or within
    the obstacle clearance of a scene shape or the target object; ``""`` when none does."""
    from reachgrasp.robots.kinematics import frame_poses

    F = frame_poses(ms.model, ms.start)[-1]
    shapes = list(ms.obstacles) + [_object_shape(ms.prepared)]
    if hand_dofs is None:
        parts = [(g.link, F @ g.offset, surface_points(s, ms.config.hand_spacing))
                 for g in ms.model.link_geometry if g.frame == ms.model.n_frames - 1
                 for s in g.shapes]
    else:
        hand = ms.prepared.loaded_hand()
        poses = F @ _description_poses(hand, hand_dofs, ms.hand_offset)
        parts = [(lk.name, T, lk.points) for lk, T in zip(hand.links, poses, strict=True)]
    for name, T, P in parts:
        if not len(P):
            continue
        W = np.asarray(P, float) @ T[:3, :3].T + T[:3, 3]
        for s in shapes:
            clear = 0.0 if s.name == OBJECT else ms.config.obstacle_clearance
            if float(s.signed_distance(W).min()) < clear:
                return f"{name} with {s.name}"
    return ""


def hand_links(model) -> list[str]:
    """Links rigidly carried by the chain's last frame: the hand (and the wrist link)."""
    last = model.n_frames - 1
    return [g.link for g in model.link_geometry if g.frame == last]


def _clusters(P: np.ndarray, size: int = 48) -> list[np.ndarray]:
    """``P (N, 3)`` split at the median of its longest side until no part exceeds ``size``."""
    if len(P) <= size:
        return [P]
    ax = int(np.argmax(P.max(axis=0) - P.min(axis=0)))
    o = np.argsort(P[:, ax], kind="stable")
    h = len(P) // 2
    return _clusters(P[o[:h]], size) + _clusters(P[o[h:]], size)


@dataclass(frozen=True)
class HandParts:
    """Surface points of the hand's rigid parts, each in its own frame, in small groups:
    per part ``points (n, 3)``, ``starts`` of its groups, their bounding ``centres`` and
    ``radii`` (m)."""

    points: list[np.ndarray]
    starts: list[np.ndarray]
    centres: list[np.ndarray]
    radii: list[np.ndarray]

    @classmethod
    def from_points(cls, parts: list[np.ndarray]) -> HandParts:
        P, S, C, R = [], [], [], []
        for part in parts:
            groups = _clusters(np.asarray(part, float).reshape(-1, 3)) if len(part) else []
            st = np.cumsum([0] + [len(g) for g in groups]).astype(np.int64)
            pts = np.vstack(groups) if groups else np.zeros((0, 3))
            c, r = bounding_groups(pts, np.zeros(len(pts)), st)
            P.append(pts)
            S.append(st)
            C.append(c)
            R.append(r)
        return cls(P, S, C, R)

    def placed(self, poses: np.ndarray, ps: PreparedScene, obstacles: tuple = (),
               clearance: float = 0.0) -> HandSurface:
        """The parts at ``poses (parts, 4, 4)`` (in the last chain frame), against the scene's
        target object and the ``obstacles`` (shapes, base frame; kept ``clearance`` m
        from)."""
        pts, st, cs, rs = [], [0], [], []
        n = 0
        for P, S, C, R, T in zip(self.points, self.starts, self.centres, self.radii, poses,
                                 strict=True):
            pts.append(P @ T[:3, :3].T + T[:3, 3])
            cs.append(C @ T[:3, :3].T + T[:3, 3])
            rs.append(R)
            st += list(S[1:] + n)
            n += len(P)
        sdf = ps.obj.distance_grid
        return HandSurface(np.vstack(pts), np.array(st, dtype=np.int64), np.vstack(cs),
                           np.concatenate(rs), invert(ps.scene.object_pose),
                           np.asarray(sdf.lo, float), float(sdf.pitch),
                           np.asarray(sdf.values, float), tuple(obstacles), float(clearance))


def _robot_parts(model, spacing: float) -> HandParts:
    """The robot's own hand links' shapes, points in the last chain frame."""
    last = model.n_frames - 1
    parts = []
    for g in model.link_geometry:
        if g.frame == last:
            for shp in g.shapes:
                p = surface_points(shp, spacing)  # link frame
                parts.append(p @ g.offset[:3, :3].T + g.offset[:3, 3])
    return HandParts.from_points(parts)


def _description_poses(hand, dofs, hand_offset: np.ndarray) -> np.ndarray:
    """Poses ``(links, 4, 4)`` of the hand description's links in the last chain frame."""
    d = np.asarray(dofs, dtype=float).reshape(-1)
    if d.shape != (hand.n_dofs,) or not np.all(np.isfinite(d)):
        raise InputError(f"hand '{hand.name}' needs {hand.n_dofs} finite pre-grasp DOF values, "
                         f"got {d.size}")
    return hand_offset @ hand.link_poses(np.eye(4), hand.joint_values(d))


def _checkers(base: Checker, surf: HandSurface, cfg: MotionConfig) -> Checkers:
    return Checkers(base.with_hand(surf, cfg.object_clearance),
                    base.with_hand(surf, 0.0), base.with_hand(surf, -cfg.end_penetration))


def _object_shape(ps: PreparedScene) -> Mesh:
    return ps.obj.shape(ps.scene.object_pose, OBJECT)


def motion_scene(ps: PreparedScene, config: MotionConfig | None = None,
                 start: np.ndarray | None = None) -> MotionScene:
    """Build the models of ``ps`` and check the start configuration.

    ``start`` defaults to the robot's named ready pose. A start in collision raises
    :class:`~reachgrasp.errors.InputError` naming a colliding pair.
    """
    cfg = config or MotionConfig()
    robot = ps.robot
    model = robot.model
    shapes = ps.scene.world_shapes() + [_object_shape(ps)]
    hand_obj = {frozenset((ln, f"fixture:{OBJECT}")) for ln in hand_links(model)}
    col = robot.collision.with_fixtures(shapes, ignore=hand_obj)
    own = _robot_parts(model, cfg.hand_spacing)
    robot_hand = _checkers(Checker(col), own.placed(np.repeat(np.eye(4)[None], len(own.points),
                                                              axis=0), ps), cfg)
    if start is None:
        q0, name = robot.ready_configuration(), "ready"
    else:
        q0, name = np.asarray(start, dtype=float).reshape(-1), "given"
        if q0.shape != (model.dof,) or not np.all(np.isfinite(q0)):
            raise InputError(f"start configuration needs {model.dof} finite joint values "
                             f"({', '.join(model.joint_names)})")
    if not model.within_limits(q0):
        raise InputError(f"{name} start configuration of '{robot.name}' is outside the joint "
                         "limits")
    if not robot_hand.free.valid(q0):
        full = robot.collision.with_fixtures(shapes)
        pairs = sorted(tuple(sorted(p)) for p in full.colliding_pairs(q0))
        what = " - ".join(pairs[0]) if pairs else f"hand within {cfg.object_clearance} m of " \
                                                  "the object"
        raise InputError(f"{name} start configuration of '{robot.name}' is in collision in "
                         f"scene '{ps.scene.name}': {what}"
                         + (f" (and {len(pairs) - 1} more pairs)" if len(pairs) > 1 else ""))
    goal_ik = IKSolver(model, col, IKSettings(collision_restarts=cfg.goal_collision_restarts))
    track_ik = IKSolver(model, None, IKSettings(restarts=0, collision_restarts=0,
                                                check_collision=False,
                                                workspace_prefilter=False))
    hand = ps.loaded_hand()
    d = np.asarray(hand.approach[:3, 2], float)
    _, off_h = model.frame_of(ps.scene.hand_link)
    mount = np.asarray(ps.scene.hand_mount, float)
    if not np.array_equal(mount, np.eye(4)):  # the hand root, as in hand_to_link
        off_h = off_h @ mount
    parts = HandParts.from_points([lk.points for lk in hand.links])
    ms = MotionScene(ps, cfg, q0, name, col, robot_hand, goal_ik, track_ik,
                     d / np.linalg.norm(d), np.asarray(off_h, float), parts,
                     tuple(f for f in col.fixtures if f.name != OBJECT))
    _warm_up(ms)
    return ms


def _warm_up(ms: MotionScene) -> None:
    """Run every compiled kernel once, so that compiling (or loading) them is never counted
    against an attempt's time limit."""
    from reachgrasp.motion.approach import approach_paths
    from reachgrasp.motion.rrt import _lib
    from reachgrasp.robots.kinematics import forward_kinematics

    _lib()
    q = ms.start
    T = forward_kinematics(ms.model, q)
    ms.goal_ik.solve(T[None], seeds=q[None])
    ch = ms.robot_hand
    ch.free.valid(q[None])
    ch.free.valid_one(np.ascontiguousarray(q))
    ch.free.segment_valid(q, q, ms.config.check_step)
    ch.free.hand_pose_valid(T[None] @ invert(ms.model.tip_offset))
    approach_paths(ms, ch, T, T, q[None])
