"""Reachability build benchmark: fetch-paper build time, reachable count, and a re-check.

Builds the Fetch map on the paper's grid (x 0..1.2, y -1.1..1.1, z 0..2 m at 0.1 m; roll pi,
pitch/yaw pi/4; 675,840 poses), then re-checks 2,000 random cells two ways:
(a) our IK with 20x the build's IK budget, (b) TRAC-IK (5 ms, up to 5 random seeds while the
answer collides) plus our collision check. Prints the disagreement rates.

    python benchmarks/build.py [--map existing.reach] [--grid fetch-paper] [--n 2000]
"""

from __future__ import annotations

import argparse
import sys
import time
from dataclasses import replace
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).parent))

from ik import run_tracik, verify  # noqa: E402

from reachgrasp.reachability.build import BUILD_IK_SETTINGS, build_map  # noqa: E402
from reachgrasp.reachability.grid import preset  # noqa: E402
from reachgrasp.reachability.storage import load, save  # noqa: E402
from reachgrasp.robots.ik import IKSolver  # noqa: E402
from reachgrasp.robots.registry import load_robot  # noqa: E402

PAPER_REACHABLE = 102_692


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--map", help="re-check an existing .reach instead of building")
    ap.add_argument("--grid", default="fetch-paper")
    ap.add_argument("--n", type=int, default=2000, help="cells to re-check")
    ap.add_argument("--save", help="write the built map here")
    args = ap.parse_args()
    spec = preset(args.grid)
    robot = load_robot("fetch", tip=spec.link)
    if args.map:
        rmap = load(args.map, expect_model_hash=robot.model.model_hash)
    else:
        t = time.perf_counter()
        rmap = build_map(robot, spec, progress=False)
        print(f"build wall time {time.perf_counter() - t:.1f} s")
        if args.save:
            save(rmap, args.save)
    n_cells = rmap.spec.n_cells
    print(f"grid {args.grid}: {n_cells:,} cells, reachable {rmap.n_reachable:,} "
          f"({rmap.n_reachable / n_cells:.1%}); paper (MoveIt IK): {PAPER_REACHABLE:,} "
          f"({PAPER_REACHABLE / 675_840:.1%})")
    print(f"build_seconds {rmap.timings['build_seconds']:.1f}, sdf_seconds "
          f"{rmap.timings['sdf_seconds']:.3f}, cells/s {rmap.timings['cells_per_second']:.0f}")

    rng = np.random.default_rng(2024)
    cells = rng.choice(n_cells, size=args.n, replace=False)
    T = rmap.spec.matrices_of(cells)
    stored = rmap.reachable.ravel()[cells]
    big = replace(BUILD_IK_SETTINGS, restarts=20 * (BUILD_IK_SETTINGS.restarts + 1),
                  collision_restarts=20 * BUILD_IK_SETTINGS.collision_restarts,
                  max_iterations=2 * BUILD_IK_SETTINGS.max_iterations)
    t = time.perf_counter()
    res = IKSolver(robot.model, robot.collision, big).solve(T, seed=99)
    t_big = time.perf_counter() - t
    qt, t_tr = run_tracik(robot.model, robot.collision, robot.model.urdf_text, T, 5,
                          np.random.default_rng(5))
    tr = verify(robot.model, robot.collision, T, qt)
    rows = [("our IK, 20x budget", res.success, t_big), ("TRAC-IK + our collision", tr, t_tr)]
    print(f"\nre-check of {args.n} random cells (map says {stored.sum()} reachable)")
    print(f"{'checker':26} {'reachable':>9} {'disagree':>9} {'map+ chk-':>9} {'map- chk+':>9} "
          f"{'seconds':>8}")
    for name, ok, dt in rows:
        print(f"{name:26} {ok.sum():9d} {np.mean(ok != stored):9.4f} "
              f"{np.sum(stored & ~ok):9d} {np.sum(~stored & ok):9d} {dt:8.1f}")


if __name__ == "__main__":
    main()
