"""Where a mobile robot should stand to grasp the object, chosen with the grasps.

A world-frame scene with a free base (``frame: world``, ``base: {region, yaw}``, see
:mod:`reachgrasp.workspace.scene`) is solved in three steps:

1. **Inverse reachability** (:mod:`reachgrasp.workspace.inverse_reach`): hand poses around
   the object (world frame) are scored at every base pose of a grid over the region (x, y
   every ``step`` m, ``yaws`` yaws) by the plain map's SDF: moving the base changes only
   the x, y and yaw of the link poses in the base frame. A base pose's score is the sum of
   the positive SDF values (how many hand poses it reaches, and how deep).
2. **Footprint**: the base stands only where its footprint (a disc of the robot file's
   ``mobile.footprint`` radius, up to the top of the links fixed to the base, plus
   ``clearance``) is clear of the table and every obstacle, and where the robot in its
   ready pose is clear of them (its own collision model: base, torso, head, arm).
3. **Grasps at the base**: the best base poses, kept at least ``separation`` m or
   ``yaw_separation`` rad apart, are tried in order. At each the scene is transformed into
   the base frame (:func:`scene_at`) and the fixed-base pipeline runs (``prepare`` with the
   embedding and the arm rule in that frame, ``plan_scene`` with the truth IK of the full
   robot), until one gives a useful grasp. The useful grasps found are then checked by the
   same IK from the other base poses kept.

The base poses are returned ranked: the one planned at first, then the others by how many
of its useful grasps they reach and how deep (mean SDF). Every grasp of a base pose
carries ``base_pose_world`` (4x4, base in the world), ``pose_world`` (hand root in the
world), ``pose_robot`` (reachability link in that base's frame), ``q`` and
``joint_names``. Metres and radians throughout.
"""

from __future__ import annotations

import dataclasses
import time
from dataclasses import dataclass, field

import numpy as np

from reachgrasp.errors import InputError
from reachgrasp.geometry.shapes import Shape
from reachgrasp.grasping.objects import load_object
from reachgrasp.grasping.planner import PlannerConfig
from reachgrasp.reachability.storage import ReachabilityMap
from reachgrasp.robots.registry import Robot
from reachgrasp.transforms import invert
from reachgrasp.workspace import resources
from reachgrasp.workspace.inverse_reach import hand_candidates, inverse_scores
from reachgrasp.workspace.planning import Acceptance, plan_scene, selection_defaults
from reachgrasp.workspace.prepare import PreparedScene, hand_to_link, prepare
from reachgrasp.workspace.results import ScenePlanResult
from reachgrasp.workspace.scene import Scene
from reachgrasp.workspace.verify import verify

__all__ = ["PlacementConfig", "BasePose", "BaseMap", "BasePlacement", "place_base",
           "base_map", "scene_at", "base_pose", "footprint_of", "footprint_free", "region_error"]


@dataclass(frozen=True)
class PlacementConfig:
    """Settings of the search (m, rad): the base grid's ``step`` and number of ``yaws``
    over the yaw range, the footprint ``clearance``, how many distinct base poses to keep
    (``poses``) and how far apart (``separation`` m or ``yaw_separation`` rad), how many
    of them to plan at before giving up (``tries``)."""

    step: float = 0.05
    yaws: int = 16
    clearance: float = 0.03
    poses: int = 5
    separation: float = 0.3
    yaw_separation: float = np.pi / 3
    tries: int = 4

    def __post_init__(self) -> None:
        if not (0.005 <= self.step <= 1.0):
            raise InputError(f"base grid step must be in [0.005, 1] m, got {self.step}")
        if not (1 <= self.yaws <= 360) or not (1 <= self.poses <= 100) or \
                not (1 <= self.tries <= 100):
            raise InputError("yaws, poses and tries must be positive (yaws <= 360, poses and "
                             "tries <= 100)")
        if not (0 <= self.clearance < 1):
            raise InputError(f"footprint clearance must be in [0, 1) m, got {self.clearance}")


def base_pose(x: float, y: float, yaw: float) -> np.ndarray:
    """The base's pose in the world (4x4): origin at (x, y, 0), turned by ``yaw`` about z."""
    c, s = np.cos(yaw), np.sin(yaw)
    T = np.eye(4)
    T[:2, :2] = [[c, -s], [s, c]]
    T[0, 3], T[1, 3] = x, y
    return T


