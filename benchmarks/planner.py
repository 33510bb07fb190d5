"""Benchmark the GraspIt-style planner (script, not a test).

Barrett hand and Fetch gripper on four objects (two YCB, a Pringles-size cylinder, a mug;
optionally GraspIt's 250 x 100 x 100 mm box) at 10,000 and 40,000 annealing steps, one chain
on one core, several seeds. Reports planning time, steps/s, the fraction of the returned grasps
in force closure after autograsp (6-D epsilon > 0), mean epsilon, and GraspIt's own numbers
(graspit-planner.md section 8) for comparison; writes a Markdown table, a JSON file and an
energy-curve plot.

    python benchmarks/planner.py --seeds 3 --out out/bench_planner
"""

from __future__ import annotations

import argparse
import json
import time
import warnings
from pathlib import Path

import numpy as np

from reachgrasp.grasping.hands import load_hand
from reachgrasp.grasping.objects import load_object
from reachgrasp.grasping.planner import GraspPlanner, PlannerConfig
from reachgrasp.viewers.plots import plot_energy_trace

OBJECTS = {
    "mustard (YCB 006)": "ycb:006_mustard_bottle",
    "bleach (YCB 021)": "ycb:021_bleach_cleanser",
    "pringles cylinder r37.5x250": "cylinder:0.0375:0.25",
    "mug": "mug",
}
BOX = {"box 250x100x100": "box:0.25:0.1:0.1"}
HANDS = ["barrett", "fetch_gripper"]

#: GraspIt 4 measured on a 2-core machine (graspit-planner.md section 8): seconds at 10K / 40K
#: steps and force-closure fraction of the 20 returned grasps at 10K / 40K.
GRASPIT = {
    ("barrett", "mug"): (3.32, 14.4, 0.11, 0.10),
    ("barrett", "box 250x100x100"): (2.09, 8.3, 0.23, 0.27),
    ("fetch_gripper", "mug"): (1.30, 5.3, 0.0, 0.0),
    ("fetch_gripper", "box 250x100x100"): (0.74, 3.2, 0.0, 0.0),
}


def run(args) -> dict:
    objects = dict(OBJECTS)
    if args.box:
        objects.update(BOX)
    rows = []
    traces = {}
    hands = {h: load_hand(h) for h in args.hands}
    for oname, spec in objects.items():
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            t = time.perf_counter()
            obj = load_object(spec)
            load_s = time.perf_counter() - t
        for hname in args.hands:
            planner = GraspPlanner(hands[hname], obj,
                                   config=PlannerConfig(candidates=args.candidates,
                                                        restarts=args.restarts))
            planner.plan(steps=200, seed=999)  # warm-up (JIT caches, allocations)
            for steps in args.steps:
                for seed in range(args.seeds):
                    res = planner.plan(steps=steps, seed=seed)
                    eps = np.array([g.epsilon for g in res.grasps])
                    fc = eps > 0
                    rows.append({
                        "hand": hname, "object": oname, "spec": spec, "steps": steps,
                        "seed": seed, "anneal_s": res.anneal_seconds,
                        "anneal_cpu_s": res.stats.anneal_cpu_seconds, "total_s": res.seconds,
                        "load_s": load_s, "steps_per_s": steps / res.anneal_seconds,
                        "evaluations": res.evaluations, "failed_steps": res.failed_steps,
                        "n_grasps": len(res.grasps), "fc": float(fc.mean()) if len(fc) else 0.0,
                        "fc_lowest_energy": res.stats.force_closure_fraction_lowest_energy,
                        "mean_eps_fc": float(eps[fc].mean()) if fc.any() else 0.0,
                        "mean_eps_all": float(np.where(fc, eps, 0.0).mean()) if len(eps) else 0.0,
                        "best_energy": float(res.grasps[0].energy) if res.grasps else np.nan,
                        "restarts_used": res.stats.restarts_used,
                    })
                    r = rows[-1]
                    print(f"{hname:14s} {oname:28s} {steps:6d} seed {seed}: "
                          f"anneal {r['anneal_s']:.3f} s (cpu {r['anneal_cpu_s']:.3f}), "
                          f"total {r['total_s']:.2f} s, "
                          f"fc {100 * r['fc']:.0f}% (lowest-energy 20: "
                          f"{100 * r['fc_lowest_energy']:.0f}%), mean eps {r['mean_eps_fc']:.3f}",
                          flush=True)
                    if seed == 0 and steps == max(args.steps):
                        traces[f"{hname} / {oname}"] = (res.energy_trace, res.best_trace)
    return {"rows": rows, "traces": traces}


def timing_only(args) -> int:
    """Annealing loop alone (no autograsp), one chain per run: wall and CPU seconds."""
    print("| hand | object | steps | wall s min / median | CPU s min / median |")
    print("|---|---|---|---|---|")
    objects = dict(OBJECTS)
    if args.box:
        objects.update(BOX)
    for oname, spec in objects.items():
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            obj = load_object(spec)
        for hname in args.hands:
            planner = GraspPlanner(hname, obj)
            planner.run_chain(300, 999)  # warm-up
            for steps in args.steps:
                runs = [planner.run_chain(steps, s) for s in range(args.seeds)]
                w = [r.seconds for r in runs]
                c = [r.cpu_seconds for r in runs]
                print(f"| {hname} | {oname} | {steps} | {min(w):.3f} / {np.median(w):.3f} | "
                      f"{min(c):.3f} / {np.median(c):.3f} |", flush=True)
    return 0


