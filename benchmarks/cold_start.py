"""Benchmark: the first run of a new install (issue 32); a script, not a test.

Every section runs new processes on an empty kernel cache (a fresh ``REACHGRASP_CACHE``,
``NUMBA_CACHE_DIR`` unset) and reports wall seconds and the children's CPU seconds (user +
system, less sensitive than wall to other load on the machine):

* ``table``: every kernel specialisation that ``reachgrasp.workspace.warmup.warm_up`` (run
  serially, in one process) compiles, from numba's ``numba:compile`` events: wall seconds
  with and without the callees first compiled from it, its argument types and callees,
  largest first; then kernels with more than one specialisation;
* ``warmup``: ``reachgrasp warmup`` (its worker processes), then the first
  ``reachgrasp plan --scene fetch/crowded`` after it (the fetch-paper map copied in
  prebuilt);
* ``plan``: the first ``reachgrasp plan --scene fetch/crowded`` without a warmup: kernel,
  object and covering caches empty, only the fetch-paper map copied in prebuilt (built once
  into the user's cache if missing); then the same plan warm;
* ``serial``: the peer of ``warmup``: ``reachgrasp warmup --jobs 1``, every stage in one
  process as before issue 32, on its own empty cache;
* ``demo`` (not by default): the README's ``reachgrasp warmup && reachgrasp demo`` with
  everything cold (the map is built), install excluded.

    python benchmarks/cold_start.py [--sections table warmup plan serial] [--demo] [--top 40]
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import shutil
import subprocess
import sys
import tempfile
import time
from collections import defaultdict
from pathlib import Path

_RECORD = """
import json, sys, warnings
warnings.simplefilter("ignore")
from reachgrasp.jit_events import CompileRecorder
from reachgrasp.workspace.warmup import warm_up
import inspect
kw = {"jobs": 1, "progress": False} if "jobs" in inspect.signature(warm_up).parameters else {}
with CompileRecorder() as rec:
    warm_up(**kw)
json.dump([r.__dict__ for r in rec.rows], open(sys.argv[1], "w"))
"""

_SCENE = ["plan", "--scene", "fetch/crowded", "--quiet", "-o"]
_OUT = Path(tempfile.gettempdir()) / f"cold_start-{os.getpid()}-grasps.json"


def _exe() -> str:
    return shutil.which("reachgrasp") or "reachgrasp"


def _env(cache: Path) -> dict:
    env = dict(os.environ, REACHGRASP_CACHE=str(cache))
    env.pop("NUMBA_CACHE_DIR", None)
    return env


def timed(cmd: list[str], env: dict) -> tuple[float, float]:
    """Wall seconds and the child's CPU seconds (user + system, its waited-for children
    included) of one command; raises on a non-zero exit."""
    r0 = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    p = subprocess.run(cmd, env=env, capture_output=True, text=True)
    wall = time.perf_counter() - t0
    r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
    if p.returncode:
        sys.exit(f"{' '.join(cmd)} failed ({p.returncode}):\n{p.stderr[-3000:]}")
    cpu = (r1.ru_utime - r0.ru_utime) + (r1.ru_stime - r0.ru_stime)
    return wall, cpu


def _load_avg() -> str:
    try:
        return " / ".join(f"{x:.2f}" for x in os.getloadavg())
    except OSError:  # pragma: no cover
        return "n/a"


def table_section(top: int) -> None:
    print("\n### Kernels compiled by warm_up (serial, one process, empty cache)\n")
    with tempfile.TemporaryDirectory() as d:
        out = Path(d) / "rows.json"
        wall, cpu = timed([sys.executable, "-c", _RECORD, str(out)], _env(Path(d) / "c"))
        rows = json.loads(out.read_text())
    rows.sort(key=lambda r: -r["self_cpu_seconds"])
    total = sum(r["self_seconds"] for r in rows)
    total_cpu = sum(r["self_cpu_seconds"] for r in rows)
    print(f"{len(rows)} specialisations of {len({r['name'] for r in rows})} kernels: "
          f"{total:.1f} s wall, {total_cpu:.1f} s CPU compiling (sums of self times); "
          f"the whole process: {wall:.1f} s wall, {cpu:.1f} s CPU\n")
    print("| self CPU s | self wall s | with callees, CPU s | kernel | argument types | "
          "callees compiled from it |")
    print("|---:|---:|---:|---|---|---|")
    for r in rows[:top]:
        sig = r["signature"] if len(r["signature"]) <= 90 else r["signature"][:87] + "..."
        callees = ", ".join(sorted({c.rsplit(".", 1)[-1] for c in r["callees"]}))
        print(f"| {r['self_cpu_seconds']:.2f} | {r['self_seconds']:.2f} | "
              f"{r['cpu_seconds']:.2f} | {r['name'].removeprefix('reachgrasp.')} | `{sig}` | "
              f"{callees} |")
    if len(rows) > top:
        rest = sum(r["self_cpu_seconds"] for r in rows[top:])
        print(f"| {rest:.2f} | | | ({len(rows) - top} more) | | |")
    by_module: dict[str, list[float]] = defaultdict(lambda: [0.0, 0])
    for r in rows:
        m = by_module[r["name"].rsplit(".", 1)[0].removeprefix("reachgrasp.")]
        m[0] += r["self_cpu_seconds"]
        m[1] += 1
    print("\n| module | self CPU s | specialisations |\n|---|---:|---:|")
    for m, (s, n) in sorted(by_module.items(), key=lambda kv: -kv[1][0]):
        print(f"| {m} | {s:.2f} | {n} |")
    sigs: dict[str, list[dict]] = defaultdict(list)
    for r in rows:
        sigs[r["name"]].append(r)
    multi = {k: v for k, v in sigs.items() if len(v) > 1}
    print(f"\n{len(multi)} kernels compiled for more than one argument-type list:\n")
    for k, v in sorted(multi.items(),
                       key=lambda kv: -sum(r["self_cpu_seconds"] for r in kv[1])):
        print(f"* {k.removeprefix('reachgrasp.')} "
              f"({sum(r['self_cpu_seconds'] for r in v):.2f} s CPU): "
              + "; ".join(f"`{r['signature'][:120]}`" for r in v))
    sys.stdout.flush()


def _map_cache(user: Path) -> list[Path]:
    """The user's cached fetch-paper maps, built (with warm kernels) if there are none."""
    maps = sorted(user.glob("fetch-fetch-paper-*.reach"))
    if not maps:
        print("(building the fetch-paper map once into the user's cache)", flush=True)
        subprocess.run([_exe(), *_SCENE, str(_OUT)], check=True, capture_output=True)
        maps = sorted(user.glob("fetch-fetch-paper-*.reach"))
    if not maps:
        sys.exit(f"no fetch-paper map found in {user}")
    return maps


