"""What the scene view shows, as plain data: meshes, poses, grasp states, camera.

:func:`build_view` gathers a scene (robot, object, table, obstacles), a grasp list, an
optional execution run and an optional reachability map into a :class:`SceneView`. The
browser app (:mod:`reachgrasp.viewers.viser_app`) and the headless pictures draw it; nothing
here needs a browser. World frame = the robot base frame (metres, radians); without a scene
(a bare ``plan --object`` result) the world is the object frame and only the hand and object
are shown.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np

from reachgrasp.errors import InputError
from reachgrasp.transforms import invert
from reachgrasp.viewers.meshes import HandMesh, merge_meshes, shape_mesh, transform_points
from reachgrasp.viewers.records import Execution, GraspRecord, GraspSet, infer_object_spec

if TYPE_CHECKING:
    from reachgrasp.reachability.field import ReachabilityField
    from reachgrasp.robots.model import RobotModel

__all__ = ["Part", "RobotView", "SceneView", "build_view", "STATUS_COLORS", "STATUS_TEXT",
           "CAMERA_FOV"]

#: Grasp colour (RGB 0-255) by state; the first state that applies wins (see ``status``).
STATUS_COLORS = {
    "lifted": (30, 170, 60),
    "lift_failed": (200, 40, 190),
    "plan_failed": (130, 60, 30),
    "unreachable": (215, 40, 40),
    "no_closure": (245, 150, 20),
    "good": (40, 110, 235),
}
STATUS_TEXT = {
    "lifted": "executed: the object lifted",
    "lift_failed": "executed: the lift failed",
    "plan_failed": "tried: no arm path found",
    "unreachable": "not reachable by IK",
    "no_closure": "not in force closure",
    "good": "force closure (and reachable by IK, if checked)",
}
ROBOT_COLOR = (175, 178, 188)
OBJECT_COLOR = (110, 200, 165)
TABLE_COLOR = (150, 112, 75)
OBSTACLE_COLOR = (105, 108, 120)
FIXTURE_COLOR = (200, 200, 205)
CAMERA_FOV = float(np.deg2rad(45.0))  # vertical field of view of the view's camera, rad
PRE_GRASP_M = 0.10  # length of the drawn approach, m (the pre-grasp distance of issue 12)


@dataclass
class Part:
    """A rigid mesh: vertices ``(V, 3)`` in its own frame, posed by ``pose`` (4x4, world)."""

    name: str
    vertices: np.ndarray
    faces: np.ndarray
    color: tuple[int, int, int]
    pose: np.ndarray = field(default_factory=lambda: np.eye(4))
    opacity: float | None = None


@dataclass
class RobotView:
    """The robot's link meshes (vertices in link frames) and how to pose them."""

    model: RobotModel
    links: list[Part]
    frames: np.ndarray  # (L,) chain frame of each link
    offsets: np.ndarray  # (L, 4, 4) link frame in its chain frame
    hand_links: set[str]  # links drawn by the grasp hand instead (hidden)
    rest: np.ndarray  # (dof,) configuration shown when a grasp has none
    tip_from_hand: np.ndarray  # (4, 4) reachability link (model tip) in the hand root frame

    def frame_poses(self, q: np.ndarray) -> np.ndarray:
        """Chain frame poses ``(N, n_frames, 4, 4)`` for configurations ``q (N, dof)``.

        Plain numpy (the same chain arrays as :func:`reachgrasp.robots.kinematics.frame_poses`,
        which gives the same poses): the view starts without loading compiled kernels.
        """
        from reachgrasp.transforms import axis_angle_to_matrix

        m = self.model
        Q = np.atleast_2d(np.asarray(q, float))
        F = np.zeros((len(Q), m.n_frames, 4, 4))
        F[:, 0] = np.eye(4)
        for k in range(len(m.origins)):
            v = m.mult[k] * Q[:, int(m.var[k])] + m.offset[k]
            M = np.broadcast_to(np.eye(4), (len(Q), 4, 4)).copy()
            if m.kinds[k] == 0:
                M[:, :3, :3] = axis_angle_to_matrix(m.axes[k], v)
            else:
                M[:, :3, 3] = v[:, None] * m.axes[k]
            F[:, k + 1] = F[:, k] @ m.origins[k] @ M
        return F

    def link_poses(self, q: np.ndarray) -> np.ndarray:
        """World poses ``(L, 4, 4)`` of the links at arm configuration ``q (dof,)``."""
        return self.frame_poses(q)[0][self.frames] @ self.offsets

    def tip_poses(self, q: np.ndarray) -> np.ndarray:
        """Reachability link (model tip) poses ``(N, 4, 4)`` for ``q (N, dof)``."""
        return self.frame_poses(q)[:, -1] @ self.model.tip_offset

    def ordered(self, q, names: list[str]) -> np.ndarray:
        """``q`` given in ``names`` order, reordered to the model's joint order."""
        q = np.asarray(q, float)
        mine = self.model.joint_names
        if not names or list(names) == mine:
            if q.shape[-1] != len(mine):
                raise InputError(f"{q.shape[-1]} joint values for the {len(mine)} joints of "
                                 f"{self.model.name}")
            return q
        missing = [n for n in mine if n not in names]
        if missing:
            raise InputError(f"configuration lacks joint '{missing[0]}' of {self.model.name}")
        idx = [list(names).index(n) for n in mine]
        return q[..., idx]


