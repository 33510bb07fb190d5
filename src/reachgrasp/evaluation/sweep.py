"""Sweeps of scene planning runs (scenes x methods x step counts x seeds), one task per run.

A :class:`SweepTask` names a scene (bundled name or scene file), a :class:`Method`, the
annealing steps, the seed and the planner configuration. A :class:`SweepRunner` plans it and
checks every returned grasp with the truth IK in the full scene; it carries the reachability
maps the tasks need (loaded once, in the driver, by :func:`load_maps`) and is picklable, so a
:class:`~reachgrasp.executors.Pool` can run the tasks in this process
(:class:`~reachgrasp.executors.LocalPool`) or as Ray tasks
(:class:`~reachgrasp.executors.RayPool`, which ships the runner once and unpickles it once per
worker). Each runner copy keeps its last few prepared scenes (robot, object, maps with the
scene embedded, hand, truth IK solver). Preparing a scene (embedding its obstacles with the
arm rule) can cost more than planning, so :func:`run_sweep` sends consecutive tasks of the
same scene to the pool as one group (by default all of that scene's runs): each scene is then
prepared once per group rather than once per worker. A row depends only on its task, not on
where or in which group it ran.
"""

from __future__ import annotations

import dataclasses
import hashlib
import time
from collections import OrderedDict
from collections.abc import Callable, Iterable, Sequence
from dataclasses import asdict, dataclass, field
from typing import Any

import numpy as np

from reachgrasp.executors import LocalPool, Pool
from reachgrasp.grasping.planner import PlannerConfig
from reachgrasp.reachability.storage import ReachabilityMap
from reachgrasp.workspace.planning import USEFUL_CONFIG, plan_scene
from reachgrasp.workspace.prepare import PreparedScene, prepare
from reachgrasp.workspace.scene import load_scene

__all__ = ["Method", "FIG4_METHODS", "PICK_METHOD", "METHODS", "SweepTask", "SweepRow",
           "SweepRunner", "load_maps", "sweep_tasks", "scene_groups", "run_sweep"]


@dataclass(frozen=True)
class Method:
    """A planning method: energy name, whether the scene is embedded in the map, selection,
    planner settings of its own (``(name, value)`` pairs over the task's configuration;
    empty: the task's configuration as it is) and ``approach``: the useful selection also
    demands a clear pre-grasp and straight approach in the motion planner's collision model
    (:class:`~reachgrasp.motion.precheck.ApproachCheck`); ``prove``: a pick proves each
    grasp by a hand-level lift before trying it (:class:`~reachgrasp.evaluation.picks.
    PickRunner`)."""

    label: str
    energy: str
    embed: bool
    select: str = "energy"
    settings: tuple[tuple[str, Any], ...] = ()
    approach: bool = False
    prove: bool = False

    def config(self, base: PlannerConfig | None) -> PlannerConfig | None:
        """The planner configuration of a run: ``base`` with this method's settings."""
        if not self.settings:
            return base
        return dataclasses.replace(base or PlannerConfig(), **dict(self.settings))


#: The methods of the paper's Fig. 4 (GraspIt's closing, the paper's order), the IK-checked
#: selection, and reachgrasp's default: the useful selection with its own planner settings.
FIG4_METHODS = (Method("SA-C&P", "contact_potential", True),
                Method("SA-Ours", "reachability", False),
                Method("SA-Ours+obstacles", "reachability", True),
                Method("SA-Ours+obst+IK-select", "reachability", True, "verified"),
                Method("SA-Ours+obst useful", "reachability", True, "useful",
                       tuple(USEFUL_CONFIG.items())))

#: reachgrasp's default for picking: the useful selection whose grasps also have a clear
#: pre-grasp and straight approach (what a plan attempt checks before its transit stage),
#: each grasp proven by a hand-level lift before its plan attempt
PICK_METHOD = Method("SA-Ours+obst pickable", "reachability", True, "useful",
                     tuple(USEFUL_CONFIG.items()), approach=True, prove=True)

#: every method a study can name
METHODS = (*FIG4_METHODS, PICK_METHOD)