def scene_at(scene: Scene, B: np.ndarray) -> Scene:
    """The world-frame ``scene`` as a fixed-base scene seen from base pose ``B`` (4x4, world
    frame): object, table and obstacles in the base frame."""
    Binv = invert(np.asarray(B, float))

    def moved(s: Shape) -> Shape:
        return dataclasses.replace(s, pose=Binv @ s.pose)

    return dataclasses.replace(
        scene, object_pose=Binv @ scene.object_pose,
        table=None if scene.table is None else moved(scene.table),
        obstacles=[moved(o) for o in scene.obstacles], frame="robot", base=None)


def footprint_of(robot: Robot) -> tuple[float, float]:
    """The base's footprint: the radius (m) of its disc about the base origin (the robot
    file's ``mobile.footprint``, else the links fixed to the base, in xy) and its height (m,
    the top of those links)."""
    m = robot.model
    radius, top = 0.0, 0.0
    for g in m.link_geometry:
        if g.frame != 0:
            continue
        for s in g.shapes:
            b = dataclasses.replace(s, pose=g.offset @ s.pose).bounds()  # base frame
            radius = max(radius, float(np.hypot(np.abs(b[:, 0]).max(),
                                                np.abs(b[:, 1]).max())))
            top = max(top, float(b[1, 2]))
    mobile = robot.spec.mobile if robot.spec is not None else None
    if mobile is not None and mobile.footprint is not None:
        radius = mobile.footprint
    return radius, max(top, 0.05)


def footprint_free(shapes: list[Shape], positions: np.ndarray, radius: float,
                   height: float) -> np.ndarray:
    """Whether the footprint (a disc of ``radius`` m about each base position, ``(M, 2)``
    world frame, from the floor up to ``height`` m) is clear of every shape: the disc's
    centre must lie more than ``radius`` from the shape at the bottom, middle and top of the
    heights both span (exact for shapes whose horizontal section does not change with
    height, such as upright boxes and cylinders; the robot's links are checked at the
    chosen base poses with its own collision model)."""
    P = np.asarray(positions, float).reshape(-1, 2)
    free = np.ones(len(P), dtype=bool)
    for s in shapes:
        b = s.bounds()
        lo, hi = max(b[0, 2], 0.0), min(b[1, 2], height)
        if hi < lo:
            continue  # above the base (or below the floor)
        near = ((P[:, 0] > b[0, 0] - radius) & (P[:, 0] < b[1, 0] + radius)
                & (P[:, 1] > b[0, 1] - radius) & (P[:, 1] < b[1, 1] + radius) & free)
        if not near.any():
            continue
        Pn = P[near]
        ok = np.ones(len(Pn), dtype=bool)
        for z in np.unique([lo, 0.5 * (lo + hi), hi]):
            pts = np.column_stack([Pn, np.full(len(Pn), z)])
            ok &= s.signed_distance(pts) > radius
        free[near] = ok
    return free


@dataclass
class BaseMap:
    """The inverse-reachability floor map of a scene (world frame): base positions
    ``xs (nx,)``, ``ys (ny,)`` (m), ``yaws (J,)`` (rad); per cell and yaw the ``score``
    (sum of the positive SDF values of the hand candidates, ``(nx, ny, J)``, -inf where the
    footprint is not free) and the number ``reached`` of candidates with a positive value;
    ``free (nx, ny)`` where the footprint is clear; ``inside_table (nx, ny)`` where the base
    origin lies over the table; ``candidates`` the number of hand poses scored."""

    xs: np.ndarray
    ys: np.ndarray
    yaws: np.ndarray
    score: np.ndarray
    reached: np.ndarray
    free: np.ndarray
    inside_table: np.ndarray
    candidates: int
    seconds: float

    def best_yaw(self) -> tuple[np.ndarray, np.ndarray]:
        """Per cell the best score over yaw ``(nx, ny)`` (-inf: not free) and its yaw."""
        j = np.argmax(self.score, axis=2)
        best = np.take_along_axis(self.score, j[..., None], axis=2)[..., 0]
        return best, self.yaws[j]

    def ranked(self, n: int, separation: float, yaw_separation: float
               ) -> list[tuple[float, float, float, float]]:
        """Up to ``n`` base poses ``(x, y, yaw, score)`` with a positive score, best first,
        each at least ``separation`` m or ``yaw_separation`` rad from those before."""
        flat = self.score.ravel()
        order = np.argsort(-flat, kind="stable")
        out: list[tuple[float, float, float, float]] = []
        nx, ny, J = self.score.shape
        for f in order:
            if not flat[f] > 0 or len(out) >= n:
                break
            i, rest = divmod(int(f), ny * J)
            j, k = divmod(rest, J)
            x, y, yaw = float(self.xs[i]), float(self.ys[j]), float(self.yaws[k])
            if all(np.hypot(x - a, y - b) >= separation
                   or abs(np.angle(np.exp(1j * (yaw - c)))) >= yaw_separation
                   for a, b, c, _ in out):
                out.append((x, y, yaw, float(flat[f])))
        return out