def summarise(rows: list[dict]) -> list[dict]:
    keys = sorted({(r["hand"], r["object"], r["steps"]) for r in rows},
                  key=lambda k: (k[0], k[1], k[2]))
    out = []
    for h, o, s in keys:
        rs = [r for r in rows if (r["hand"], r["object"], r["steps"]) == (h, o, s)]
        out.append({
            "hand": h, "object": o, "steps": s, "runs": len(rs),
            "anneal_s": float(np.mean([r["anneal_s"] for r in rs])),
            "anneal_s_max": float(np.max([r["anneal_s"] for r in rs])),
            "anneal_cpu_s": float(np.mean([r["anneal_cpu_s"] for r in rs])),
            "total_s": float(np.mean([r["total_s"] for r in rs])),
            "steps_per_s": float(np.mean([r["steps_per_s"] for r in rs])),
            "fc": float(np.mean([r["fc"] for r in rs])),
            "fc_min": float(np.min([r["fc"] for r in rs])),
            "fc_lowest_energy": float(np.mean([r["fc_lowest_energy"] for r in rs])),
            "mean_eps_fc": float(np.mean([r["mean_eps_fc"] for r in rs])),
            "evals_per_step": float(np.mean([r["evaluations"] / r["steps"] for r in rs])),
        })
    return out


def markdown(summary: list[dict], args) -> str:
    lines = [
        f"# Planner benchmark ({args.seeds} seeds, one chain per round, "
        f"candidates={args.candidates}, restarts={args.restarts})",
        "",
        "| hand | object | steps | anneal wall s (mean / max) | anneal CPU s | total s "
        "| steps/s (CPU) | evals/step "
        "| force closure of returned 20 (mean / min) | FC of 20 lowest-energy (GraspIt rule) "
        "| mean eps (FC grasps) | GraspIt s | GraspIt FC |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for r in summary:
        g = GRASPIT.get((r["hand"], r["object"]))
        if g is None and r["object"] == "mug":
            g = GRASPIT.get((r["hand"], "mug"))
        gs = gf = "-"
        if g is not None:
            i = 0 if r["steps"] == 10000 else 1 if r["steps"] == 40000 else None
            if i is not None:
                gs, gf = f"{g[i]:.2f}", f"{100 * g[2 + i]:.0f}%"
        lines.append(
            f"| {r['hand']} | {r['object']} | {r['steps']} | {r['anneal_s']:.3f} / "
            f"{r['anneal_s_max']:.3f} | {r['anneal_cpu_s']:.3f} | {r['total_s']:.2f} | "
            f"{r['steps'] / r['anneal_cpu_s']:.0f} | "
            f"{r['evals_per_step']:.2f} | {100 * r['fc']:.0f}% / {100 * r['fc_min']:.0f}% | "
            f"{100 * r['fc_lowest_energy']:.0f}% | {r['mean_eps_fc']:.3f} | {gs} | {gf} |")
    lines += ["", "GraspIt numbers: graspit-planner.md section 8 (GraspIt's own mug model and a "
              "250x100x100 mm box, 10 seeds); our mug is a made cup with handle.",
              "'anneal' is the annealing loop only: wall time (the restart chain runs on the "
              "second core alongside the first round) and CPU time per used chain (its "
              "thread's); 'total s' adds autograsp + 6-D epsilon of the candidates. One "
              "chain alone on one core: --timing-only."]
    return "\n".join(lines) + "\n"


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--seeds", type=int, default=3)
    ap.add_argument("--steps", type=int, nargs="+", default=[10000, 40000])
    ap.add_argument("--hands", nargs="+", default=HANDS)
    ap.add_argument("--candidates", type=int, default=80)
    ap.add_argument("--restarts", type=int, default=1)
    ap.add_argument("--box", action="store_true", help="also GraspIt's 250x100x100 mm box")
    ap.add_argument("--out", default="out/bench_planner")
    ap.add_argument("--timing-only", action="store_true",
                    help="time the annealing loop alone (no autograsp, no files)")
    args = ap.parse_args(argv)
    if args.timing_only:
        return timing_only(args)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    data = run(args)
    summary = summarise(data["rows"])
    md = markdown(summary, args)
    print()
    print(md)
    (out / "planner.md").write_text(md)
    (out / "planner.json").write_text(json.dumps({"rows": data["rows"], "summary": summary},
                                                 indent=1))
    if data["traces"]:
        plot_energy_trace(data["traces"], out / "energy.png",
                          title=f"annealing energy, {max(args.steps)} steps, seed 0")
    print(f"wrote {out / 'planner.md'}, {out / 'planner.json'}, {out / 'energy.png'}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