@dataclass
class SceneView:
    """Everything drawn, world frame (robot base), metres."""

    title: str
    parts: list[Part]  # object, table, obstacles, fixtures
    grasps: list[GraspRecord]
    hand_vertices: np.ndarray  # (N, V, 3) hand mesh per grasp, hand root frame
    hand_faces: np.ndarray  # (F, 3)
    grasp_poses: np.ndarray  # (N, 4, 4) hand root pose per grasp, world
    approach: np.ndarray  # (4, 4) hand approach frame in the hand root frame (z = direction)
    target: np.ndarray  # (3,) the object's centre, world
    bounds_object: np.ndarray  # (2, 3) object's axis-aligned bounds, world
    robot: RobotView | None = None
    execution: Execution | None = None
    field: ReachabilityField | None = None  # robot frame
    floor: bool = True  # draw a ground grid at z = 0

    @property
    def n_grasps(self) -> int:
        return len(self.grasps)

    def status(self, i: int) -> str:
        """State of grasp ``i`` (a key of :data:`STATUS_COLORS`)."""
        g = self.grasps[i]
        a = self.execution.for_grasp(i) if self.execution is not None else None
        if a is not None:
            if a.lift_success is not None:
                return "lifted" if a.lift_success else "lift_failed"
            if not a.planned:
                return "plan_failed"
        if g.ik_reachable is False:
            return "unreachable"
        if not g.force_closure:
            return "no_closure"
        return "good"

    def color(self, i: int) -> tuple[int, int, int]:
        return STATUS_COLORS[self.status(i)]

    def arm_q(self, i: int | None) -> tuple[np.ndarray, bool]:
        """Arm configuration shown for grasp ``i`` (model joint order) and whether it is the
        grasp's own IK solution (False: the rest configuration)."""
        if self.robot is None:
            raise InputError("this view has no robot")
        if i is None or not (0 <= i < self.n_grasps) or self.grasps[i].q is None:
            return self.robot.rest, False
        g = self.grasps[i]
        return self.robot.ordered(g.q, g.joint_names), True

    def arm_path(self, i: int) -> np.ndarray | None:
        """The planned arm path ``(K, dof)`` (model joint order) of grasp ``i``, if executed."""
        if self.robot is None or self.execution is None:
            return None
        a = self.execution.for_grasp(i)
        if a is None or a.path is None or len(a.path) == 0:
            return None
        return self.robot.ordered(a.path, a.joint_names)

    def hand_path(self, i: int) -> np.ndarray | None:
        """Hand root positions ``(K, 3)`` along grasp ``i``'s planned arm path."""
        path = self.arm_path(i)
        if path is None or self.robot is None:
            return None
        T = self.robot.tip_poses(path) @ invert(self.robot.tip_from_hand)
        return T[:, :3, 3]

    def approach_line(self, i: int) -> np.ndarray:
        """``(2, 3)``: the pre-grasp point (``PRE_GRASP_M`` back along the approach) and the
        approach point of grasp ``i``, world."""
        T = self.grasp_poses[i] @ self.approach
        p, d = T[:3, 3], T[:3, 2]
        return np.stack([p - PRE_GRASP_M * d, p])

    def slice_points(self, i: int | None, step: float = 0.02, half: float = 0.5
                     ) -> tuple[np.ndarray, np.ndarray]:
        """A horizontal slice of the reachability field through grasp ``i``'s reachability
        link pose L (or the object centre), at that link orientation, within ``half`` m of L
        in x and y (inside the grid), every ``step`` m: points ``(P, 3)`` and their SDF values
        ``(P,)`` (grid cells; > 0 reachable)."""
        if self.field is None or self.robot is None:
            raise InputError("this view has no reachability map")
        spec = self.field.spec
        if i is not None and 0 <= i < self.n_grasps:
            L = self.grasp_poses[i] @ self.robot.tip_from_hand
        else:
            L = np.eye(4)
            L[:3, 3] = self.target
        ax = spec.axes()  # cell centres; the slice spans them, up to ``half`` m around L
        lo = [max(a[0], L[k, 3] - half) for k, a in enumerate(ax[:2])]
        hi = [min(a[-1], L[k, 3] + half) for k, a in enumerate(ax[:2])]
        xs, ys = (np.linspace(a, b, max(2, int(round((b - a) / step)) + 1))
                  for a, b in zip(lo, hi, strict=True))
        X, Y = np.meshgrid(xs, ys, indexing="ij")
        P = np.stack([X.ravel(), Y.ravel(), np.full(X.size, L[2, 3])], axis=1)
        T = np.broadcast_to(L, (len(P), 4, 4)).copy()
        T[:, :3, 3] = P
        return P, np.asarray(self.field.value(T), float)

    def camera(self, fov: float = CAMERA_FOV) -> tuple[np.ndarray, np.ndarray]:
        """(eye, look_at), world: aimed between the object and the middle of what is shown
        (the object, the hands, and the robot at every grasp's configuration), far enough
        back that all of it fits a vertical field of view ``fov`` (rad). The camera looks
        from the robot's right-front side and from above."""
        parts = [_corners(*self.bounds_object)]
        for i in range(min(self.n_grasps, 100)):
            parts.append(transform_points(self.grasp_poses[i], self.hand_vertices[i]))
        if self.robot is not None:
            Q = np.array([self.arm_q(i)[0] for i in range(min(self.n_grasps, 100))]
                         or [self.robot.rest])
            F = self.robot.frame_poses(Q)[:, self.robot.frames] @ self.robot.offsets
            parts.append(F[..., :3, 3].reshape(-1, 3))
        pts = np.concatenate(parts)
        mid = 0.5 * (pts.min(axis=0) + pts.max(axis=0))
        look = 0.5 * (mid + self.target)
        r = max(float(np.linalg.norm(pts - look, axis=1).max()), 0.15)
        if self.robot is None:
            d = np.array([0.55, -0.65, 0.52])
        else:
            u = self.target[:2].copy()
            n = float(np.linalg.norm(u))
            u = u / n if n > 1e-6 else np.array([1.0, 0.0])
            side = np.array([u[1], -u[0]])  # the robot's right, facing the object
            d = np.concatenate([1.2 * side + 0.9 * u, [0.8]])
        d /= np.linalg.norm(d)
        return look + d * (1.05 * r / np.sin(0.5 * fov)), look


