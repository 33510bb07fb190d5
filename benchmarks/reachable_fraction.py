"""The paper's Fig. 4: fraction of returned grasps that the arm can really reach, and useful.

For each robot (Fetch; Staubli-Barrett cell) and each of the 36 bundled scenes (4 objects x 9
hard poses, 2 runtime obstacles each): SA-C&P (contacts and potential, no reachability),
SA-Ours with the plain reachability field, and SA-Ours with the scene's table and obstacles
embedded (the paper's three, with GraspIt's closing), the IK-verified selection, and
SA-Ours with obstacles in the ``useful`` selection (IK inside the planner, closing retries;
reachgrasp's default), at 2,500 ... 40,000 annealing steps, 20 grasps per run. Every
returned grasp is checked by collision-aware IK in the full scene (never by the map). A grasp
is useful when that IK reaches it and it is in 6-D force closure (epsilon > 0 from its real
contacts, GraspIt's friction table). Prints per method and step count the mean reachable,
useful and force-closure fractions, the first useful grasp's rank (share of scenes where it is
rank 1, and the median), and the median planning wall and CPU time; the plot shows the
reachable and the useful fraction.

    python benchmarks/reachable_fraction.py            # full study
    python benchmarks/reachable_fraction.py --quick    # small subset, a few minutes
    python benchmarks/reachable_fraction.py --rows reachable_fraction.json   # redraw only
    python benchmarks/reachable_fraction.py --executor ray [--address auto]  # runs as Ray tasks
"""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

import numpy as np

from reachgrasp.evaluation.sweep import FIG4_METHODS, run_sweep, sweep_tasks
from reachgrasp.grasping.planner import PlannerConfig
from reachgrasp.workspace.scene import bundled_scenes

