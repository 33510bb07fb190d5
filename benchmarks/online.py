"""Benchmark: online planning (issue 16's targets); a script, not a test.

Sections (each prints a table; the peer of each is named in it):

* ``scene``: a new scene to 20 IK-verified grasps in a warm process (``prepare`` with the
  arm rule, then ``plan_scene`` with the ``verified`` and the default ``useful`` selection),
  per bundled scene; peer: the same with the previous arm rule (every cell whose stored
  configuration hits the scene solved again by IK, ``embed_obstacles(arm=...)``).
* ``move``: one obstacle of ``fetch/crowded`` moved (``PreparedScene.move_obstacle``), each
  result checked equal to a fresh embedding and to a full SDF recompute; peer: embedding the
  moved scene from scratch.
* ``service``: 200 plan requests from 4 concurrent clients to ``reachgrasp serve`` on
  127.0.0.1, every answer checked against an in-process plan of the same request (the
  service's own request parser, so the same selection and defaults); peers: one in-process
  plan, and the same clients and requests in process on as many threads as the service has
  workers (the load without HTTP and JSON).
* ``cli``: wall time of ``reachgrasp plan --scene fetch/crowded`` with warm caches.
* ``cold`` (only with ``--cold``): the first plan with an empty numba cache, and after
  ``reachgrasp warmup``.

    python benchmarks/online.py [--sections scene move service cli] [--every 3] [--cold]
"""

from __future__ import annotations

import argparse
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import threading
import time
import warnings

import numpy as np


def host_probe() -> float:
    """Milliseconds (best of 5) of a fixed workload that uses no reachgrasp code: a
    pure-Python loop, a NumPy sort and a random gather from 64 MB. This machine's speed
    drifts by up to 2x within an hour; the probe, printed at the start and the end, says
    how fast it was."""
    rng = np.random.default_rng(0)
    a = rng.random(200_000)
    big = rng.random(8_000_000)  # 64 MB, gathered at random: memory latency
    idx = rng.integers(0, len(big), 1_000_000)
    best = np.inf
    for _ in range(5):
        t = time.perf_counter()
        sum(i * i for i in range(200_000))
        np.sort(a)
        big.take(idx)
        best = min(best, time.perf_counter() - t)
    return 1e3 * best


def _med(v):
    return float(np.median(v)) if len(v) else float("nan")


def scene_section(robots, every: int, steps: int, peer: bool) -> None:
    from reachgrasp.grasping.planner import PlannerConfig
    from reachgrasp.reachability.obstacles import embed_obstacles
    from reachgrasp.workspace.planning import plan_scene
    from reachgrasp.workspace.prepare import prepare
    from reachgrasp.workspace.scene import bundled_scenes, load_scene

    print("\n### New scene to 20 IK-verified grasps (warm process, 10,000 steps)\n")
    print("`verified`: PlannerConfig's defaults, twice the grasps planned, IK after; `useful`: "
          "the default selection (IK inside the planner, its retries and restarts).\n")
    print("| robot | selection | scenes | prepare s (median / max) | plan + verify s | total s "
          "(median / max) | grasps with q and force closure (min) | arm rule removes (median) "
          "| peer: previous arm rule, prepare s (median) / removes |")
    print("|---|---|---|---|---|---|---|---|---|")
    for robot in robots:
        names = [n for n in bundled_scenes() if n.startswith(robot + "/")][::every]
        for select in ("verified", "useful"):
            cfg = PlannerConfig(steps=steps, seed=0) if select == "verified" else None
            ps = prepare(load_scene(names[0]))
            plan_scene(ps, config=cfg, select=select, steps=steps, seed=0)  # warm-up
            prep, plan, tot, nq, rem, old_t, old_rem = [], [], [], [], [], [], []
            for n in names:
                t0 = time.perf_counter()
                ps = prepare(load_scene(n))
                t1 = time.perf_counter()
                res = plan_scene(ps, config=cfg, select=select, steps=steps, seed=0)
                t2 = time.perf_counter()
                prep.append(t1 - t0)
                plan.append(t2 - t1)
                tot.append(t2 - t0)
                nq.append(sum(c.q is not None and g.force_closure
                              for c, g in zip(res.checks, res.plan.grasps, strict=True)))
                rem.append(ps.rmap_embedded.build["embedded_obstacles"][-1][
                    "cells_removed_by_arm"])
                if peer and select == "verified":
                    shapes = ps.scene.world_shapes()
                    t = time.perf_counter()
                    m = embed_obstacles(ps.rmap, shapes,
                                        arm=(ps.collision, [s.name for s in shapes]))
                    old_t.append(time.perf_counter() - t)
                    old_rem.append(m.build["embedded_obstacles"][-1]["cells_removed_by_arm"])
            peer_s = f"{_med(old_t):.2f} / {int(_med(old_rem))}" if old_t else "-"
            print(f"| {robot} | {select} | {len(names)} | {_med(prep):.3f} / {max(prep):.3f} | "
                  f"{_med(plan):.3f} | {_med(tot):.3f} / {max(tot):.3f} | {min(nq)} | "
                  f"{int(_med(rem))} | {peer_s} |", flush=True)


