"""Benchmark: CPU seconds of the hot paths, this source tree against a peer tree; a script.

Each run is a new process (``PYTHONPATH`` picks the tree), alternating peer and this tree,
and reports per path the minimum over repeats of ``time.process_time`` (all threads: much
less sensitive than wall time to other load on a shared machine): the SDF transform of the
synthetic fetch-paper map, 200,000 field value+gradient queries, SA-C&P with the Barrett
hand on a box (10,000 steps), preparing ``fetch/crowded`` and planning in it. Then the
medians over runs and their ratio. Warm caches are assumed (each tree's first run compiles,
outside the timed calls).

    python benchmarks/hot_cpu.py --peer-src /path/to/old/src [--rounds 3]

``--periodic-ab`` instead times, in one process, the field's queries with its periodic flags
as ``bool`` (before issue 32) and as ``int64`` (now), alternating, and checks equal results.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import time
import warnings
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent


def _cpu(fn, reps: int) -> float:
    fn()
    best = np.inf
    for _ in range(reps):
        t = time.process_time()
        fn()
        best = min(best, time.process_time() - t)
    return best


def _field():
    sys.path.insert(0, str(HERE))
    from sdf import synthetic_map

    from reachgrasp.reachability.field import ReachabilityField
    from reachgrasp.reachability.grid import preset
    from reachgrasp.reachability.sdf import compute_sdf

    spec = preset("fetch-paper")
    reach = synthetic_map(spec)
    sdf, _ = compute_sdf(reach, spec)
    lo, hi = spec.mins, spec.mins + spec.steps * (np.array(spec.shape) - 1)
    P = np.random.default_rng(0).uniform(np.r_[lo[:3], -np.pi, -np.pi, -np.pi],
                                         np.r_[hi[:3], np.pi, np.pi, np.pi], (200_000, 6))
    return spec, reach, ReachabilityField(spec, sdf), P


def one_run() -> dict[str, float]:
    """The hot paths of the tree this process imports."""
    warnings.simplefilter("ignore")
    from reachgrasp.grasping.planner import GraspPlanner, PlannerConfig
    from reachgrasp.reachability.sdf import compute_sdf
    from reachgrasp.workspace.planning import plan_scene
    from reachgrasp.workspace.prepare import prepare
    from reachgrasp.workspace.scene import load_scene

    spec, reach, field, P = _field()
    pl = GraspPlanner("barrett", "box:0.06:0.06:0.2", config=PlannerConfig(steps=10000))
    ps = prepare(load_scene("fetch/crowded"))
    return {"sdf": _cpu(lambda: compute_sdf(reach, spec), 3),
            "field": _cpu(lambda: field.value_and_gradient(P), 5),
            "planner": _cpu(pl.plan, 5),
            "prepare": _cpu(lambda: prepare(load_scene("fetch/crowded")), 3),
            "scene_plan": _cpu(lambda: plan_scene(ps), 3)}


def periodic_ab(rounds: int) -> None:
    import copy

    import numba

    warnings.simplefilter("ignore")
    numba.set_num_threads(1)
    _, _, new, P = _field()
    P = P[:100_000]
    old = copy.copy(new)
    old._periodic = new._periodic.astype(bool)
    for f in (new, old):
        f.value_and_gradient(P)
    assert all(np.array_equal(a, b) for a, b in zip(new.value_and_gradient(P),
                                                    old.value_and_gradient(P), strict=True))
    t: dict[str, list[float]] = {"old": [], "new": []}
    for _ in range(rounds):
        for name, f in (("old", old), ("new", new)):
            c = time.thread_time()
            f.value_and_gradient(P)
            t[name].append(time.thread_time() - c)
    o, n = statistics.median(t["old"]), statistics.median(t["new"])
    print(f"value+gradient of 100,000 poses, one thread, {rounds} rounds: periodic bool "
          f"{1e3 * o:.2f} ms, int64 {1e3 * n:.2f} ms (medians), ratio {n / o:.3f}; "
          "results equal")


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--peer-src", help="the peer tree's src folder")
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--periodic-ab", action="store_true")
    ap.add_argument("--one", action="store_true", help=argparse.SUPPRESS)
    args = ap.parse_args(argv)
    if args.one:
        print(json.dumps(one_run()))
        return 0
    if args.periodic_ab:
        periodic_ab(max(args.rounds, 10))
        return 0
    if not args.peer_src:
        ap.error("--peer-src is needed (or --periodic-ab)")
    trees = {"peer": str(Path(args.peer_src).resolve()),
             "this": str((HERE.parent / "src").resolve())}
    runs: dict[str, list[dict]] = {"peer": [], "this": []}
    for r in range(args.rounds):
        for name, src in trees.items():
            env = dict(os.environ, PYTHONPATH=src)
            out = subprocess.run([sys.executable, __file__, "--one"], env=env, check=True,
                                 capture_output=True, text=True).stdout.strip().splitlines()
            runs[name].append(json.loads(out[-1]))
            print(f"round {r} {name}: {out[-1]}", flush=True)
    print("\n| hot path (CPU s) | peer median | this median | this / peer |")
    print("|---|---:|---:|---:|")
    for k in runs["peer"][0]:
        p = statistics.median(x[k] for x in runs["peer"])
        n = statistics.median(x[k] for x in runs["this"])
        print(f"| {k} | {p:.3f} | {n:.3f} | {n / p:.3f} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
