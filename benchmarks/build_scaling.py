"""Map build scaling: the Ray executor against the local executor, and a fetch-dense forecast.

Peer: ``reachgrasp.executors.LocalPool`` (this process, numba threads), run in
the same process and alternated with the Ray runs.

    nice python benchmarks/build_scaling.py --sections compare --repeats 3
    nice python benchmarks/build_scaling.py --sections dense startup

Sections:

* ``compare``: fetch-paper with the local executor (2 threads), with Ray on its own local
  instance with 2 CPUs and with 1 CPU (started and stopped by each build, as the CLI does);
  modes alternate, rotated each repeat; medians; every map is compared with the first one.
* ``dense``: on a running 2-CPU instance, the per-task overhead (no-op tasks and tasks that
  return one fetch-dense chunk's arrays), the driver's cost per finished chunk (chunk store
  write), the per-chunk cost of a regular sample of fetch-dense chunks (one thread each), the
  SDF of a 21.6 M-cell map, and from them the predicted fetch-dense build on 8, 32, 128 workers.
* ``startup``: per-worker start cost with the numba kernel cache warm and cold (empty cache).

Results are printed as tables and written to ``--out`` (JSON).
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import tempfile
import time
from functools import partial
from pathlib import Path

import numpy as np

from reachgrasp.executors import RayPool
from reachgrasp.reachability.build import (
    BUILD_IK_SETTINGS,
    ChunkResult,
    ChunkTask,
    _write_chunk,
    build_map,
    chunk_count,
)
from reachgrasp.reachability.grid import preset
from reachgrasp.reachability.sdf import compute_sdf
from reachgrasp.robots.registry import load_robot


def same_map(a, b) -> bool:
    return bool(np.array_equal(a.reachable, b.reachable)
                and np.array_equal(a.joint_values, b.joint_values)
                and np.array_equal(a.joint_indices, b.joint_indices))


def compare(robot, repeats: int, modes: list[str]) -> dict:
    spec = preset("fetch-paper")
    build_map(robot, preset("test-coarse"), progress=False, workers=2)  # kernels loaded
    runs = {m: [] for m in modes}
    ref = None
    identical = True
    for r in range(repeats):
        order = modes[r % len(modes):] + modes[:r % len(modes)]
        for mode in order:
            ex = None if mode == "local" else RayPool(num_cpus=int(mode[3:]))
            t0 = time.perf_counter()
            m = build_map(robot, spec, seed=0, workers=2, executor=ex, progress=False)
            wall = time.perf_counter() - t0
            rec = dict(wall=wall, build=m.timings["build_seconds"],
                       chunk_sum=m.timings["chunk_seconds_sum"],
                       xy=m.timings["xy_propagation_seconds"], sdf=m.timings["sdf_seconds"])
            if ex is not None:
                tasks = ex.tasks
                first = [t for t in tasks if t.first_in_worker]
                rec.update(init=ex.init_seconds, first_task=max(t.seconds for t in first),
                           chunk_median=float(np.median([t.seconds for t in tasks
                                                         if not t.first_in_worker])))
            if ref is None:
                ref = m
            identical &= same_map(m, ref)
            runs[mode].append(rec)
            print(f"  repeat {r} {mode:6} wall {wall:7.2f} s  " +
                  "  ".join(f"{k} {v:.2f}" for k, v in rec.items() if k != "wall"), flush=True)
    med = {m: {k: float(np.median([x[k] for x in v])) for k in v[0]} for m, v in runs.items()}
    print(f"\nfetch-paper ({spec.n_cells:,} poses, {chunk_count(spec)} chunks), {repeats} "
          f"repeats, medians; all maps identical: {identical}")
    print(f"{'mode':8} {'wall s':>8} {'vs local':>9} {'ray.init s':>10} {'first task s':>12} "
          f"{'chunk s':>8} {'xy s':>6}")
    base = med.get("local", {}).get("wall", float("nan"))
    for m, d in med.items():
        print(f"{m:8} {d['wall']:8.2f} {d['wall'] / base:9.3f} {d.get('init', 0):10.2f} "
              f"{d.get('first_task', 0):12.2f} {d.get('chunk_median', 0):8.3f} {d['xy']:6.2f}")
    if "ray2" in med:
        d = med["ray2"]
        print(f"ray2 without ray.init: {d['wall'] - d['init']:.2f} s "
              f"({(d['wall'] - d['init']) / base:.3f} x local)")
    if "ray1" in med and "ray2" in med:
        a, b = med["ray1"], med["ray2"]
        print(f"1 -> 2 workers: wall speed-up {a['wall'] / b['wall']:.2f}x, without ray.init "
              f"{(a['wall'] - a['init']) / (b['wall'] - b['init']):.2f}x")
    return dict(runs=runs, medians=med, identical=identical)


class _Timed:
    """Runs a chunk task; returns its result and the worker's CPU seconds for it."""

    def __init__(self, task):
        self.task = task

    def __call__(self, c):
        t = time.process_time()
        r = self.task(c)
        return r, time.process_time() - t


