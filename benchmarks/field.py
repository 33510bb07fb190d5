"""Benchmark: ReachabilityField value+gradient queries per second on one core.

Usage::

    python benchmarks/field.py [--grid fetch-paper] [--n 1000000] [--repeats 5] [--threads 1]

Queries are uniform random poses inside the grid box (x, y, z) with angles in [-pi, pi), in
(N, 6) xyz+rpy form; the (N, 4, 4) matrix path (which adds the rpy conversion in numpy) is
timed as well. Reports the median over repeats.
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
from pathlib import Path

import numba
import numpy as np

from reachgrasp.reachability.field import ReachabilityField
from reachgrasp.reachability.grid import preset
from reachgrasp.reachability.sdf import compute_sdf
from reachgrasp.transforms import pose_from_xyz_rpy

sys.path.insert(0, str(Path(__file__).parent))
from sdf import synthetic_map  # noqa: E402


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--grid", default="fetch-paper")
    ap.add_argument("--n", type=int, default=1_000_000)
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--threads", type=int, default=1)
    args = ap.parse_args(argv)

    spec = preset(args.grid)
    sdf, _ = compute_sdf(synthetic_map(spec), spec)
    field = ReachabilityField(spec, sdf)
    numba.set_num_threads(args.threads)
    rng = np.random.default_rng(0)
    P = np.empty((args.n, 6))
    hi = spec.mins + (np.array(spec.shape) - 1) * spec.steps
    P[:, :3] = rng.uniform(spec.mins[:3], hi[:3], (args.n, 3))
    P[:, 3:] = rng.uniform(-np.pi, np.pi, (args.n, 3))
    field.value_and_gradient(P[:10])  # compile / load cache
    field.value(P[:10])

    def rate(fn, X):
        ts = []
        for _ in range(args.repeats):
            t0 = time.perf_counter()
            fn(X)
            ts.append(time.perf_counter() - t0)
        return len(X) / statistics.median(ts)

    print(f"grid {args.grid} {spec.shape}, N = {args.n:,}, numba threads = "
          f"{numba.get_num_threads()}, median of {args.repeats}")
    print(f"value+gradient, (N,6) rpy : {rate(field.value_and_gradient, P) / 1e6:6.2f} M/s")
    print(f"value only,     (N,6) rpy : {rate(field.value, P) / 1e6:6.2f} M/s")
    m = min(args.n, 200_000)
    T = pose_from_xyz_rpy(P[:m, :3], P[:m, 3:])
    print(f"value+gradient, (N,4,4)   : {rate(field.value_and_gradient, T) / 1e6:6.2f} M/s")


if __name__ == "__main__":
    main()