@dataclass(frozen=True)
class SweepTask:
    """One planning run of a sweep (``config``: planner settings; steps and seed override)."""

    scene: str
    method: Method
    steps: int
    seed: int
    config: PlannerConfig | None = field(default=None, hash=False)


@dataclass
class SweepRow:
    """Outcome of one task. ``reachable``: fraction of the returned grasps that the truth IK
    reaches; ``force_closure``: fraction in force closure; ``useful``: fraction both;
    ``first_useful_rank``: 1-based position of the first useful grasp (None: none);
    ``energies`` / ``ik_reachable``: per grasp, in the returned order; ``digest``: hash of
    every grasp's poses, DOFs and energy. Rows compare equal when everything but the timings
    (wall and CPU seconds) is equal."""

    robot: str
    scene: str
    method: str
    steps: int
    seed: int
    reachable: float
    n: int
    force_closure: float
    useful: float
    first_useful_rank: int | None
    energies: list[float]
    ik_reachable: list[bool]
    digest: str
    plan_seconds: float = field(compare=False)
    total_seconds: float = field(compare=False)
    cpu_seconds: float = field(compare=False, default=float("nan"))

    def to_dict(self) -> dict:
        return asdict(self)


def _digest(grasps) -> str:
    h = hashlib.sha1()
    for g in grasps:
        for a in (g.pose_world, g.pose_object, g.dofs, g.pregrasp_dofs, [g.energy]):
            h.update(np.ascontiguousarray(a, dtype=np.float64).tobytes())
    return h.hexdigest()


def _map_key(scene) -> tuple[str, str]:
    return scene.robot, scene.reachability


def load_maps(scenes: Iterable[str], progress: bool = True, grid: str | None = None
              ) -> dict[tuple[str, str], ReachabilityMap]:
    """The reachability maps of ``scenes`` (presets from the cache, built there if missing;
    ``.reach`` files loaded and checked against the scene's robot), keyed by (robot, map).

    ``grid``: a grid preset, grid file or ``.reach`` file every scene uses instead of its
    own ``reachability`` entry (e.g. ``test-coarse`` for a quick check of a study)."""
    from reachgrasp.workspace import resources

    out: dict[tuple[str, str], ReachabilityMap] = {}
    for name in dict.fromkeys(scenes):
        sc = load_scene(name)
        key = _map_key(sc)
        if key not in out:
            out[key] = resources.reach_map(sc.robot, sc.reachability if grid is None else grid,
                                           progress=progress)
    return out


class SweepRunner:
    """``runner(task) -> SweepRow`` with the given maps; picklable (prepared scenes are not)."""

    def __init__(self, maps: dict[tuple[str, str], ReachabilityMap], keep: int = 8) -> None:
        self.maps = maps
        self.keep = keep
        self._prepared: OrderedDict[str, PreparedScene] = OrderedDict()
        self._motion: dict[int, Any] = {}  # id(prepared scene) -> its MotionScene

    def __getstate__(self):
        return {**self.__dict__, "_prepared": OrderedDict(), "_motion": {}}

    def motion_scene(self, scene: str):
        """The motion planner's models of the prepared scene (built once while it is kept)."""
        from reachgrasp.motion import motion_scene

        ps = self.prepared(scene)
        kept = {id(p) for p in self._prepared.values()}
        self._motion = {k: v for k, v in self._motion.items() if k in kept}
        if id(ps) not in self._motion:
            self._motion[id(ps)] = motion_scene(ps)
        return self._motion[id(ps)]

    def acceptance(self, task: SweepTask, ms=None):
        """The method's acceptance test of the task (None: the useful selection alone);
        ``ms``: the motion scene to check approaches in (default: :meth:`motion_scene`)."""
        if not task.method.approach:
            return None
        from reachgrasp.motion.precheck import ApproachCheck

        return ApproachCheck(ms if ms is not None else self.motion_scene(task.scene))

    def prepared(self, scene: str) -> PreparedScene:
        """The prepared scene (kept for the next ``keep`` distinct scenes)."""
        ps = self._prepared.pop(scene, None)
        if ps is None:
            sc = load_scene(scene)
            ps = prepare(sc, rmap=self.maps[_map_key(sc)])
        self._prepared[scene] = ps
        while len(self._prepared) > self.keep:
            self._prepared.popitem(last=False)
        return ps

    def many(self, tasks: Sequence[SweepTask]) -> list[SweepRow]:
        """Rows of several tasks, in order."""
        return [self(t) for t in tasks]

    def __call__(self, task: SweepTask) -> SweepRow:
        t, c = time.perf_counter(), time.process_time()
        ps = self.prepared(task.scene)
        m = task.method
        res = plan_scene(ps, energy=m.energy, embed=m.embed, steps=task.steps, seed=task.seed,
                         select=m.select, config=m.config(task.config),
                         accept=self.acceptance(task))
        ik = [bool(c.ik_reachable) for c in res.checks]
        fc = [bool(g.force_closure) for g in res.grasps]
        return SweepRow(robot=ps.scene.robot, scene=task.scene, method=m.label,
                        steps=task.steps, seed=task.seed,
                        reachable=float(np.mean(ik)) if ik else 0.0, n=len(res.grasps),
                        force_closure=float(np.mean(fc)) if fc else 0.0,
                        useful=float(res.useful_fraction),
                        first_useful_rank=res.first_useful_rank,
                        energies=[float(g.energy) for g in res.grasps], ik_reachable=ik,
                        digest=_digest(res.grasps),
                        plan_seconds=float(res.plan.seconds + res.robust_seconds),
                        total_seconds=time.perf_counter() - t,
                        cpu_seconds=time.process_time() - c)


