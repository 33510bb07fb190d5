"""The paper's evaluation (section V), SA-C&P and SA-Ours in one run.

Three studies over the bundled scenes (:func:`run_paper`):

* **Fig. 4**: the fraction of the 20 returned grasps that the truth IK reaches, and the useful
  fraction (reachable and in 6-D force closure), against annealing steps, for the methods of
  :data:`~reachgrasp.evaluation.sweep.FIG4_METHODS` (:func:`~reachgrasp.evaluation.sweep.
  run_sweep`);
* **section V-B**: per scene, the grasps are tried in order by the motion planner until one
  has a full arm path (plan attempts) and that grasp is lift-tested, by the hand alone (a)
  and by the arm along its path (b) (:class:`~reachgrasp.evaluation.picks.PickRunner`);
* **Tables II/III**: the same pick runs on each robot's crowded scene, SA-Ours at 10,000
  steps and SA-C&P at 10,000 and 40,000 steps, 3 trials (Fetch) and 5 (Staubli-Barrett);
  a trial succeeds when a grasp plans and the arm lifts the object (level b).

"SA-Ours" in sections V-B and Tables II/III is the paper's: the reachability energy on the
map with the scene's obstacles embedded, the planner's own order. reachgrasp's default, the
``useful`` selection, runs beside it. The paper's figures are in :data:`PAPER`.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import asdict, dataclass, field, replace

import numpy as np

from reachgrasp.errors import InputError
from reachgrasp.evaluation.picks import PickRow, PickRunner, PickTask
from reachgrasp.evaluation.sweep import (
    FIG4_METHODS,
    METHODS,
    Method,
    SweepRow,
    load_maps,
    run_sweep,
    sweep_tasks,
)
from reachgrasp.executors import Pool
from reachgrasp.grasping.planner import PlannerConfig
from reachgrasp.workspace.scene import bundled_scenes

__all__ = ["PAPER", "ROBOTS", "PaperConfig", "PaperResult", "study_scenes", "run_paper",
           "method"]

ROBOTS = ("fetch", "staubli_barrett")

#: The paper's figures: Fig. 4 at 10,000 steps (by our method label), section V-B plan
#: attempts and lift success (SA-C&P, SA-Ours), Tables II/III (success rate, mean grasp
#: planning time in s) by (method, steps).
PAPER: dict = {
    "fig4": {"fetch": {"SA-C&P": 0.482, "SA-Ours": 0.843, "SA-Ours+obstacles": 0.957},
             "staubli_barrett": {"SA-C&P": 0.188, "SA-Ours": 0.502,
                                 "SA-Ours+obstacles": 0.861}},
    "attempts": {"fetch": {"SA-C&P": 2.75, "SA-Ours": 1.10},
                 "staubli_barrett": {"SA-C&P": 6.2, "SA-Ours": 1.27}},
    "lift": {"fetch": {"SA-C&P": 0.95, "SA-Ours": 0.93},
             "staubli_barrett": {"SA-C&P": 0.75, "SA-Ours": 0.95}},
    "crowded": {"fetch": {("SA-Ours", 10000): (1.0, 8.706), ("SA-C&P", 10000): (0.333, 8.360),
                          ("SA-C&P", 40000): (0.666, 32.31)},
                "staubli_barrett": {("SA-Ours", 10000): (1.0, 11.36),
                                    ("SA-C&P", 10000): (0.40, 9.53),
                                    ("SA-C&P", 40000): (0.60, 31.98)}},
}


def method(label: str) -> Method:
    """A method of :data:`~reachgrasp.evaluation.sweep.METHODS` by label."""
    for m in METHODS:
        if m.label == label:
            return m
    raise InputError(f"unknown method '{label}' (known: "
                     f"{', '.join(m.label for m in METHODS)})")


#: Our label of the paper's method in sections V-B and Tables II/III.
PAPER_NAME = {"SA-C&P": "SA-C&P", "SA-Ours+obstacles": "SA-Ours",
              "SA-Ours+obst useful": "SA-Ours", "SA-Ours+obst pickable": "SA-Ours"}


@dataclass(frozen=True)
class PaperConfig:
    """What the study runs. ``*_scenes``: scenes per robot (spread over objects and poses,
    crowded scenes excluded); ``crowded_runs``: (method label, steps) of Tables II/III;
    ``crowded_trials``: trials per robot; ``time_limit``: seconds per motion planning attempt;
    seeds are ``seed + scene index`` (Fig. 4, V-B) and ``seed + trial`` (crowded);
    ``grid``: a grid preset, grid file or ``.reach`` file every scene's map comes from
    instead of the scene's own (None: the paper's grids of the bundled scenes)."""

    robots: tuple[str, ...] = ROBOTS
    fig4_scenes: int = 36
    fig4_steps: tuple[int, ...] = (2500, 5000, 10000, 20000, 40000)
    fig4_methods: tuple[str, ...] = tuple(m.label for m in FIG4_METHODS)
    vb_scenes: int = 36
    vb_steps: int = 10000
    vb_methods: tuple[str, ...] = ("SA-C&P", "SA-Ours+obstacles", "SA-Ours+obst pickable")
    crowded_runs: tuple[tuple[str, int], ...] = (
        ("SA-Ours+obstacles", 10000), ("SA-C&P", 10000), ("SA-C&P", 40000),
        ("SA-Ours+obst pickable", 10000))
    crowded_trials: tuple[tuple[str, int], ...] = (("fetch", 3), ("staubli_barrett", 5))
    time_limit: float = 1.0
    seed: int = 0
    quick: bool = False
    grid: str | None = None

    def __post_init__(self) -> None:
        for r in self.robots:
            if r not in ROBOTS:
                raise InputError(f"unknown robot '{r}' for the paper study (known: "
                                 f"{', '.join(ROBOTS)})")
        for label in (*self.fig4_methods, *self.vb_methods, *(m for m, _ in self.crowded_runs)):
            method(label)
        if min((*self.fig4_steps, self.vb_steps, *(s for _, s in self.crowded_runs)),
               default=1) < 1:
            raise InputError("annealing steps must be at least 1")
        if self.fig4_scenes < 0 or self.vb_scenes < 0:
            raise InputError("scene counts must not be negative")

    @classmethod
    def quick_config(cls, **over) -> PaperConfig:
        """A subset that runs in minutes: 2 Fig. 4 scenes per robot at 2,500 and 10,000
        steps, 3 section V-B scenes, the crowded scenes with 2 trials per robot."""
        base = cls(fig4_scenes=2, fig4_steps=(2500, 10000), vb_scenes=3,
                   crowded_trials=(("fetch", 2), ("staubli_barrett", 2)), quick=True)
        return replace(base, **over)

    def trials(self, robot: str) -> int:
        return dict(self.crowded_trials).get(robot, 0)

    def to_dict(self) -> dict:
        d = asdict(self)
        d["crowded_runs"] = [list(x) for x in self.crowded_runs]
        d["crowded_trials"] = dict(self.crowded_trials)
        return d


@dataclass
class PaperResult:
    """Rows of the three studies and their wall times (s)."""

    config: PaperConfig
    fig4: list[SweepRow] = field(default_factory=list)
    picks: list[PickRow] = field(default_factory=list)  # section V-B
    crowded: list[PickRow] = field(default_factory=list)
    seconds: dict[str, float] = field(default_factory=dict)

    def to_dict(self) -> dict:
        return {"config": self.config.to_dict(), "seconds": dict(self.seconds),
                "fig4": [r.to_dict() for r in self.fig4],
                "picks": [r.to_dict() for r in self.picks],
                "crowded": [r.to_dict() for r in self.crowded]}


def study_scenes(robot: str, n: int) -> list[str]:
    """``n`` bundled scenes of ``robot`` (crowded excluded), spread evenly over the list
    (objects x poses); all of them when ``n`` is at least their number."""
    mine = [s for s in bundled_scenes() if s.startswith(robot + "/")
            and not s.endswith("/crowded")]
    if n <= 0:
        return []
    if n >= len(mine):
        return mine
    return [mine[i] for i in np.linspace(0, len(mine) - 1, n).round().astype(int)]


def _pick_tasks(cfg: PaperConfig, planner: PlannerConfig | None) -> tuple[list, list]:
    vb, crowded = [], []
    for robot in cfg.robots:
        for si, scene in enumerate(study_scenes(robot, cfg.vb_scenes)):
            for label in cfg.vb_methods:
                vb.append(PickTask(scene, method(label), cfg.vb_steps, cfg.seed + si, planner,
                                   time_limit=cfg.time_limit))
        for k in range(cfg.trials(robot)):
            for label, steps in cfg.crowded_runs:
                crowded.append(PickTask(f"{robot}/crowded", method(label), steps, cfg.seed + k,
                                        planner, time_limit=cfg.time_limit, keep=k == 0))
    return vb, crowded


def run_paper(cfg: PaperConfig, pool: Pool | None = None, progress: bool = True,
              planner: PlannerConfig | None = None,
              on_stage: Callable[[str, int], None] | None = None,
              on_result: Callable[[PaperResult], None] | None = None) -> PaperResult:
    """Run the three studies of ``cfg`` on ``pool`` (default: this process).

    ``planner``: base planner settings of the paper's methods (default PlannerConfig's; the
    useful selection adds its own); ``on_stage(name, tasks)`` is called before each study,
    ``on_result(result)`` after each with the result so far (e.g. to write a partial report).
    """
    fig4 = [] if not cfg.fig4_methods else sweep_tasks(
        [s for r in cfg.robots for s in study_scenes(r, cfg.fig4_scenes)],
        [method(m) for m in cfg.fig4_methods], cfg.fig4_steps, lambda si: [cfg.seed + si],
        config=planner)
    vb, crowded = _pick_tasks(cfg, planner)
    out = PaperResult(cfg)
    scenes = [t.scene for t in (*fig4, *vb, *crowded)]
    t = time.perf_counter()
    maps = load_maps(scenes, progress, cfg.grid) if scenes else {}
    out.seconds["maps"] = time.perf_counter() - t
    stages: list[tuple[str, list, type[PickRunner] | None]] = [
        ("fig4", fig4, None), ("picks", vb, PickRunner), ("crowded", crowded, PickRunner)]
    for name, tasks, runner in stages:
        if not tasks:
            continue
        if on_stage is not None:
            on_stage(name, len(tasks))
        t = time.perf_counter()
        # in this process every run is its own group: the runner keeps its prepared scenes,
        # and the bar moves per run; on a pool a scene's runs go to one worker together
        rows = run_sweep(tasks, pool=pool, maps=maps, progress=progress, runner=runner,
                         desc=name, group=1 if pool is None else None)
        out.seconds[name] = time.perf_counter() - t
        setattr(out, name, rows)
        out.seconds["total"] = sum(v for k, v in out.seconds.items() if k != "total")
        if on_result is not None:
            on_result(out)
    out.seconds["total"] = sum(v for k, v in out.seconds.items() if k != "total")
    return out