def _yaw_samples(scene: Scene, n: int) -> np.ndarray:
    assert scene.base is not None
    if scene.base.yaw is None:
        return -np.pi + 2 * np.pi * np.arange(n) / n
    lo, hi = scene.base.yaw
    return np.array([0.5 * (lo + hi)]) if n == 1 or hi == lo else np.linspace(lo, hi, n)


def _grid(lo: float, hi: float, step: float) -> np.ndarray:
    n = max(1, int(np.floor((hi - lo) / step + 1e-9)) + 1)
    xs = lo + step * np.arange(n)
    return xs + 0.5 * ((hi - lo) - (xs[-1] - lo))  # centred in the interval


def base_map(scene: Scene, config: PlacementConfig | None = None,
             rmap: ReachabilityMap | None = None) -> BaseMap:
    """The inverse-reachability floor map of a world-frame ``scene`` with a free base (see
    the module docstring, steps 1 and 2); the plain map of the scene (``rmap`` if given)."""
    cfg = config or PlacementConfig()
    if scene.base is None:
        raise InputError(f"scene '{scene.name}' has a fixed base (no 'base' region)")
    t0 = time.perf_counter()
    robot = resources.robot(scene.robot)
    if rmap is None:
        rmap = resources.reach_map(scene.robot, scene.reachability)
    reg = scene.base
    xs, ys = _grid(*reg.x, cfg.step), _grid(*reg.y, cfg.step)
    yaws = _yaw_samples(scene, cfg.yaws)
    X, Y = np.meshgrid(xs, ys, indexing="ij")
    P = np.column_stack([X.ravel(), Y.ravel()])
    shapes = scene.world_shapes()
    radius, height = footprint_of(robot)
    free = footprint_free(shapes, P, radius + cfg.clearance, height)
    inside = np.zeros(len(P), dtype=bool)
    if scene.table is not None:
        b = scene.table.bounds()
        inside = (P[:, 0] > b[0, 0]) & (P[:, 0] < b[1, 0]) & (P[:, 1] > b[0, 1]) & \
                 (P[:, 1] < b[1, 1])
    obj = load_object(scene.object_spec)
    hand = resources.hand(scene.hand)
    H = hand_to_link(robot, scene.hand_link, scene.hand_mount)
    cand = hand_candidates(scene.object_pose, obj.bounds, hand.approach, H, shapes)
    score = np.full((len(P), len(yaws)), -np.inf)
    reached = np.zeros((len(P), len(yaws)), dtype=np.int64)
    if free.any():
        s_sum, s_n, _ = inverse_scores(rmap.field(), cand.link, P[free], yaws)
        score[free] = s_sum
        reached[free] = s_n
    shape = (len(xs), len(ys))
    return BaseMap(xs, ys, yaws, score.reshape(*shape, len(yaws)),
                   reached.reshape(*shape, len(yaws)), free.reshape(shape),
                   inside.reshape(shape), len(cand), time.perf_counter() - t0)


@dataclass
class BasePose:
    """One base pose: ``pose_world`` (4x4, base in the world), ``x``, ``y`` (m), ``yaw``
    (rad); ``score`` its inverse-reachability score; ``n_useful`` how many useful grasps it
    reaches by the truth IK and ``depth`` their mean SDF (plain map, cell units);
    ``planned`` whether the grasps were planned here; ``grasps`` the useful grasps it
    reaches (dicts of grasps.json, see the module docstring)."""

    pose_world: np.ndarray
    x: float
    y: float
    yaw: float
    score: float
    n_useful: int = 0
    depth: float = 0.0
    planned: bool = False
    grasps: list[dict] = field(default_factory=list)

    def to_dict(self) -> dict:
        return {"base_pose_world": np.asarray(self.pose_world).tolist(), "x": self.x,
                "y": self.y, "yaw": self.yaw, "score": self.score, "n_useful": self.n_useful,
                "depth": self.depth, "planned": self.planned, "grasps": self.grasps}