def move_section(moves: int) -> None:
    from reachgrasp.errors import InputError
    from reachgrasp.reachability.embedding import SceneEmbedding
    from reachgrasp.reachability.sdf import compute_sdf
    from reachgrasp.workspace.prepare import prepare
    from reachgrasp.workspace.scene import load_scene

    print("\n### One obstacle moved in fetch/crowded (embedded map + SDF)\n")
    ps = prepare(load_scene("fetch/crowded"))
    emb = ps.embedding
    assert emb is not None
    rng = np.random.default_rng(0)
    times, full_t, cells, pos, equal, refused = [], [], [], [], 0, 0
    names = [o.name for o in ps.scene.obstacles]
    i = 0
    while len(times) < moves:
        name = names[i % len(names)]
        i += 1
        o = next(x for x in ps.scene.obstacles if x.name == name)
        T = o.pose.copy()
        T[:2, 3] += rng.uniform(-0.06, 0.06, 2)
        t = time.perf_counter()
        try:
            up = ps.move_obstacle(name, T)
        except InputError:  # moved into the object: refused, the scene unchanged
            refused += 1
            continue
        times.append(time.perf_counter() - t)
        cells.append(up.cells_changed)
        pos.append(up.columns_recomputed)
        t = time.perf_counter()
        fresh = SceneEmbedding(emb.base, emb.obstacles, arm=emb.arm)
        full_t.append(time.perf_counter() - t)
        ok = (np.array_equal(fresh.reachable, emb.reachable)
              and np.array_equal(fresh.rmap.joint_values, emb.rmap.joint_values)
              and np.array_equal(emb.sdf, compute_sdf(emb.reachable, emb.base.spec)[0]))
        equal += ok
    print("| moves | update ms (median / max), PreparedScene.move_obstacle | cells changed "
          "(median) | SDF columns recomputed (median, of 264) | equal to full recompute | "
          "refused (into the object) | peer: embedding from scratch, ms (median) |")
    print("|---|---|---|---|---|---|---|")
    print(f"| {moves} | {1e3 * _med(times):.1f} / {1e3 * max(times):.1f} | {int(_med(cells))} | "
          f"{int(_med(pos))} | {equal}/{moves} | {refused} | {1e3 * _med(full_t):.1f} |",
          flush=True)


