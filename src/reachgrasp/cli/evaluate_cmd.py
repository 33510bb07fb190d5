"""``reachgrasp evaluate paper``: the paper's evaluation (Fig. 4, section V-B, Tables II/III).

Examples::

    reachgrasp evaluate paper --quick -o report/
    reachgrasp evaluate paper -o report/                          # the full study
    reachgrasp evaluate paper --robots fetch --executor ray -o report/

Writes ``report.md`` with ``fig4.png`` and ``picks.png``, the raw rows in ``paper.json`` and,
when headless Chromium is available, a picture of the top SA-Ours grasp per crowded scene
(``crowded-<robot>.png``, with its ``-grasps.json`` and ``-run.json``).
"""

from __future__ import annotations

import argparse
import shlex
import sys
from dataclasses import replace
from pathlib import Path

from reachgrasp.cli.options import non_negative_int, positive_int
from reachgrasp.errors import InputError, ReachgraspError

__all__ = ["register", "run"]

PICTURE_METHOD = "SA-Ours+obstacles"


def register(subparsers) -> None:
    p = subparsers.add_parser("evaluate", help="the paper's evaluation: reachable fraction, "
                                               "plan attempts, lift success, crowded scenes",
                              description=__doc__.split("\n\n")[0])
    sub = p.add_subparsers(dest="study", required=True)
    q = sub.add_parser("paper", help="Fig. 4, section V-B and Tables II/III, SA-C&P and "
                                     "SA-Ours in one run")
    q.add_argument("--quick", action="store_true",
                   help="a subset that runs in minutes (2 Fig. 4 scenes per robot at 2,500 and "
                        "10,000 steps, 3 section V-B scenes, 2 crowded trials per robot)")
    q.add_argument("--studies", nargs="+", choices=["fig4", "picks", "crowded"],
                   default=["fig4", "picks", "crowded"],
                   help="studies to run: fig4 (Fig. 4), picks (section V-B), crowded "
                        "(Tables II/III); default all three")
    q.add_argument("--robots", nargs="+", choices=["fetch", "staubli_barrett"], default=None,
                   help="robots (default both)")
    q.add_argument("--scenes", type=non_negative_int, default=None,
                   help="scenes per robot for Fig. 4 and section V-B (default 36; --quick 2 "
                        "and 3)")
    q.add_argument("--steps", type=positive_int, nargs="+", default=None,
                   help="Fig. 4 step counts (default 2500 5000 10000 20000 40000)")
    q.add_argument("--pick-steps", type=positive_int, default=None,
                   help="annealing steps of the section V-B runs (default 10000)")
    q.add_argument("--crowded-steps", type=positive_int, nargs=2, default=None,
                   metavar=("SHORT", "LONG"),
                   help="Tables II/III: SA-Ours at SHORT, SA-C&P at SHORT and LONG (default "
                        "10000 40000)")
    q.add_argument("--trials", type=non_negative_int, default=None,
                   help="crowded trials per robot (default 3 Fetch, 5 Staubli; --quick 2)")
    q.add_argument("--fig4-methods", nargs="+", default=None,
                   help="Fig. 4 method labels (default: all of sweep.FIG4_METHODS)")
    q.add_argument("--time-limit", type=float, default=1.0,
                   help="seconds per motion planning attempt (default 1.0)")
    q.add_argument("--seed", type=int, default=0, help="base seed (default 0)")
    q.add_argument("--grid", default=None, metavar="GRID",
                   help="a grid preset, grid file or .reach file that every scene's map comes "
                        "from instead of its own (e.g. test-coarse for a quick check; the "
                        "report says so); default: the scenes' paper grids")
    q.add_argument("--executor", choices=["local", "ray"], default="local",
                   help="run the tasks in this process or as Ray tasks")
    q.add_argument("--address", default=None,
                   help="with --executor ray: an existing cluster (auto, HOST:PORT); default "
                        "a local Ray instance")
    q.add_argument("--workers", type=positive_int, default=None,
                   help="CPUs of the local Ray instance (default: all cores)")
    q.add_argument("--no-pictures", action="store_true",
                   help="no pictures of the crowded scenes (they need headless Chromium)")
    q.add_argument("--no-progress", action="store_true", help="no progress bars")
    q.add_argument("-o", "--output", default="report", help="output directory (default report)")
    q.set_defaults(func=run)


