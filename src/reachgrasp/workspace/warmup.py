"""Compile (or load from numba's cache) every kernel that planning in a scene uses, once.

:func:`warm_up` runs each compiled path on tiny data, in stages: the SDF's two code paths,
a small Fetch map build (IK with its collision check, alternatives) and queries of its
reachability field; SA-C&P planning on an object with the Barrett hand (annealing,
autograsp, contacts, quality); and, once both are done, scene preparation with the arm
rule, an obstacle update, SA-Ours (the verified and the useful selection) and SA-C&P
planning in that scene, the truth IK and ranking. The first two stages share few kernels
and run in parallel worker processes (``jobs``); each saves what it compiles to numba's
cache, from which the last stage and every later process load. Run it once after
installing (``reachgrasp warmup``).
"""

from __future__ import annotations

import contextlib
import importlib
import os
import tempfile
import threading
import time
import warnings
from collections.abc import Sequence
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, wait
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from reachgrasp.jit_events import CompileProgress

__all__ = ["warm_up", "run_stages", "Stage", "STAGES", "default_jobs"]


def _fetch_spec():
    from reachgrasp.reachability.grid import GridSpec
    from reachgrasp.robots.registry import load_robot

    robot = load_robot("fetch")
    spec = GridSpec(0.4, 1.0, 0.2, -0.3, 0.3, 0.2, 0.6, 1.0, 0.2, -np.pi, np.pi, np.pi,
                    -np.pi, np.pi, np.pi / 2, -np.pi, np.pi, np.pi / 2, link=robot.model.tip)
    return robot, spec


def _map(d: Path) -> None:
    """The SDF's two code paths, a tiny Fetch map saved to ``d/warmup.reach``, queries of
    its field."""
    from reachgrasp.reachability import sdf
    from reachgrasp.reachability.build import build_map
    from reachgrasp.reachability.storage import save
    from reachgrasp.workspace.energy import ReachabilityEnergy

    sdf._warm_up(True)
    sdf._warm_up(False)
    robot, spec = _fetch_spec()
    rmap = build_map(robot, spec, progress=False)
    save(rmap, d / "warmup.reach")
    # the field's queries, here rather than in the scene stage that waits for this one
    field = rmap.field()
    poses = np.array([[0.7, 0.0, 0.8, 0.0, 0.0, 0.0]])
    field.value(poses)
    field.value_and_gradient(poses)
    ReachabilityEnergy(field=field).reachability(np.eye(4))


def _object(d: Path) -> None:
    """SA-C&P on an object alone (the Barrett hand on a box)."""
    from reachgrasp.grasping.planner import GraspPlanner, PlannerConfig

    GraspPlanner("barrett", "box:0.06:0.06:0.2", config=PlannerConfig(steps=300)).plan()


def _scene(d: Path) -> None:
    """A scene on the saved map: preparation, an obstacle move, three plans, ranking."""
    from reachgrasp.transforms import pose_from_xyz_rpy
    from reachgrasp.workspace.planning import plan_scene
    from reachgrasp.workspace.prepare import prepare
    from reachgrasp.workspace.ranking import rank_grasps
    from reachgrasp.workspace.scene import scene_from_dict

    scene = scene_from_dict({
        "robot": "fetch", "reachability": str(d / "warmup.reach"),
        "object": {"spec": "cylinder:0.0375:0.25", "xyz": [0.7, 0.0, 0.75]},
        "table": {"type": "box", "size": [0.5, 0.8, 0.75], "xyz": [0.9, 0.0, 0.375]},
        "obstacles": [{"type": "box", "name": "b", "size": [0.06, 0.06, 0.2],
                       "xyz": [0.75, 0.25, 0.85]},
                      {"type": "cylinder", "name": "c", "radius": 0.03, "length": 0.2,
                       "xyz": [0.6, -0.2, 0.85]}]}, name="warmup")
    ps = prepare(scene)
    ps.move_obstacle("b", pose_from_xyz_rpy(np.array([0.75, 0.3, 0.85]), np.array([0, 0, 0.3])))
    res = plan_scene(ps, steps=300, select="verified")
    plan_scene(ps, steps=300)  # the useful selection: retries, the finger-obstruction check
    rank_grasps(ps, [{"pose_object": g.pose_object} for g in res.grasps], verify=True)
    plan_scene(ps, energy="contact_potential", steps=300, select="energy")