def service_section(clients: int, requests: int, steps: int) -> None:
    from reachgrasp.service.client import ServiceError, request
    from reachgrasp.service.schema import parse_plan
    from reachgrasp.service.server import Background, make_service
    from reachgrasp.workspace.planning import plan_scene
    from reachgrasp.workspace.prepare import prepare
    from reachgrasp.workspace.scene import load_scene

    print(f"\n### Service: {requests} plan requests from {clients} clients (fetch/crowded, "
          f"{steps} steps, 127.0.0.1)\n")
    ps = prepare(load_scene("fetch/crowded"))
    seeds = 10

    def body(s: int) -> dict:
        return {"scene": "fetch/crowded", "steps": steps, "seed": s}

    def local_plan(s: int):
        """The plan the service makes of ``body(s)``, in this process."""
        req = parse_plan(body(s))
        return plan_scene(ps, energy=req.energy, embed=req.embed, config=req.config,
                          select=req.select)

    ref, inproc = {}, []
    for s in range(seeds):
        t = time.perf_counter()
        r = local_plan(s)
        inproc.append(time.perf_counter() - t)
        ref[s] = np.array([g.pose_object for g in r.grasps])
    app, pool = make_service("fetch")
    bg = Background(app)
    lat: list = []
    wrong, lost, refused = [0], [0], [0]
    lock = threading.Lock()

    def client(k: int) -> None:
        for i in range(k, requests, clients):
            s = i % seeds
            t = time.perf_counter()
            try:
                d = request(bg.url, "/plan", body(s), token=bg.token)
            except ServiceError as exc:
                with lock:
                    (refused if exc.status == 503 else lost)[0] += 1
                continue
            dt = time.perf_counter() - t
            P = np.array([g["pose_object"] for g in d["grasps"]])
            with lock:
                lat.append(dt)
                if P.shape != ref[s].shape or not np.allclose(P, ref[s]):
                    wrong[0] += 1
    t0 = time.perf_counter()
    threads = [threading.Thread(target=client, args=(k,)) for k in range(clients)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    wall = time.perf_counter() - t0
    bg.stop()
    workers = pool.workers
    # the same load in process: the same clients and requests on a pool of as many threads
    # as the service has workers, without HTTP and JSON
    from concurrent.futures import ThreadPoolExecutor

    lat_in: list = []
    with ThreadPoolExecutor(workers) as ex:
        def local(k: int) -> None:
            for i in range(k, requests, clients):
                s = i % seeds
                t = time.perf_counter()
                ex.submit(local_plan, s).result()
                with lock:
                    lat_in.append(time.perf_counter() - t)
        threads = [threading.Thread(target=local, args=(k,)) for k in range(clients)]
        for t in threads:
            t.start()
        for t in threads:
            t.join()
    q = np.quantile(lat, [0.5, 0.99]) if lat else [np.nan, np.nan]
    q_in = float(np.quantile(lat_in, 0.5))
    print("| answered | wrong | lost (5xx/other) | refused (503) | p50 s | p99 s | "
          "throughput req/s | workers | peer: one in-process plan s (median) | "
          "p50 / one plan | peer: in process, same clients on the same threads, p50 s | "
          "p50 / in process under the same load |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|")
    print(f"| {len(lat)} | {wrong[0]} | {lost[0]} | {refused[0]} | {q[0]:.3f} | {q[1]:.3f} | "
          f"{len(lat) / wall:.2f} | {workers} | {_med(inproc):.3f} | "
          f"{q[0] / _med(inproc):.2f} | {q_in:.3f} | {q[0] / q_in:.2f} |", flush=True)


def _cli_plan(env=None, repeats: int = 1) -> list[float]:
    exe = shutil.which("reachgrasp") or "reachgrasp"
    out = []
    with tempfile.TemporaryDirectory() as d:
        for _ in range(repeats):
            t = time.perf_counter()
            subprocess.run([exe, "plan", "--scene", "fetch/crowded", "-o", f"{d}/g.json",
                            "--quiet"], check=True, env=env)
            out.append(time.perf_counter() - t)
    return out


def cli_section(repeats: int) -> None:
    print("\n### CLI with warm caches: reachgrasp plan --scene fetch/crowded\n")
    _cli_plan()
    t = _cli_plan(repeats=repeats)
    exe = shutil.which("reachgrasp") or "reachgrasp"
    h = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        subprocess.run([exe, "--help"], check=True, capture_output=True)
        h.append(time.perf_counter() - t0)
    print("| repeats | wall s (median / min / max) | `reachgrasp --help` s (median) |")
    print("|---|---|---|")
    print(f"| {repeats} | {statistics.median(t):.2f} / {min(t):.2f} / {max(t):.2f} | "
          f"{statistics.median(h):.2f} |", flush=True)


def cold_section() -> None:
    print("\n### First run: empty numba cache\n")
    exe = shutil.which("reachgrasp") or "reachgrasp"
    warm = statistics.median(_cli_plan(repeats=3))
    with tempfile.TemporaryDirectory() as d1, tempfile.TemporaryDirectory() as d2:
        cold = _cli_plan(dict(os.environ, NUMBA_CACHE_DIR=d1))[0]
        t = time.perf_counter()
        subprocess.run([exe, "warmup"], check=True, env=dict(os.environ, NUMBA_CACHE_DIR=d2),
                       capture_output=True)
        wu = time.perf_counter() - t
        after = _cli_plan(dict(os.environ, NUMBA_CACHE_DIR=d2))[0]
    print("| first plan, empty cache s | compile share s (first - warm) | warmup s | "
          "first plan after warmup s | warm plan s |")
    print("|---|---|---|---|---|")
    print(f"| {cold:.1f} | {cold - warm:.1f} | {wu:.1f} | {after:.2f} | {warm:.2f} |",
          flush=True)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sections", nargs="+", default=["scene", "move", "service", "cli"],
                    choices=["scene", "move", "service", "cli", "cold"])
    ap.add_argument("--robots", nargs="+", default=["fetch", "staubli_barrett"])
    ap.add_argument("--every", type=int, default=3, help="every N-th bundled scene")
    ap.add_argument("--steps", type=int, default=10000)
    ap.add_argument("--no-peer", action="store_true", help="skip the previous arm rule")
    ap.add_argument("--moves", type=int, default=30)
    ap.add_argument("--clients", type=int, default=4)
    ap.add_argument("--requests", type=int, default=200)
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--cold", action="store_true", help="add the cold-start section")
    args = ap.parse_args(argv)
    warnings.simplefilter("ignore")
    print(f"load average at start: {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores; "
          f"host probe {host_probe():.1f} ms (a fixed workload, lower is faster)")
    secs = args.sections + (["cold"] if args.cold and "cold" not in args.sections else [])
    if "scene" in secs:
        scene_section(args.robots, args.every, args.steps, not args.no_peer)
    if "move" in secs:
        move_section(args.moves)
    if "service" in secs:
        service_section(args.clients, args.requests, args.steps)
    if "cli" in secs:
        cli_section(args.repeats)
    if "cold" in secs:
        cold_section()
    print(f"\nload average at end: {os.getloadavg()[0]:.1f}; host probe {host_probe():.1f} ms")
    return 0


if __name__ == "__main__":
    sys.exit(main())