@dataclass
class BasePlacement:
    """The result: ``poses`` ranked (module docstring); ``plan`` the grasps planned at
    ``poses[0]`` (base frame) and ``prepared`` that base's prepared scene; ``map`` the floor
    map; ``tried`` how many base poses were planned at; ``seconds`` per step."""

    scene: str
    robot: str
    poses: list[BasePose]
    plan: ScenePlanResult
    prepared: PreparedScene
    map: BaseMap
    tried: int
    seconds: dict[str, float]

    @property
    def best(self) -> BasePose:
        return self.poses[0]

    def to_dict(self) -> dict:
        """The planned grasps.json (grasps of the chosen base, world poses added) with
        ``base_poses`` (ranked) and the search's fields."""
        d = self.plan.to_dict()
        d["grasps"] = _world_grasps(self.plan, self.best.pose_world, d["grasps"])
        d.update(frame="world", base_pose_world=np.asarray(self.best.pose_world).tolist(),
                 base_poses=[p.to_dict() for p in self.poses], base_tried=self.tried,
                 base_candidates=self.map.candidates, base_seconds=dict(self.seconds))
        return d

    def write_json(self, path) -> None:
        from reachgrasp.grasping.results import write_json_atomic

        write_json_atomic(path, self.to_dict())


def _world_grasps(res: ScenePlanResult, B: np.ndarray, rows: list[dict]) -> list[dict]:
    """grasps.json rows of ``res`` (planned at base ``B``) with world poses: ``pose_world``
    the hand root in the world, ``pose_base`` the hand root in the base frame."""
    out = []
    for g, row in zip(res.grasps, rows, strict=True):
        row = dict(row)
        row["pose_base"] = row["pose_world"]
        row["pose_world"] = (B @ g.pose_world).tolist()
        row["base_pose_world"] = np.asarray(B).tolist()
        out.append(row)
    return out


def _ready_clear(robot: Robot, scene_b: Scene) -> bool:
    """The robot in its ready pose at the base is clear of the scene's shapes."""
    col = robot.collision.with_fixtures(scene_b.world_shapes())
    return not bool(col.in_collision(robot.ready_configuration()))


def region_error(scene: Scene, bm: BaseMap) -> InputError:
    if bm.inside_table.all():
        return InputError(f"scene '{scene.name}': the base region lies inside the table")
    if not bm.free.any():
        return InputError(f"scene '{scene.name}': no base pose in the region has a "
                          "collision-free footprint (the table or obstacles cover it)")
    return InputError(f"scene '{scene.name}': the object is out of reach from every base "
                      "pose of the region (no hand pose on it is reachable by the map)")


