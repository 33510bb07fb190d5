"""Hardening targets of issues 15 and 30, measured through the real command line (new
processes) and against real servers on 127.0.0.1 (issue 30: :mod:`hardening_service`).

1. ``reach build -o`` into an unwritable place (missing folder, a folder, under a file,
   /proc): wall time until the one-line error, Python start-up included.
2. N concurrent ``plan --scene`` runs on an empty map cache (a scene on a grid preset): wall
   time, how many processes built the map, exit codes, whether all results are equal.

Peer: the same commands run by another copy of the source (``--peer-src``, e.g. a
``git worktree`` of main before the hardening), which builds before it fails and lets every
process build the map.

    python benchmarks/hardening.py [--part cli|service|all] [--quick] [--grid test-coarse]
        [--runs 8] [--peer-src ../base/src]
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import yaml


def _env(src: str | None, cache: Path) -> dict:
    """Environment of a run: an empty map cache, and compiled kernels kept between runs
    (ours: this copy's kernel cache; the peer: a folder of its own)."""
    import hashlib

    import numba

    import reachgrasp  # noqa: F401 (sets this copy's kernel cache)

    env = dict(os.environ, REACHGRASP_CACHE=str(cache), PYTHONUNBUFFERED="1",
               NUMBA_CACHE_DIR=str(numba.config.CACHE_DIR))
    if src:
        env["PYTHONPATH"] = src
        key = hashlib.sha1(str(Path(src).resolve()).encode()).hexdigest()[:8]
        env["NUMBA_CACHE_DIR"] = str(Path(tempfile.gettempdir()) / f"reachgrasp-peer-{key}")
    return env


def _cli(argv, env, cwd, timeout=1800):
    t0 = time.perf_counter()
    p = subprocess.run([sys.executable, "-m", "reachgrasp", *argv], env=env, cwd=cwd,
                       capture_output=True, text=True, timeout=timeout)
    return p.returncode, time.perf_counter() - t0, p.stderr.strip().splitlines()


def unwritable_outputs(src, grid, work: Path) -> list[tuple]:
    (work / "a_file").write_text("x")
    rows = []
    for label, out in [("missing folder", work / "missing" / "m.reach"), ("a folder", work),
                       ("under a file", work / "a_file" / "m.reach"),
                       ("/proc", Path("/proc/m.reach"))]:
        rc, s, err = _cli(["reach", "build", "--grid", grid, "--no-progress", "-o", str(out)],
                          _env(src, work / "cache"), work)
        rows.append((label, rc, s, len(err), (err[-1] if err else "")[:70]))
    return rows


def concurrent_plans(src, grid, runs: int, work: Path) -> dict:
    cache = work / "cache"
    cache.mkdir(parents=True)
    scene = {"name": "bench/concurrent", "robot": "fetch", "reachability": grid,
             "object": {"spec": "cylinder:0.0375:0.25", "xyz": [0.65, 0.1, 0.6]},
             "table": {"type": "box", "size": [0.5, 0.8, 0.6], "xyz": [0.8, 0.1, 0.3]}}
    (work / "scene.yaml").write_text(yaml.safe_dump(scene))
    env = _env(src, cache)
    t0 = time.perf_counter()
    procs = [subprocess.Popen([sys.executable, "-m", "reachgrasp", "plan", "--scene",
                               "scene.yaml", "--steps", "2000", "-o", f"g{i}.json"], env=env,
                              cwd=work, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                              text=True) for i in range(runs)]
    done = [(p.communicate(timeout=3600), p.returncode) for p in procs]
    wall = time.perf_counter() - t0
    grasps = []
    for i in range(runs):
        f = work / f"g{i}.json"
        grasps.append(json.loads(f.read_text())["grasps"] if f.exists() else None)
    errors = [err.strip().splitlines()[-1][:70] for (_, err), rc in done if rc != 0]
    return {"wall_s": wall, "builds": sum("reach fetch" in err for (_, err), _ in done),
            "ok": sum(rc == 0 for _, rc in done), "runs": runs,
            "equal": all(g == grasps[0] for g in grasps) and grasps[0] is not None,
            "errors": errors}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--grid", default="test-coarse", help="grid preset (default test-coarse)")
    ap.add_argument("--runs", type=int, default=8)
    ap.add_argument("--peer-src", default=None, help="another copy's src/ folder (peer)")
    ap.add_argument("--part", choices=["cli", "service", "all"], default="all")
    ap.add_argument("--quick", action="store_true",
                    help="service part: 2,000 idle connections, 40 spellings, fewer samples")
    ap.add_argument("--service-tables", default="auth,idle,spell,files,cancel",
                    help="service part: which tables (comma-separated)")
    ap.add_argument("--peer-spellings", type=int, default=20,
                    help="service part: spellings sent to the peer (it prepares each anew)")
    a = ap.parse_args()
    if a.part in ("service", "all"):
        sys.path.insert(0, str(Path(__file__).parent))
        import hardening_service

        hardening_service.run(a.quick, a.peer_src, a.service_tables, a.peer_spellings)
    if a.part == "service":
        return
    copies = [("ours", None)] + ([("peer", a.peer_src)] if a.peer_src else [])
    print("reach build -o into an unwritable place")
    print("| copy | output | exit | seconds | stderr lines | last line |\n"
          "|---|---|---|---|---|---|")
    for name, src in copies:
        with tempfile.TemporaryDirectory() as t:
            for label, rc, s, n, last in unwritable_outputs(src, a.grid, Path(t)):
                print(f"| {name} | {label} | {rc} | {s:.2f} | {n} | {last} |")
    print(f"\n{a.runs} concurrent plan --scene on an empty cache (grid {a.grid})")
    print("| copy | wall s | map builds | exit 0 | equal results | errors |\n"
          "|---|---|---|---|---|---|")
    for name, src in copies:
        with tempfile.TemporaryDirectory() as t:
            r = concurrent_plans(src, a.grid, a.runs, Path(t))
        print(f"| {name} | {r['wall_s']:.1f} | {r['builds']} | {r['ok']}/{r['runs']} | "
              f"{r['equal']} | {'; '.join(sorted(set(r['errors'])))[:80] or '-'} |")


if __name__ == "__main__":
    main()
