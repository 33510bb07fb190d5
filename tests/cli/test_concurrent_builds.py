"""Concurrent builds of one map do the work once: 4 ``plan --scene`` runs on an empty preset
cache, and two ``reach build -o`` of the same file. The rest wait and load the map. (The
issue's 8 runs are ``benchmarks/hardening.py --runs 8``; 4 keep the suite's time.)

To make the race certain, the test holds the map's lock itself until every process has
reached it and says it is waiting; then it lets go.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import time

import numba
import yaml
from bad_files import scene_dict

from reachgrasp.fileio import file_lock
from reachgrasp.reachability.cache import map_path
from reachgrasp.reachability.storage import load
from reachgrasp.robots.registry import load_robot


def _env(cache) -> dict:
    env = dict(os.environ, REACHGRASP_CACHE=str(cache), PYTHONUNBUFFERED="1")
    env["NUMBA_CACHE_DIR"] = str(numba.config.CACHE_DIR)  # this copy's compiled kernels
    return env


def _start(argv, env, cwd):
    return subprocess.Popen([sys.executable, "-m", "reachgrasp", *argv], env=env, cwd=cwd,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)


def _finish(p) -> tuple[int, str, str]:
    out, err = p.communicate(timeout=300)
    return p.returncode, out, err


def _wait_until_all_wait(procs, words: str) -> None:
    for p in procs:
        for line in p.stderr:
            if words in line:
                break
        else:
            raise AssertionError(f"process ended without waiting: rc {p.wait()}")


def _strip_times(obj):
    if isinstance(obj, dict):
        return {k: _strip_times(v) for k, v in obj.items()
                if not (k.endswith("seconds") or k.endswith("per_second"))}
    if isinstance(obj, list):
        return [_strip_times(v) for v in obj]
    return obj


RUNS = 4
PLAN = ["plan", "--scene", "scene.yaml", "--steps", "100", "--best", "2", "--candidates", "4",
        "--restarts", "0", "--no-arm-rule", "--select", "energy"]


def test_concurrent_scene_plans_build_the_preset_map_once(tmp_path, monkeypatch):
    cache = tmp_path / "cache"
    cache.mkdir()
    scene = scene_dict("test-coarse")  # a grid preset: the map comes from the cache
    (tmp_path / "scene.yaml").write_text(yaml.safe_dump(scene))
    env = _env(cache)
    fetch = load_robot("fetch")
    # compile the planner's kernels once first (8 processes compiling at once on 2 cores
    # would time out); this run has a map cache of its own
    warm = _finish(_start(PLAN + ["-o", "warm.json"], _env(tmp_path / "warm"), tmp_path))
    assert warm[0] == 0, warm[2]
    t0 = time.perf_counter()
    monkeypatch.setenv("REACHGRASP_CACHE", str(cache))
    path = map_path(fetch, "test-coarse")
    with file_lock(path):
        procs = [_start(PLAN + ["-o", f"g{i}.json"], env, tmp_path) for i in range(RUNS)]
        _wait_until_all_wait(procs, "waiting for another process building")
    results = [_finish(p) for p in procs]
    wall = time.perf_counter() - t0
    for rc, _, err in results:
        assert rc == 0 and "Traceback" not in err and "error" not in err, err
    builders = [err for _, _, err in results if "reach fetch" in err]  # the build's progress
    assert len(builders) == 1, [e[-300:] for _, _, e in results]
    maps = [p.name for p in cache.iterdir() if ".reach" in p.name]
    assert maps == [path.name]  # one map; no chunks or lock left behind
    outputs = [_strip_times(json.loads((tmp_path / f"g{i}.json").read_text()))
               for i in range(RUNS)]
    assert outputs[0]["grasps"] and all(o == outputs[0] for o in outputs[1:])
    print(f"{RUNS} concurrent plan --scene on an empty cache: {wall:.1f} s wall, 1 build")


def test_two_builds_of_one_output_build_once(tmp_path):
    env = _env(tmp_path / "cache")
    argv = ["reach", "build", "--grid", "test-coarse", "--no-progress", "--json", "-o",
            "m.reach"]
    with file_lock(tmp_path / "m.reach"):
        procs = [_start(argv, env, tmp_path) for _ in range(2)]
        _wait_until_all_wait(procs, "waiting for another build")
    results = [_finish(p) for p in procs]
    for rc, _, err in results:
        assert rc == 0 and "Traceback" not in err, err
    summaries = [json.loads(out) for _, out, _ in results]
    assert sorted(s["built_by_another_process"] for s in summaries) == [False, True]
    m = load(tmp_path / "m.reach")
    assert all(s["reachable"] == m.n_reachable for s in summaries)
    assert sorted(p.name for p in tmp_path.iterdir() if p.name != "cache") == ["m.reach"]