def _corners(lo: np.ndarray, hi: np.ndarray) -> np.ndarray:
    """The 8 corners ``(8, 3)`` of the box ``lo``..``hi``."""
    return np.array([[x, y, z] for x in (lo[0], hi[0]) for y in (lo[1], hi[1])
                     for z in (lo[2], hi[2])])


def _world_bounds(T: np.ndarray, lo: np.ndarray, hi: np.ndarray) -> np.ndarray:
    """Axis-aligned bounds ``(2, 3)`` of the box ``lo``..``hi`` posed by ``T``."""
    w = transform_points(T, _corners(lo, hi))
    return np.stack([w.min(axis=0), w.max(axis=0)])


def _rest(model) -> np.ndarray:
    return np.clip(np.zeros(model.dof), model.lower, model.upper)


def _robot_view(scene, robot) -> RobotView:
    m = robot.model
    last = m.n_frames - 1
    k_h, off_h = m.frame_of(scene.hand_link)
    if k_h != last:
        raise InputError(f"hand link '{scene.hand_link}' does not move with '{m.tip}'")
    links, frames, offsets, hand_links = [], [], [], set()
    for g in m.link_geometry:
        if g.frame == last and g.link != m.tip:
            hand_links.add(g.link)  # the grasp's own hand is drawn instead
            continue
        v, f = merge_meshes([shape_mesh(s) for s in g.shapes])
        links.append(Part(f"/robot/{g.link}", v.astype(np.float32), f.astype(np.uint32),
                          ROBOT_COLOR))
        frames.append(g.frame)
        offsets.append(g.offset)
    mount = getattr(scene, "hand_mount", np.eye(4))
    return RobotView(m, links, np.asarray(frames, np.int64), np.asarray(offsets), hand_links,
                     _rest(m), invert(off_h @ mount) @ m.tip_offset)


