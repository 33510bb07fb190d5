"""Benchmark: our exact EDT signed distance field vs scikit-fmm, side by side.

Usage::

    python benchmarks/sdf.py [--grids fetch-paper fetch-dense] [--repeats 3] [--map FILE.reach]
                             [--fmm-repeats 1] [--ratio 1.0] [--hand SPHERES.npz]
                             [--no-fmm] [--no-rss] [--no-embed]

For each grid a synthetic but realistic map is built (see :func:`synthetic_map`) unless
``--map`` gives a stored reachability file. Reports median wall time, peak memory of the call
(tracemalloc: numpy allocations made during the call; scikit-fmm's internal C++ buffers are not
seen by it), the peak resident set size of a fresh child process that builds the map and runs
one SDF (``RSS``, whole process including the interpreter, numba and the map), sign agreement
with scikit-fmm and the largest and mean |difference| (grid-cell units).
"""

from __future__ import annotations

import argparse
import resource
import statistics
import subprocess
import sys
import time
import tracemalloc

import numpy as np

from reachgrasp.reachability.grid import GridSpec, preset
from reachgrasp.reachability.sdf import compute_sdf


def synthetic_map(spec: GridSpec, shoulder=(0.05, 0.0, 1.0)) -> np.ndarray:
    """A reachable shell around a shoulder point whose outer radius depends on orientation.

    A pose is reachable when its distance ``rho`` from the shoulder satisfies
    ``0.3 < rho < 0.55 + 0.35 * (a . u) + 0.05 * cos(roll)``, with ``a`` the hand approach
    (x) axis and ``u`` the unit vector from the shoulder to the position: reaching outward is
    easy, reaching back towards the body is not.
    """
    ax = spec.axes()
    X, Y, Z = np.meshgrid(*ax[:3], indexing="ij")
    d = np.stack([X - shoulder[0], Y - shoulder[1], Z - shoulder[2]], axis=-1)
    rho = np.linalg.norm(d, axis=-1)
    u = d / np.maximum(rho, 1e-9)[..., None]
    R, P, W = np.meshgrid(*ax[3:], indexing="ij")
    a = np.stack([np.cos(P) * np.cos(W), np.cos(P) * np.sin(W), -np.sin(P)], axis=-1)
    out = np.empty(spec.shape, dtype=bool)
    roll_term = 0.05 * np.cos(R)
    for i in range(spec.shape[0]):  # per x slice keeps memory small on dense grids
        dot = np.einsum("yzk,rpwk->yzrpw", u[i], a)
        r_out = 0.55 + 0.35 * dot + roll_term[None, None]
        rr = rho[i][:, :, None, None, None]
        out[i] = (rr > 0.3) & (rr < r_out)
    return out


def _measure(fn, repeats):
    times, peak, result = [], 0, None
    for _ in range(repeats):
        tracemalloc.start()
        t0 = time.perf_counter()
        result = fn()
        times.append(time.perf_counter() - t0)
        peak = max(peak, tracemalloc.get_traced_memory()[1])
        tracemalloc.stop()
    return statistics.median(times), peak, result


def _child(grid: str, method: str, ratio: float) -> None:
    spec = preset(grid)
    compute_sdf(synthetic_map(spec), spec, ratio=ratio, method=method)
    print(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss)  # KiB on Linux


def _rss_mib(grid: str, method: str, ratio: float) -> float:
    out = subprocess.run([sys.executable, __file__, "--child", grid, method, str(ratio)],
                         check=True, capture_output=True, text=True).stdout
    return int(out.split()[-1]) / 1024.0


def _bench_embed(repeats: int, map_path=None, hand=None) -> None:
    """Time embed_obstacles (two obstacles, SDF regeneration included) on fetch-paper."""
    from reachgrasp.geometry.shapes import shape_from_dict
    from reachgrasp.reachability.obstacles import embed_obstacles
    from reachgrasp.reachability.storage import ReachabilityMap, load

    if map_path:
        rmap = load(map_path)
    else:
        spec = preset("fetch-paper")
        rmap = ReachabilityMap(spec, synthetic_map(spec)).with_sdf()
    obstacles = [shape_from_dict({"type": "box", "size": [0.6, 1.2, 0.05], "xyz": [0.8, 0, 0.9]}),
                 shape_from_dict({"type": "cylinder", "radius": 0.05, "length": 0.3,
                                  "xyz": [0.5, 0.3, 1.05]})]
    # default: a 6-sphere parallel-gripper-like hand along the approach (x) axis, link frame
    if hand is None:
        hand = (np.array([[0.0, 0, 0], [0.08, 0, 0], [0.14, 0.04, 0], [0.14, -0.04, 0],
                          [0.18, 0.04, 0], [0.18, -0.04, 0]]),
                np.array([0.06, 0.05, 0.02, 0.02, 0.015, 0.015]))
    embed_obstacles(rmap, obstacles)  # warm-up
    for label, kw in (("cells (paper rule)", {}), ("cells + hand spheres", {"hand": hand})):
        t, _, new = _measure(lambda kw=kw: embed_obstacles(rmap, obstacles, margin=0.02, **kw),
                             repeats)
        print(f"embed 2 obstacles, {label} ({len(hand[1]) if 'hand' in kw else 0} spheres): "
              f"{t:.3f} s "
              f"({new.build['embedded_obstacles'][0]['cells_removed']:,} cells removed, "
              f"SDF {new.sdf_info['seconds']:.3f} s)", flush=True)