def _config(args: argparse.Namespace):
    from reachgrasp.evaluation.paper import PaperConfig

    cfg = PaperConfig.quick_config() if args.quick else PaperConfig()
    over: dict = {"seed": args.seed, "time_limit": args.time_limit, "grid": args.grid}
    if args.robots:
        over["robots"] = tuple(dict.fromkeys(args.robots))
    if args.scenes is not None:
        over["fig4_scenes"] = over["vb_scenes"] = args.scenes
    if args.steps:
        over["fig4_steps"] = tuple(sorted(set(args.steps)))
    if args.pick_steps:
        over["vb_steps"] = args.pick_steps
    if args.crowded_steps:
        short, long_ = args.crowded_steps
        over["crowded_runs"] = tuple((m, short if s == 10000 else long_)
                                     for m, s in cfg.crowded_runs)
    if args.trials is not None:
        over["crowded_trials"] = tuple((r, args.trials) for r, _ in cfg.crowded_trials)
    if args.fig4_methods:
        over["fig4_methods"] = tuple(args.fig4_methods)
    if "fig4" not in args.studies:
        over["fig4_scenes"] = 0
    if "picks" not in args.studies:
        over["vb_scenes"] = 0
    if "crowded" not in args.studies:
        over["crowded_trials"] = tuple((r, 0) for r, _ in cfg.crowded_trials)
    if not (args.time_limit > 0):
        raise InputError(f"--time-limit must be positive, got {args.time_limit}")
    return replace(cfg, **over)


def _pool(args: argparse.Namespace):
    if args.executor != "ray":
        if args.address is not None or args.workers is not None:
            raise InputError("--address and --workers only apply with --executor ray")
        return None
    from reachgrasp.executors import RayPool

    return RayPool(address=args.address, num_cpus=args.workers)


def _pictures(res, out: Path) -> tuple[dict[str, str], str]:
    """Top-grasp pictures of the crowded scenes (first trial of the paper's SA-Ours)."""
    from reachgrasp.grasping.results import write_json_atomic
    from reachgrasp.viewers.headless import SceneRenderer, find_chromium
    from reachgrasp.viewers.records import read_execution, read_grasps
    from reachgrasp.viewers.scene_view import build_view
    from reachgrasp.workspace.scene import load_scene

    rows = [r for r in res.crowded if r.method == PICTURE_METHOD and r.grasps_json]
    if not rows:
        return {}, ""
    if find_chromium() is None:
        return {}, "no pictures: headless Chromium not found"
    pics: dict[str, str] = {}
    try:
        with SceneRenderer(1024, 768) as renderer:
            for r in rows:
                stem = f"crowded-{r.robot}"
                g = write_json_atomic(out / f"{stem}-grasps.json", r.grasps_json)
                e = write_json_atomic(out / f"{stem}-run.json", r.run_json or {"tried": []})
                view = build_view(load_scene(r.scene), read_grasps(g), read_execution(e))
                select = r.first_valid if r.first_valid is not None else 0
                renderer.render(view, select if view.n_grasps else None, out / f"{stem}.png")
                pics[r.scene] = f"{stem}.png"
    except ReachgraspError as exc:
        return pics, f"pictures stopped: {exc}"
    return pics, ""


def run(args: argparse.Namespace) -> int:
    from reachgrasp.evaluation.paper import run_paper
    from reachgrasp.evaluation.report import write_report

    out = Path(args.output)
    if out.exists() and not out.is_dir():
        raise InputError(f"output {out} exists and is not a directory")
    cfg = _config(args)
    progress = not args.no_progress

    def stage(name: str, n: int) -> None:
        print(f"{name}: {n} runs", file=sys.stderr, flush=True)

    command = "reachgrasp " + " ".join(shlex.quote(a) for a in sys.argv[1:]) \
        if len(sys.argv) > 1 and sys.argv[1] == "evaluate" else ""
    command = command or "reachgrasp evaluate paper"
    out.mkdir(parents=True, exist_ok=True)

    def partial(r) -> None:  # the report so far, rewritten after each study
        write_report(r, out, command=command)

    res = run_paper(cfg, pool=_pool(args), progress=progress, on_stage=stage,
                    on_result=partial)
    pics, note = ({}, "") if args.no_pictures else _pictures(res, out)
    if note:
        print(note, file=sys.stderr)
    s = write_report(res, out, pics, command=command)
    for c in s.picks:
        print(f"{c.robot:16} {c.method:20} attempts {c.attempts:.2f} lift (a) "
              f"{c.lift_hand:.2f} (b) {c.lift_arm:.2f} over {c.runs} scenes")
    for cc in s.crowded:
        print(f"{cc.robot:16} {cc.method:20} {cc.steps:6d} crowded success {cc.success:.2f} "
              f"({cc.trials} trials)")
    print(f"report -> {out / 'report.md'} ({res.seconds.get('total', 0.0):.0f} s)")
    return 0