def _world_parts(scene, robot) -> tuple[list[Part], bool]:
    """Table, obstacles and the robot's fixtures (a large floor is drawn as a grid)."""
    from reachgrasp.geometry.shapes import shape_from_dict

    parts = []
    if scene.table is not None:
        v, f = shape_mesh(scene.table)
        parts.append(Part("/world/table", v, f, TABLE_COLOR))
    for i, s in enumerate(scene.obstacles):
        v, f = shape_mesh(s)
        parts.append(Part(f"/world/obstacles/{s.name or f'obstacle{i}'}", v, f, OBSTACLE_COLOR))
    floor = False
    spec = robot.spec if robot is not None else None
    for i, d in enumerate(spec.fixtures if spec is not None else ()):
        s = shape_from_dict(d)
        lo, hi = s.bounds()
        if hi[2] <= 1e-6 and min(hi[:2] - lo[:2]) > 3.0:
            floor = True  # a ground plane: drawn as a grid
            continue
        v, f = shape_mesh(s)
        tall = hi[2] - lo[2] > 0.5  # walls would hide the scene from the camera
        parts.append(Part(f"/world/fixtures/{s.name or f'fixture{i}'}", v, f, FIXTURE_COLOR,
                          opacity=0.1 if tall else None))
    return parts, floor


def _load_field(map_src, scene, model):
    from reachgrasp.errors import FileFormatError
    from reachgrasp.reachability.storage import load

    src = str(map_src)
    if src.endswith(".reach") or "/" in src:
        rmap = load(src)
    else:
        from reachgrasp.reachability.cache import cached_map

        rmap = cached_map(scene.robot, src or None)
    if rmap.robot and rmap.robot != model.name:
        raise FileFormatError(f"map {src} is for robot '{rmap.robot}', not '{model.name}'")
    if rmap.spec.link != model.tip:
        raise FileFormatError(f"map {src} is for link '{rmap.spec.link}', the robot's "
                              f"reachability link is '{model.tip}'")
    return rmap.field()


def _same_robot(grasps: GraspSet, loaded) -> None:
    """Refuse grasps planned for another robot: by model hash when the grasps file records
    one, else by robot name (never by the scene's robot path)."""
    m = loaded.model
    if grasps.robot_model:
        if grasps.robot_model != m.model_hash:
            raise InputError(f"the grasps were planned for another model of robot "
                             f"'{grasps.robot or '?'}' than the scene's '{m.name}' (its "
                             "URDF, SRDF, limits or defaults differ)")
    elif grasps.robot and grasps.robot != m.name:
        raise InputError(f"the grasps are for robot '{grasps.robot}', the scene's is "
                         f"'{m.name}'")