def place_base(scene: Scene, config: PlacementConfig | None = None,
               planner: PlannerConfig | None = None, steps: int | None = None,
               seed: int | None = None, accept_factory=None, arm_rule: bool = True,
               rmap: ReachabilityMap | None = None) -> BasePlacement:
    """Choose base poses and plan useful grasps for a world-frame ``scene`` with a free base
    (module docstring). ``planner``, ``steps`` and ``seed`` are ``plan_scene``'s (the useful
    selection); ``accept_factory(ps) -> Acceptance`` (optional) gives the useful selection's
    acceptance test at a base (e.g. the approach check of ``plan --execute``)."""
    cfg = config or PlacementConfig()
    t0 = time.perf_counter()
    bm = base_map(scene, cfg, rmap)
    ranked = bm.ranked(cfg.poses + cfg.tries, cfg.separation, cfg.yaw_separation)
    if not ranked:
        raise region_error(scene, bm)
    robot = resources.robot(scene.robot)
    pcfg = planner or PlannerConfig(**selection_defaults("useful"))
    kept: list[tuple[float, float, float, float]] = []
    found: tuple[BasePose, ScenePlanResult, PreparedScene] | None = None
    tried = 0
    t_plan = 0.0
    for x, y, yaw, sc in ranked:
        B = base_pose(x, y, yaw)
        sb = scene_at(scene, B)
        if not _ready_clear(robot, sb):
            continue
        if found is not None:
            kept.append((x, y, yaw, sc))
            if len(kept) >= cfg.poses - 1:
                break
            continue
        if tried >= cfg.tries:
            break
        tried += 1
        t = time.perf_counter()
        ps = prepare(sb, rmap=rmap, arm_rule=arm_rule)
        accept: Acceptance | None = accept_factory(ps) if accept_factory else None
        res = plan_scene(ps, config=pcfg, steps=steps, seed=seed, accept=accept)
        t_plan += time.perf_counter() - t
        if any(res.useful):
            found = (BasePose(B, x, y, yaw, sc, planned=True), res, ps)
    if found is None:
        if tried == 0:
            raise InputError(f"scene '{scene.name}': no base pose in the region leaves the "
                             "robot's ready pose clear of the table and obstacles")
        raise InputError(f"scene '{scene.name}': no useful grasp from the {tried} best base "
                         "poses of the region (the object may be out of reach)")
    t = time.perf_counter()
    best, res, ps = found
    poses = [best, *(BasePose(base_pose(x, y, yaw), x, y, yaw, sc) for x, y, yaw, sc in kept)]
    _grasps_at(poses, res, ps, seed=0 if seed is None else int(seed))
    poses = [poses[0]] + sorted(poses[1:], key=lambda p: (-p.n_useful, -p.depth))
    seconds = {"map": bm.seconds, "plan": t_plan, "check": time.perf_counter() - t,
               "total": time.perf_counter() - t0}
    return BasePlacement(scene.name, robot.name, poses, res, ps, bm, tried, seconds)


def _grasps_at(poses: list[BasePose], res: ScenePlanResult, ps: PreparedScene,
               seed: int) -> None:
    """Fill each base pose's useful grasps: the plan's useful grasps (planned at
    ``poses[0]``), checked by the truth IK from each other base pose."""
    useful = [i for i, u in enumerate(res.useful) if u]
    B0 = poses[0].pose_world
    rows = _world_grasps(res, B0, res.to_dict()["grasps"])
    field = ps.rmap.field()
    hand_world = np.array([B0 @ res.grasps[i].pose_world for i in useful]).reshape(-1, 4, 4)
    for k, p in enumerate(poses):
        if k == 0:
            link = np.array([res.checks[i].pose_robot for i in useful]).reshape(-1, 4, 4)
            ok = np.ones(len(useful), dtype=bool)
            q = [res.checks[i].q for i in useful]
        else:
            psb = _light_prepared(ps, p.pose_world, B0)
            link = np.einsum("ij,njk->nik", invert(p.pose_world),
                             hand_world) @ ps.hand_to_link
            ik = verify(psb, link, seed=seed)
            ok, q = ik.success, list(ik.q)
        depth = field.value(link) if len(link) else np.zeros(0)
        p.n_useful = int(ok.sum())
        p.depth = float(depth[ok].mean()) if ok.any() else 0.0
        p.grasps = []
        for j, i in enumerate(useful):
            if not ok[j]:
                continue
            row = dict(rows[i])
            row.update(base_pose_world=np.asarray(p.pose_world).tolist(),
                       pose_robot=link[j].tolist(), q=np.asarray(q[j], float).tolist(),
                       sdf=float(depth[j]), joint_names=list(res.joint_names))
            if k:
                row["pose_base"] = (invert(p.pose_world) @ np.asarray(row["pose_world"])
                                    ).tolist()
            p.grasps.append(row)


def _light_prepared(ps: PreparedScene, B: np.ndarray, B0: np.ndarray) -> PreparedScene:
    """``ps`` (prepared at base ``B0``) seen from base ``B``: the scene and its full-scene
    checker moved, the plain map for the IK's seeds (no embedding: only the truth IK runs)."""
    from reachgrasp.workspace.prepare import _scene_checker

    M = invert(B) @ B0  # base-B0 frame to base-B frame
    s0 = ps.scene

    def moved(s: Shape) -> Shape:
        return dataclasses.replace(s, pose=M @ s.pose)

    sb = dataclasses.replace(s0, object_pose=M @ s0.object_pose,
                             table=None if s0.table is None else moved(s0.table),
                             obstacles=[moved(o) for o in s0.obstacles])
    col = _scene_checker(ps.robot, sb, ps.obj)
    return dataclasses.replace(ps, scene=sb, rmap_embedded=ps.rmap, collision=col,
                               embedding=None, _solver=None)