def main(argv=None):
    if argv is None and len(sys.argv) > 1 and sys.argv[1] == "--child":
        _child(sys.argv[2], sys.argv[3], float(sys.argv[4]))
        return
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--grids", nargs="+", default=["fetch-paper", "fetch-dense"])
    ap.add_argument("--map", default=None, help="a stored .reach file instead of synthetic maps")
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--fmm-repeats", type=int, default=1)
    ap.add_argument("--ratio", type=float, default=1.0)
    ap.add_argument("--no-fmm", action="store_true", help="skip scikit-fmm")
    ap.add_argument("--no-rss", action="store_true", help="skip the child-process RSS runs")
    ap.add_argument("--no-embed", action="store_true", help="skip the obstacle-embedding timing")
    ap.add_argument("--hand", help=".npz with hand spheres 'centers' (K,3), 'radii' (K,) in the "
                    "reachability-link frame for the embedding timing")
    args = ap.parse_args(argv)

    import numba

    print(f"numba threads: {numba.get_num_threads()}")
    cases = []
    if args.map:
        from reachgrasp.reachability.storage import load

        m = load(args.map)
        from pathlib import Path

        cases.append((Path(args.map).name[:15], m.spec, m.reachable))
    else:
        for g in args.grids:
            spec = preset(g)
            cases.append((g, spec, synthetic_map(spec)))
    # warm up the numba kernels (compile / cache load) outside the timings
    small = preset("test-coarse")
    compute_sdf(synthetic_map(small), small, ratio=args.ratio)

    rows = []
    for name, spec, reach in cases:
        print(f"{name}: shape {spec.shape}, {reach.size:,} cells, "
              f"{int(reach.sum()):,} reachable", flush=True)
        t_e, m_e, (s_e, _) = _measure(
            lambda reach=reach, spec=spec: compute_sdf(reach, spec, ratio=args.ratio),
            args.repeats)
        rss_e = float("nan") if (args.map or args.no_rss) else _rss_mib(name, "edt", args.ratio)
        print(f"  edt: {t_e:.3f} s, peak {m_e / 2**20:.0f} MiB, RSS {rss_e:.0f} MiB", flush=True)
        row = [name, reach.size, t_e, m_e, rss_e]
        if not args.no_fmm:
            t_f, m_f, (s_f, _) = _measure(
                lambda reach=reach, spec=spec: compute_sdf(reach, spec, ratio=args.ratio,
                                                           method="fmm"),
                args.fmm_repeats)
            agree = float(np.mean(np.sign(s_e) == np.sign(s_f)))
            diff = float(np.abs(s_e - s_f).max())
            mean_diff = float(np.abs(s_e - s_f).mean())
            rss_f = (float("nan") if (args.map or args.no_rss)
                     else _rss_mib(name, "fmm", args.ratio))
            print(f"  fmm: {t_f:.3f} s, peak {m_f / 2**20:.0f} MiB, RSS {rss_f:.0f} MiB",
                  flush=True)
            row += [t_f, m_f, rss_f, agree, diff, mean_diff]
        rows.append(row)

    if not args.no_embed and (args.map or "fetch-paper" in args.grids):
        hand = None
        if args.hand:
            with np.load(args.hand) as d:
                hand = (d["centers"], d["radii"])
        _bench_embed(args.repeats, args.map, hand)

    print()
    hdr = (f"{'grid':<16}{'cells':>12}{'edt s':>9}{'edt MiB':>9}{'edt RSS':>9}"
           + ("" if args.no_fmm else
              f"{'fmm s':>9}{'fmm MiB':>9}{'fmm RSS':>9}{'speedup':>9}{'sign ok':>9}"
              f"{'max|d|':>8}{'mean|d|':>8}"))
    print(hdr)
    for r in rows:
        line = f"{r[0]:<16}{r[1]:>12,}{r[2]:>9.3f}{r[3] / 2**20:>9.0f}{r[4]:>9.0f}"
        if not args.no_fmm:
            line += (f"{r[5]:>9.2f}{r[6] / 2**20:>9.0f}{r[7]:>9.0f}{r[5] / r[2]:>8.1f}x"
                     f"{r[8]:>9.5f}{r[9]:>8.3f}{r[10]:>8.3f}")
        print(line)


if __name__ == "__main__":
    main()
