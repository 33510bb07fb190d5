"""Our IK alone on the Fetch sets of ``benchmarks/ik.py``: queries per second, median of repeats.

For comparing two versions of the solver on the same poses, run it under each (for example an
older commit checked out with ``git worktree`` and put first on ``PYTHONPATH``), alternately.
Prints success and the sum of all joint values, so results can be compared too.

    python benchmarks/ik_timing.py [--threads 1] [--repeats 3] [--n 10000]
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
from pathlib import Path

import numba
import numpy as np

sys.path.insert(0, str(Path(__file__).parent))
from ik import grid_poses, known_poses  # noqa: E402

from reachgrasp.robots.ik import IKSolver  # noqa: E402
from reachgrasp.robots.registry import load_robot  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--n", type=int, default=10_000)
    args = ap.parse_args()
    r = load_robot("fetch")
    rng = np.random.default_rng(7)  # the pose sets of benchmarks/ik.py
    solver = IKSolver(r.model, r.collision)
    sets = {"known": known_poses(r.model, r.collision, args.n, rng),
            "grid": grid_poses("fetch", args.n, rng)}
    numba.set_num_threads(args.threads)
    solver.solve(sets["grid"][:4])  # compile / load the cache
    for name in ("grid", "known"):
        T = sets[name]
        ts = []
        for _ in range(args.repeats):
            t = time.perf_counter()
            res = solver.solve(T, seed=0)
            ts.append(time.perf_counter() - t)
        print(f"{name:5} threads {args.threads}: {len(T) / statistics.median(ts):8.0f} q/s, "
              f"success {res.success.mean():.4f}, sum of q {np.nansum(res.q):.6f}", flush=True)


if __name__ == "__main__":
    main()
