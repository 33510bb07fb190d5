"""Benchmark: ranking an existing grasp list in fast mode (SDF only) and verified mode (IK).

Random hand poses around the object of a bundled scene stand in for a grasp list from
another planner (GraspIt!, a learned sampler). Fast mode is one batched field query plus
the sort; verified mode adds collision-aware IK for every kept grasp. Reports the median of
``--repeats`` runs.

    python benchmarks/ranking.py [--scene fetch/mustard_0] [--n 10000] [--verify-n 500]
"""

from __future__ import annotations

import argparse
import statistics
import time

import numpy as np

from reachgrasp.transforms import pose_from_xyz_rpy
from reachgrasp.workspace.prepare import prepare
from reachgrasp.workspace.ranking import rank_grasps
from reachgrasp.workspace.scene import load_scene


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scene", default="fetch/mustard_0")
    ap.add_argument("--n", type=int, default=10_000, help="grasps ranked in fast mode")
    ap.add_argument("--verify-n", type=int, default=500, help="grasps ranked in verified mode")
    ap.add_argument("--repeats", type=int, default=5)
    args = ap.parse_args(argv)

    ps = prepare(load_scene(args.scene))
    rng = np.random.default_rng(0)
    P = pose_from_xyz_rpy(rng.uniform(-0.15, 0.15, (args.n, 3)) + [0, 0, 0.1],
                          rng.uniform(-np.pi, np.pi, (args.n, 3)))
    grasps = [{"pose_object": p, "epsilon": float(e)}
              for p, e in zip(P, rng.uniform(-1, 0.3, args.n), strict=True)]
    rank_grasps(ps, grasps[:10])  # warm the compiled kernels

    def median_time(gs, verify):
        ts = []
        for _ in range(args.repeats):
            t = time.perf_counter()
            ranking = rank_grasps(ps, gs, verify=verify)
            ts.append(time.perf_counter() - t)
        return statistics.median(ts), ranking

    t_fast, ranking = median_time(grasps, False)
    print(f"scene {args.scene}: fast mode, {args.n:,} grasps: {t_fast * 1e3:.1f} ms "
          f"(median of {args.repeats}), {ranking.kept:,} kept (SDF > threshold)")
    sub = grasps[:args.verify_n]
    t_ver, ranking_v = median_time(sub, True)
    n_ik = sum(bool(r.ik_reachable) for r in ranking_v.grasps)
    print(f"verified mode, {len(sub):,} grasps: {t_ver:.2f} s, {n_ik} reachable by IK")


if __name__ == "__main__":
    main()