@dataclass(frozen=True)
class Stage:
    """One part of the warm-up: the function ``target`` (``"module:name"``, importable in
    a worker process) called with the shared temporary directory, after the stages named
    in ``after``."""

    name: str
    target: str
    after: tuple[str, ...] = ()

    def run(self, d: Path) -> float:
        """Call the target; its wall seconds."""
        module, fn = self.target.split(":")
        t = time.perf_counter()
        getattr(importlib.import_module(module), fn)(d)
        return time.perf_counter() - t


#: The warm-up's stages, in an order that runs them serially.
STAGES = (Stage("map build", f"{__name__}:_map"),
          Stage("object planning", f"{__name__}:_object"),
          Stage("scene planning", f"{__name__}:_scene", ("map build", "object planning")))


def default_jobs() -> int:
    """Worker processes for the warm-up: one per usable core, at most two (its stages
    have that much independent work)."""
    try:
        cores = len(os.sched_getaffinity(0))
    except (AttributeError, OSError):  # pragma: no cover - not Linux
        cores = os.cpu_count() or 1
    return max(1, min(2, cores))


def warm_up(jobs: int | None = None, progress: bool = True) -> dict[str, float]:
    """See the module docstring: ``jobs`` worker processes (None: :func:`default_jobs`;
    1 runs every stage in this process), a progress bar on stderr while compiling.
    Writes nothing outside a temporary directory and numba's kernel cache; returns each
    stage's wall seconds."""
    return run_stages(STAGES, jobs, progress)


def run_stages(stages: Sequence[Stage], jobs: int | None = None,
               progress: bool | CompileProgress = True) -> dict[str, float]:
    """Run ``stages`` (listed in an order that runs them serially) on ``jobs`` worker
    processes, each as soon as those it comes after are done, in a shared temporary
    directory; with ``progress`` (True or a bar of one's own), one bar on stderr for the
    kernels any of them compiles. Returns each stage's wall seconds."""
    jobs = default_jobs() if jobs is None else max(1, int(jobs))
    show: Any = contextlib.nullcontext()
    if isinstance(progress, CompileProgress):
        show = progress
    elif progress:
        show = CompileProgress("warmup: compiling")
    with tempfile.TemporaryDirectory() as tmp, show as bar:
        d = Path(tmp)
        if jobs == 1:
            return _serial(stages, d, bar)
        return _parallel(stages, d, jobs, bar)


def _serial(stages: Sequence[Stage], d: Path, bar) -> dict[str, float]:
    times: dict[str, float] = {}
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        for st in stages:
            if not all(a in times for a in st.after):
                raise ValueError(f"warm-up stage {st.name} is listed before a stage it "
                                 "comes after")
            times[st.name] = st.run(d)
            _note(bar, st.name, times[st.name])
    return times


def _note(bar, name: str, seconds: float) -> None:
    if bar is not None:
        bar.note(f"warmup: {name} ready ({seconds:.1f} s)")


def _parallel(stages: Sequence[Stage], d: Path, jobs: int, bar) -> dict[str, float]:
    import multiprocessing as mp

    ctx = mp.get_context("spawn")  # a fresh interpreter: no numba threads inherited
    queue = ctx.Queue() if bar is not None else None
    relay = None
    if queue is not None:
        relay = threading.Thread(target=_relay, args=(queue, bar), daemon=True)
        relay.start()
    times: dict[str, float] = {}
    try:
        with ProcessPoolExecutor(jobs, mp_context=ctx, initializer=_worker_init,
                                 initargs=(queue,)) as pool:
            pending: dict[Future, str] = {}
            left = list(stages)
            while left or pending:
                for st in [s for s in left if all(a in times for a in s.after)]:
                    left.remove(st)
                    pending[pool.submit(_run_stage, st, str(d))] = st.name
                if not pending:
                    raise ValueError("warm-up stages wait for unknown or later stages: "
                                     + ", ".join(s.name for s in left))
                done, _ = wait(pending, return_when=FIRST_COMPLETED)
                for f in done:
                    name = pending.pop(f)
                    times[name] = f.result()
                    _note(bar, name, times[name])
    finally:
        if queue is not None:
            queue.put(None)
            if relay is not None:
                relay.join(10)
    return times


def _relay(queue, bar) -> None:
    """Show the kernels the workers compile (names arrive on ``queue``; None ends)."""
    while True:
        name = queue.get()
        if name is None:
            return
        bar.show(name)


def _worker_init(queue) -> None:
    warnings.simplefilter("ignore")
    if queue is not None:
        from reachgrasp.jit_events import report_compilations

        report_compilations(queue.put)


def _run_stage(stage: Stage, d: str) -> float:
    return stage.run(Path(d))