def build_view(scene=None, grasps: GraspSet | None = None, execution: Execution | None = None,
               reach_map=None, object_spec: str | None = None) -> SceneView:
    """Gather what the view shows.

    ``scene``: a :class:`~reachgrasp.workspace.scene.Scene` (or None for a bare grasp list);
    ``grasps``: a :class:`GraspSet`; ``execution``: an :class:`Execution`; ``reach_map``: a
    ``.reach`` path or a grid preset of the scene's robot; ``object_spec`` overrides the
    object of a bare grasp list (whose file names the object but not its spec).
    """
    from reachgrasp.grasping.hands import load_hand
    from reachgrasp.grasping.objects import load_object

    if scene is None and grasps is None:
        raise InputError("the view needs a scene or a grasps file")
    if scene is None and (execution is not None or reach_map is not None):
        raise InputError("--execution and --map need a scene")
    if scene is not None and grasps is not None:
        if grasps.scene and grasps.scene != scene.name:
            raise InputError(f"the grasps were planned in scene '{grasps.scene}', not "
                             f"'{scene.name}'")
    glist = list(grasps.grasps) if grasps is not None else []
    hand_name = (grasps.hand if grasps is not None and grasps.hand else None) or \
        (scene.hand if scene is not None else None)
    if scene is not None and grasps is not None and grasps.hand and grasps.hand != scene.hand:
        raise InputError(f"the grasps are for hand '{grasps.hand}', the scene's is "
                         f"'{scene.hand}'")
    if scene is not None:
        spec, obj_pose = scene.object_spec, np.asarray(scene.object_pose, float)
    else:
        if grasps is None:
            raise InputError("the view needs a scene or a grasps file")
        spec = object_spec or grasps.object_spec or infer_object_spec(grasps.object_name)
        if spec is None:
            raise InputError(f"cannot tell the object '{grasps.object_name}' of the grasps "
                             "file: give --object SPEC (or --scene)")
        obj_pose = np.eye(4)
    obj = load_object(spec, pitch=0.01)  # the viewer needs the mesh, not a fine SDF
    ov = np.asarray(obj.mesh.vertices, float)
    lo, hi = ov.min(axis=0), ov.max(axis=0)
    centre = transform_points(obj_pose, 0.5 * (lo + hi)[None])[0]
    parts = [Part("/object", ov.astype(np.float32), np.asarray(obj.mesh.faces, np.uint32),
                  OBJECT_COLOR, pose=obj_pose)]
    robot, floor = None, False
    if scene is not None:
        from reachgrasp.robots.registry import load_robot

        loaded = load_robot(scene.robot)
        if grasps is not None:
            _same_robot(grasps, loaded)
        robot = _robot_view(scene, loaded)
        world, floor = _world_parts(scene, loaded)
        parts += world
    if hand_name is None:
        raise InputError("the view needs a hand: give a grasps file or a scene")
    hand = load_hand(hand_name)
    hm = HandMesh(hand)
    nj = len(hand.joints)
    J = np.zeros((len(glist), nj))
    poses = np.zeros((len(glist), 4, 4))
    for k, g in enumerate(glist):
        if len(g.joints) not in (0, nj):
            raise InputError(f"grasp {k} has {len(g.joints)} hand joints; hand "
                             f"'{hand.name}' has {nj}")
        if len(g.joints):
            J[k] = g.joints
        if g.pose_world is not None:
            poses[k] = g.pose_world
        else:
            poses[k] = obj_pose @ g.pose_object
    verts = hm.grasp_vertices(J) if len(glist) else np.zeros((0, len(hm.local), 3))
    fld = None
    if reach_map is not None:
        if robot is None:
            raise InputError("--map needs a scene (the map's robot)")
        fld = _load_field(reach_map, scene, robot.model)
    obj_name = grasps.object_name if grasps is not None else ""
    title = scene.name if scene is not None else f"{hand.name} on {obj_name or spec}"
    return SceneView(title=title, parts=parts, grasps=glist,
                     hand_vertices=verts.astype(np.float32),
                     hand_faces=hm.faces.astype(np.uint32), grasp_poses=poses,
                     approach=np.asarray(hand.approach, float), target=centre,
                     bounds_object=_world_bounds(obj_pose, lo, hi), robot=robot,
                     execution=execution, field=fld, floor=floor)