def _xy_candidates(reachable: np.ndarray) -> int:
    """Unreachable cells with a reachable x or y neighbour (the xy propagation's first pass)."""
    r = reachable
    nb = np.zeros_like(r)
    nb[1:] |= r[:-1]
    nb[:-1] |= r[1:]
    nb[:, 1:] |= r[:, :-1]
    nb[:, :-1] |= r[:, 1:]
    return int(np.count_nonzero(nb & ~r))


def _simulate(costs: np.ndarray, workers: int, start: float) -> float:
    """Makespan of tasks taken in order by the first free of ``workers`` workers."""
    free = np.full(workers, start)
    for c in costs:
        k = int(np.argmin(free))
        free[k] += c
    return float(free.max())


def dense(robot, sample_step: tuple[int, int], paper_xy: float | None,
          worker_start: float | None) -> dict:
    spec = preset("fetch-dense")
    paper = preset("fetch-paper")
    nx, ny = spec.shape[:2]
    m = int(np.prod(spec.shape[2:]))
    dof = robot.model.dof
    pool = RayPool(num_cpus=2)
    with pool.session():
        # warm the workers: reachgrasp imported, IK kernels loaded
        list(pool.imap_unordered(ChunkTask(robot, paper, 0, BUILD_IK_SETTINGS), [0, 1, 2, 3]))
        n = 400
        t0 = time.perf_counter()
        list(pool.imap_unordered(abs, range(n)))
        noop = (time.perf_counter() - t0) / n
        make = partial(np.zeros, dtype=np.float32)
        t0 = time.perf_counter()
        list(pool.imap_unordered(make, [(m, dof + 1)] * 100))
        payload = (time.perf_counter() - t0) / 100
        ix = np.arange(sample_step[0] // 2, nx, sample_step[0])
        iy = np.arange(sample_step[1] // 2, ny, sample_step[1])
        sample = [int(a * ny + b) for a in ix for b in iy]
        task = _Timed(ChunkTask(robot, spec, 0, BUILD_IK_SETTINGS))
        t0 = time.perf_counter()
        out = {i: r for i, r in pool.imap_unordered(task, sample)}
        sample_wall = time.perf_counter() - t0
    results = {i: r for i, (r, _) in out.items()}
    cost = {sample[i]: r.seconds for i, r in results.items()}
    cpu_cost = {sample[i]: c for i, (_, c) in out.items()}
    reach = {sample[i]: float(r.reachable.mean()) for i, r in results.items()}
    # driver: one finished chunk written to the chunk store (npz + fsync)
    d = Path(tempfile.mkdtemp(prefix="rg-chunks-"))
    r0 = next(iter(results.values()))
    t0 = time.perf_counter()
    for c in range(20):
        _write_chunk(d, "k", ChunkResult(c, r0.reachable, r0.q, 0.0))
    write = (time.perf_counter() - t0) / 20
    shutil.rmtree(d, ignore_errors=True)
    # SDF of a 21.6 M-cell map: fetch-paper's map upsampled 2x in x, y, z, pitch and yaw
    from reachgrasp.reachability.cache import cached_map

    pm = cached_map("fetch", "fetch-paper")
    up = pm.reachable
    for ax in (0, 1, 2, 4, 5):
        up = np.repeat(up, 2, axis=ax)
    t0 = time.perf_counter()
    compute_sdf(up, spec)
    sdf_s = time.perf_counter() - t0
    # every chunk's cost from the nearest sampled column
    sx = np.array([c // ny for c in sample])
    sy = np.array([c % ny for c in sample])
    near = np.array([np.argmin((sx - a) ** 2 + (sy - b) ** 2)
                     for a, b in (divmod(c, ny) for c in range(nx * ny))])
    walls = np.array([cost[c] for c in sample])
    cpus = np.array([cpu_cost[c] for c in sample])
    # the driver's xy propagation: fetch-paper's time scaled by the first-pass candidates
    cand_paper = _xy_candidates(pm.reachable)
    cand_dense = _xy_candidates(up)
    xy = paper_xy * cand_dense / cand_paper if paper_xy else float("nan")
    print(f"\nper-task overhead (2 workers): no-op {noop * 1e3:.2f} ms per task at the driver; "
          f"returning one dense chunk ({m:,} cells: bool + float32 q) {payload * 1e3:.2f} ms")
    print(f"driver: chunk store write per dense chunk {write * 1e3:.2f} ms")
    print(f"fetch-dense sample: {len(sample)} of {nx * ny} chunks in {sample_wall:.1f} s on 2 "
          f"workers (shared machine); per-chunk wall s (1 thread) median "
          f"{np.median(walls):.2f}, mean {walls.mean():.2f}, max {walls.max():.2f}; CPU s "
          f"median {np.median(cpus):.2f}, mean {cpus.mean():.2f}, max {cpus.max():.2f}; "
          f"reachable {np.mean(list(reach.values())):.1%}")
    print(f"all chunks (nearest sampled column): {walls[near].sum():.0f} wall-s, "
          f"{cpus[near].sum():.0f} CPU-s; SDF of 21.6 M cells {sdf_s:.2f} s; xy propagation "
          f"(driver): {cand_dense:,} vs {cand_paper:,} first-pass candidates -> {xy:.1f} s "
          f"from fetch-paper's {paper_xy} s")
    over = max(noop, payload)
    start_s = worker_start or 0.0
    tail = (xy if np.isfinite(xy) else 0.0) + sdf_s
    driver = nx * ny * (write + noop)
    pred = {}
    print(f"\npredicted fetch-dense build (worker start {start_s:.1f} s + chunks, or the "
          f"driver if slower, + xy {xy:.1f} s + SDF {sdf_s:.1f} s):")
    print(f"{'workers':>7} {'chunks (wall) s':>15} {'total (wall) s':>14} "
          f"{'chunks (CPU) s':>14} {'total (CPU) s':>13}")
    for w in (2, 8, 32, 128):
        sw = _simulate(walls[near] + over, w, start_s)
        sc = _simulate(cpus[near] + over, w, start_s)
        pred[w] = dict(chunks_wall=sw, total_wall=max(sw, driver) + tail, chunks_cpu=sc,
                       total_cpu=max(sc, driver) + tail)
        print(f"{w:7d} {sw:15.1f} {pred[w]['total_wall']:14.1f} {sc:14.1f} "
              f"{pred[w]['total_cpu']:13.1f}")
    print("wall: worker speed as measured here (shared machine); CPU: an unshared core of "
          "this machine. ray.init / connect not included.")
    return dict(noop=noop, payload=payload, write=write, sample=sample, cost=cost,
                cpu_cost=cpu_cost, reachable=reach, sample_wall=sample_wall, sdf=sdf_s, xy=xy,
                xy_candidates=[cand_paper, cand_dense], predicted=pred)


def startup(robot) -> dict:
    paper = preset("fetch-paper")
    out = {}
    for label in ("warm", "cold"):
        saved = os.environ.get("REACHGRASP_CACHE")
        tmp = None
        if label == "cold":
            tmp = tempfile.mkdtemp(prefix="rg-cold-cache-")
            os.environ["REACHGRASP_CACHE"] = tmp  # workers inherit it: an empty kernel cache
        try:
            pool = RayPool(num_cpus=2)
            with pool.session():
                t0 = time.perf_counter()
                first_result = None
                for _ in pool.imap_unordered(ChunkTask(robot, paper, 0, BUILD_IK_SETTINGS),
                                             list(range(100, 112))):
                    if first_result is None:
                        first_result = time.perf_counter() - t0
                tasks = pool.tasks
            init = pool.init_seconds
        finally:
            if saved is None:
                os.environ.pop("REACHGRASP_CACHE", None)
            else:
                os.environ["REACHGRASP_CACHE"] = saved
            if tmp is not None:
                shutil.rmtree(tmp, ignore_errors=True)
        later = float(np.median([t.seconds for t in tasks if not t.first_in_worker]))
        first = [t for t in tasks if t.first_in_worker]
        out[label] = dict(init=init, first_result=first_result, chunk_median=later,
                          fetch=[t.fetch_seconds for t in first],
                          kernels=[t.seconds - t.fetch_seconds - later for t in first],
                          first_task=[t.seconds for t in first])
    print(f"\n{'cache':6} {'ray.init s':>10} {'1st result s':>12} {'unpickle+imports s':>18} "
          f"{'kernels s':>10} {'later chunk s':>13}")
    for label, d in out.items():
        print(f"{label:6} {d['init']:10.2f} {d['first_result']:12.2f} "
              f"{'/'.join(f'{x:.2f}' for x in d['fetch']):>18} "
              f"{'/'.join(f'{x:.1f}' for x in d['kernels']):>10} {d['chunk_median']:13.3f}")
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sections", nargs="+", default=["compare", "dense", "startup"],
                    choices=["compare", "dense", "startup"])
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--modes", nargs="+", default=["local", "ray2", "ray1"],
                    choices=["local", "ray1", "ray2"])
    ap.add_argument("--sample-step", type=int, nargs=2, default=[4, 7],
                    help="fetch-dense sample: every Nth x and Mth y column")
    ap.add_argument("--paper-xy", type=float, default=None,
                    help="fetch-paper's xy propagation seconds (default: from compare)")
    ap.add_argument("--out", default="build_scaling.json")
    args = ap.parse_args()
    robot = load_robot("fetch")
    res = json.loads(Path(args.out).read_text()) if Path(args.out).exists() else {}
    if "compare" in args.sections:
        res["compare"] = compare(robot, args.repeats, args.modes)
    if "startup" in args.sections:
        res["startup"] = startup(robot)
    if "dense" in args.sections:
        xy = args.paper_xy
        if xy is None and "compare" in res:
            xy = res["compare"]["medians"].get("local", {}).get("xy")
        start = res.get("startup", {}).get("warm", {}).get("first_result")
        res["dense"] = dense(robot, tuple(args.sample_step), xy, start)
    Path(args.out).write_text(json.dumps(res, indent=1, default=str))
    print(f"-> {args.out}")


if __name__ == "__main__":
    main()
