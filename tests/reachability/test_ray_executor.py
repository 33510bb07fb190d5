"""Map builds on Ray: same map as the local build, worker death retried, driver resume, CLI."""

from __future__ import annotations

import json
import os
import signal
import sys
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pytest

from reachgrasp.cli import main
from reachgrasp.errors import ClusterError, InputError
from reachgrasp.executors import RayPool
from reachgrasp.reachability.build import build_map, chunk_count
from reachgrasp.reachability.grid import preset
from reachgrasp.reachability.storage import load

ray = pytest.importorskip("ray")
# the worker-killing wrapper below is defined here; workers get it by value, not by import
ray.cloudpickle.register_pickle_by_value(sys.modules[__name__])


def assert_same_map(a, b):
    np.testing.assert_array_equal(a.reachable, b.reachable)
    np.testing.assert_array_equal(a.joint_indices, b.joint_indices)
    np.testing.assert_array_equal(a.joint_values, b.joint_values)
    np.testing.assert_array_equal(a.sdf, b.sdf)


@pytest.fixture(scope="module")
def local_map(fetch):
    return build_map(fetch, preset("test-coarse"), seed=1, progress=False)


def test_ray_build_equals_local_build(ray_cluster, fetch, local_map, tmp_path):
    ex = RayPool()
    m = build_map(fetch, preset("test-coarse"), seed=1, progress=False, executor=ex,
                  chunk_dir=tmp_path / "c")
    assert_same_map(m, local_map)
    assert m.build["executor"] == "RayPool" and m.build["key"] == local_map.build["key"]
    tasks = ex.tasks
    assert sorted(t.index for t in tasks) == list(range(chunk_count(m.spec)))
    assert len({t.pid for t in tasks}) == 2 and os.getpid() not in {t.pid for t in tasks}
    assert len(list((tmp_path / "c").glob("chunk_*.npz"))) == chunk_count(m.spec)


def test_results_arrive_in_completion_order(ray_cluster):
    pool = RayPool()
    order = [i for i, _ in pool.imap_unordered(time.sleep, [1.0, 0.0, 0.0, 0.0])]
    assert sorted(order) == [0, 1, 2, 3] and order[-1] == 0


def test_task_errors_come_back_as_project_errors(ray_cluster):
    with pytest.raises(InputError, match="unknown grid preset"):
        list(RayPool().imap_unordered(preset, ["no-such-grid"]))
    with pytest.raises(ClusterError, match="ValueError"):
        list(RayPool().imap_unordered(int, ["x"]))


@dataclass
class _Flags:
    """Carries an array; tells whether the worker's copy is writable and C-contiguous."""

    a: np.ndarray

    def __call__(self, _):
        return bool(self.a.flags.writeable and self.a.flags.c_contiguous), float(self.a.sum())


def test_shipped_arrays_are_writable_as_in_the_driver(ray_cluster):
    # numba types a read-only array differently: the driver's cached kernels would not match
    a = np.arange(200_000, dtype=np.float64)
    out = [r for _, r in RayPool().imap_unordered(_Flags(a), range(4))]
    assert out == [(True, float(a.sum()))] * 4


@dataclass
class _DieOnce:
    """Calls ``task``; the first time it gets ``chunk`` it SIGKILLs its own worker process."""

    task: object
    marker: str
    chunk: int

    def __call__(self, c):
        if c == self.chunk and not os.path.exists(self.marker):
            Path(self.marker).write_text(str(os.getpid()))
            os.kill(os.getpid(), signal.SIGKILL)
        return self.task(c)


class _DyingRay(RayPool):
    def __init__(self, marker):
        super().__init__()
        self.marker = marker

    def imap_unordered(self, fn, chunks):
        return super().imap_unordered(_DieOnce(fn, self.marker, 5), chunks)


def _alive(pid: int) -> bool:
    try:
        return Path(f"/proc/{pid}/stat").read_text().split(")")[-1].split()[0] != "Z"
    except FileNotFoundError:
        return False


def test_killed_worker_is_retried_and_the_map_is_the_same(ray_cluster, fetch, local_map,
                                                          tmp_path):
    marker = tmp_path / "killed"
    ex = _DyingRay(str(marker))
    m = build_map(fetch, preset("test-coarse"), seed=1, progress=False, executor=ex)
    killed = int(marker.read_text())
    assert not _alive(killed)
    retried = [t for t in ex.tasks if t.index == 5]
    assert len(retried) == 1 and retried[0].pid != killed
    assert_same_map(m, local_map)


class _Interrupted(RayPool):
    """Ctrl-C in the driver after 7 finished chunks."""

    def imap_unordered(self, fn, chunks):
        for k, r in enumerate(super().imap_unordered(fn, chunks)):
            if k == 7:
                raise KeyboardInterrupt
            yield r


def test_interrupted_driver_resumes_from_the_chunk_store(ray_cluster, fetch, local_map,
                                                         tmp_path):
    chunks = tmp_path / "map.reach.chunks"
    with pytest.raises(KeyboardInterrupt):
        build_map(fetch, preset("test-coarse"), seed=1, progress=False, chunk_dir=chunks,
                  executor=_Interrupted())
    assert len(list(chunks.glob("chunk_*.npz"))) == 7 and not list(chunks.glob("*.tmp"))
    m = build_map(fetch, preset("test-coarse"), seed=1, progress=False, chunk_dir=chunks,
                  executor=RayPool())
    assert m.build["resumed_chunks"] == 7
    assert_same_map(m, local_map)


def test_cli_build_on_an_existing_cluster(ray_cluster, local_map, tmp_path, capsys):
    out = tmp_path / "m.reach"
    rc = main(["reach", "build", "--grid", "test-coarse", "--seed", "1", "--executor", "ray",
               "--address", ray_cluster, "-o", str(out), "--json", "--no-progress"])
    summary = json.loads(capsys.readouterr().out)
    assert rc == 0 and summary["executor"] == "ray"
    assert summary["reachable"] == local_map.n_reachable
    assert not out.with_name("m.reach.chunks").exists()
    assert_same_map(load(out), local_map)
    rc = main(["reach", "build", "--grid", "test-coarse", "--address", ray_cluster,
               "-o", str(out)])
    assert rc == 2 and "--address needs --executor ray" in capsys.readouterr().err