def warmup_section(jobs: list[str]) -> None:
    peer = bool(jobs)
    print(f"\n### reachgrasp warmup {' '.join(jobs)}, empty cache"
          + (" (the peer: every stage in one process, as before issue 32)" if peer else "")
          + "\n")
    print("| command | wall s | CPU s |\n|---|---:|---:|")
    with tempfile.TemporaryDirectory() as d:
        env = _env(Path(d))
        w, c = timed([_exe(), "warmup", *jobs], env)
        print(f"| `reachgrasp warmup {' '.join(jobs)}` | {w:.1f} | {c:.1f} |", flush=True)
        if peer:
            return
        for m in _map_cache(_user_cache()):
            shutil.copy(m, Path(d) / m.name)
        w, c = timed([_exe(), *_SCENE, str(_OUT)], env)
        print(f"| first `reachgrasp {' '.join(_SCENE[:3])}` after it (map copied in) | "
              f"{w:.2f} | {c:.2f} |", flush=True)


def plan_section() -> None:
    print("\n### First plan without warmup (kernels, objects, coverings cold; map prebuilt)\n")
    print("| command | wall s | CPU s |\n|---|---:|---:|")
    with tempfile.TemporaryDirectory() as d:
        cache = Path(d)
        for m in _map_cache(_user_cache()):
            shutil.copy(m, cache / m.name)
        env = _env(cache)
        w, c = timed([_exe(), *_SCENE, str(_OUT)], env)
        print(f"| first `reachgrasp {' '.join(_SCENE[:3])}` | {w:.1f} | {c:.1f} |", flush=True)
        w, c = timed([_exe(), *_SCENE, str(_OUT)], env)
        print(f"| the same, warm | {w:.2f} | {c:.2f} |", flush=True)
        w, c = timed([_exe(), "plan", "--object", "box:0.06:0.06:0.2", "--hand", "barrett",
                      "--quiet", "-o", str(_OUT)],
                     _env(cache / "fresh"))
        print(f"| first `reachgrasp plan --object box:0.06:0.06:0.2 --hand barrett` | "
              f"{w:.1f} | {c:.1f} |", flush=True)


def demo_section() -> None:
    print("\n### README demo: reachgrasp warmup && reachgrasp demo, everything cold\n")
    print("| command | wall s | CPU s |\n|---|---:|---:|")
    with tempfile.TemporaryDirectory() as d:
        env = _env(Path(d) / "cache")
        tw = tc = 0.0
        for cmd in ([_exe(), "warmup"], [_exe(), "demo", "--out", str(Path(d) / "demo")]):
            w, c = timed(cmd, env)
            tw, tc = tw + w, tc + c
            print(f"| `reachgrasp {' '.join(cmd[1:2])}` | {w:.1f} | {c:.1f} |", flush=True)
        print(f"| both | {tw:.1f} | {tc:.1f} |", flush=True)


def _user_cache() -> Path:
    return Path(os.environ.get("REACHGRASP_CACHE", Path.home() / ".cache" / "reachgrasp"))


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sections", nargs="+", default=["table", "warmup", "plan", "serial"],
                    choices=["table", "warmup", "plan", "serial", "demo"])
    ap.add_argument("--demo", action="store_true", help="add the README demo section")
    ap.add_argument("--top", type=int, default=40, help="rows of the kernel table")
    args = ap.parse_args(argv)
    secs = args.sections + (["demo"] if args.demo and "demo" not in args.sections else [])
    print(f"{os.cpu_count()} CPUs, load average {_load_avg()} at the start")
    for s in secs:
        {"table": lambda: table_section(args.top), "warmup": lambda: warmup_section([]),
         "plan": plan_section, "serial": lambda: warmup_section(["--jobs", "1"]),
         "demo": demo_section}[s]()
    _OUT.unlink(missing_ok=True)
    print(f"\nload average {_load_avg()} at the end")
    return 0


if __name__ == "__main__":
    sys.exit(main())