METHODS = [m.label for m in FIG4_METHODS]
PAPER = {"fetch": {"SA-C&P": 0.482, "SA-Ours": 0.843, "SA-Ours+obstacles": 0.957},
         "staubli_barrett": {"SA-C&P": 0.188, "SA-Ours": 0.502, "SA-Ours+obstacles": 0.861}}


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--robots", nargs="+", default=["fetch", "staubli_barrett"])
    ap.add_argument("--steps", type=int, nargs="+", default=[2500, 5000, 10000, 20000, 40000])
    ap.add_argument("--scenes", type=int, default=36, help="scenes per robot")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--seeds", type=int, default=1,
                    help="seeds per scene: seed + scene index + 1000 k, k < SEEDS")
    ap.add_argument("--executor", choices=["local", "ray"], default="local",
                    help="plan in this process or as Ray tasks (see --group)")
    ap.add_argument("--address", default=None,
                    help="with --executor ray: an existing cluster (auto, HOST:PORT); default: "
                         "a local Ray instance")
    ap.add_argument("--workers", type=int, default=None,
                    help="CPUs of the local Ray instance (default: all cores)")
    ap.add_argument("--group", type=int, default=None,
                    help="runs of a scene per pool task (default: all of them; the scene is "
                         "prepared once per task)")
    ap.add_argument("--quick", action="store_true", help="4 scenes per robot, 10,000 steps")
    ap.add_argument("--out", default="reachable_fraction")
    ap.add_argument("--rows", help="table and plot from a previous run's JSON, no planning")
    ap.add_argument("--restarts", type=int, default=1,
                    help="planner restart rounds of the paper's methods")
    ap.add_argument("--approach-retry", action="store_true",
                    help="the closing retries (PlannerConfig.approach_retry) in the paper's "
                         "methods")
    ap.add_argument("--methods", nargs="+", default=None, choices=METHODS,
                    help="labels of the methods to run (default: all)")
    args = ap.parse_args()
    if args.quick:
        args.scenes, args.steps = 4, [10000]
    names = [n for n in bundled_scenes() if not n.endswith("/crowded")]
    rows = json.loads(Path(args.rows).read_text()) if args.rows else []
    cfg = PlannerConfig(restarts=args.restarts, approach_retry=args.approach_retry)
    methods = [m for m in FIG4_METHODS if args.methods is None or m.label in args.methods]
    if args.rows:
        args.robots = list(dict.fromkeys(r["robot"] for r in rows))
        args.steps = sorted({r["steps"] for r in rows})
    tasks = []
    for robot in [] if args.rows else args.robots:
        mine = [n for n in names if n.startswith(robot + "/")]
        # spread the subset over objects and poses
        pick = mine if args.scenes >= len(mine) else [mine[i] for i in np.linspace(
            0, len(mine) - 1, args.scenes).round().astype(int)]
        tasks += sweep_tasks(pick, methods, args.steps,
                             lambda si: [args.seed + si + 1000 * k for k in range(args.seeds)],
                             config=cfg)

    def show(r):
        print(f"{r.scene:28} {r.method:22} {r.steps:6d} seed {r.seed:5d} reachable "
              f"{r.reachable:.2f} useful {r.useful:.2f} fc {r.force_closure:.2f} first "
              f"{r.first_useful_rank} plan {r.plan_seconds:.2f} s",
              flush=True)

    if tasks:
        pool = None
        if args.executor == "ray":
            from reachgrasp.executors import RayPool

            pool = RayPool(address=args.address, num_cpus=args.workers)
        t = time.perf_counter()
        rows = [r.to_dict() for r in run_sweep(tasks, pool=pool, progress=False, on_row=show,
                                                   group=args.group)]
        print(f"{len(tasks)} runs ({args.executor}) in {time.perf_counter() - t:.1f} s",
              flush=True)
    out = Path(args.out)
    if not args.rows:
        out.with_suffix(".json").write_text(json.dumps(rows, indent=1))
    print(f"\n{'robot':16} {'method':22} {'steps':>6} {'scenes':>6} {'reachable':>9} "
          f"{'paper@10K':>9} {'useful':>7} {'force cl.':>9} {'rank 1':>6} {'rank med':>8} "
          f"{'plan s':>6} {'cpu s':>6} (medians)")
    labels = list(dict.fromkeys(METHODS + [r["method"] for r in rows]))
    for robot in args.robots:
        for label in labels:
            for steps in args.steps:
                sel = [r for r in rows if r["robot"] == robot and r["method"] == label
                       and r["steps"] == steps]
                if not sel:
                    continue
                paper = PAPER[robot].get(label, float("nan")) if steps == 10000 else \
                    float("nan")
                ranks = [r.get("first_useful_rank") for r in sel]
                med = np.median([x if x is not None else np.inf for x in ranks])
                print(f"{robot:16} {label:22} {steps:6d} {len(sel):6d} "
                      f"{_mean(sel, 'reachable'):9.3f} {paper:9.3f} "
                      f"{_mean(sel, 'useful'):7.3f} {_mean(sel, 'force_closure'):9.3f} "
                      f"{np.mean([x == 1 for x in ranks]):6.2f} {med:8.1f} "
                      f"{np.median([r['plan_seconds'] for r in sel]):6.2f} "
                      f"{np.median([r.get('cpu_seconds', np.nan) for r in sel]):6.2f}")
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(2, len(args.robots), figsize=(6 * len(args.robots), 8),
                             squeeze=False)
    what = [("reachable", "reachable (true IK)"),
            ("useful", "useful (true IK and 6-D force closure)")]
    for row, (key, text) in zip(axes, what, strict=True):
        for ax, robot in zip(row, args.robots, strict=True):
            for label in labels:
                ys = [_mean([r for r in rows if r["robot"] == robot and r["method"] == label
                             and r["steps"] == s], key) for s in args.steps]
                if not np.all(np.isnan(ys)):
                    ax.plot(args.steps, ys, "o-", label=label)
            ax.set_xscale("log")
            ax.set_xticks(args.steps, [f"{s:,}" for s in args.steps])
            ax.minorticks_off()
            ax.set_ylim(0, 1.02)
            ax.set_xlabel("annealing steps")
            ax.set_ylabel(f"fraction of returned grasps {text}")
            ax.set_title(robot)
            ax.grid(alpha=0.3)
            ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out.with_suffix(".png"), dpi=110)
    print(f"plot -> {out.with_suffix('.png')}, rows -> {out.with_suffix('.json')}")


def _mean(rows: list[dict], key: str) -> float:
    """Mean of ``key`` over the rows that have it (nan when none do)."""
    vals = [r[key] for r in rows if r.get(key) is not None]
    return float(np.mean(vals)) if vals else float("nan")


if __name__ == "__main__":
    main()