def sweep_tasks(scenes: Sequence[str], methods: Sequence[Method], steps: Sequence[int],
                seeds: Callable[[int], Sequence[int]] | Sequence[int],
                config: PlannerConfig | None = None) -> list[SweepTask]:
    """All combinations, scene by scene (so that a worker reuses its prepared scene).

    ``seeds``: the seeds of every scene, or a function of the scene's index giving them.
    """
    out = []
    for si, name in enumerate(scenes):
        for seed in (seeds(si) if callable(seeds) else seeds):
            for m in methods:
                for s in steps:
                    out.append(SweepTask(name, m, int(s), int(seed), config))
    return out


def scene_groups(tasks: Sequence[SweepTask], size: int | None = None) -> list[list[int]]:
    """Indices of consecutive tasks of the same scene, at most ``size`` per group (None: no
    limit)."""
    groups: list[list[int]] = []
    for i, t in enumerate(tasks):
        g = groups[-1] if groups else None
        if g and tasks[g[-1]].scene == t.scene and (size is None or len(g) < size):
            g.append(i)
        else:
            groups.append([i])
    return groups


def run_sweep(tasks: Sequence[Any], pool: Pool | None = None,
              maps: dict[tuple[str, str], ReachabilityMap] | None = None,
              progress: bool = True, on_row: Callable[[Any], None] | None = None,
              group: int | None = None, runner: Callable[[Any], SweepRunner] | None = None,
              desc: str = "sweep") -> list[Any]:
    """Run every task on ``pool`` (default: this process); rows in task order.

    Consecutive tasks of a scene go to the pool together, ``group`` at most (None: all of
    them; 1: every run is its own pool task). ``on_row`` is called with each row as its
    group finishes. ``runner``: the runner class to build with the maps (default
    :class:`SweepRunner`; a subclass runs other tasks of a scene, e.g. picks); ``desc``: the
    progress bar's label.
    """
    tasks = list(tasks)
    maps = maps if maps is not None else load_maps([t.scene for t in tasks], progress)
    run = (runner or SweepRunner)(maps)
    groups = scene_groups(tasks, group)
    rows: list[Any] = [None] * len(tasks)
    bar = None
    if progress:
        from tqdm import tqdm

        bar = tqdm(total=len(tasks), unit="run", desc=desc)
    try:
        items = [[tasks[i] for i in g] for g in groups]
        for k, out in (pool or LocalPool()).imap_unordered(run.many, items):
            for i, row in zip(groups[k], out, strict=True):
                rows[i] = row
                if on_row is not None:
                    on_row(row)
            if bar is not None:
                bar.update(len(out))
    finally:
        if bar is not None:
            bar.close()
    return rows
