"""Scene sweeps: the same rows in this process and as Ray tasks."""

from __future__ import annotations

import os

import pytest
import yaml

from reachgrasp.evaluation.sweep import (
    FIG4_METHODS,
    SweepRunner,
    load_maps,
    run_sweep,
    scene_groups,
    sweep_tasks,
)
from reachgrasp.executors import RayPool
from reachgrasp.reachability.build import build_map
from reachgrasp.reachability.grid import preset
from reachgrasp.reachability.storage import save
from reachgrasp.workspace.scene import bundled_scenes


@pytest.fixture(scope="module")
def scene_file(tmp_path_factory, fetch):
    """fetch/mustard_0 with a small (test-coarse) map of its own."""
    d = tmp_path_factory.mktemp("sweep")
    save(build_map(fetch, preset("test-coarse"), seed=1, progress=False), d / "coarse.reach")
    sc = yaml.safe_load(bundled_scenes()["fetch/mustard_0"].read_text())
    sc.update(reachability=str(d / "coarse.reach"), name="test/mustard")
    (d / "scene.yaml").write_text(yaml.safe_dump(sc))
    return str(d / "scene.yaml")


@pytest.fixture(scope="module")
def tasks(scene_file):
    return sweep_tasks([scene_file], [FIG4_METHODS[0], FIG4_METHODS[2]], [600], [0, 1])


@pytest.fixture(scope="module")
def local_rows(tasks):
    return run_sweep(tasks, progress=False)


def test_rows_follow_the_tasks(tasks, local_rows):
    assert [(r.method, r.seed, r.steps) for r in local_rows] == \
        [(t.method.label, t.seed, t.steps) for t in tasks]
    for r in local_rows:
        assert r.robot == "fetch" and r.n == len(r.energies) == len(r.ik_reachable) > 0
        assert r.reachable == pytest.approx(sum(r.ik_reachable) / r.n)
    # different seeds or methods plan different grasps
    assert len({r.digest for r in local_rows}) == len(local_rows)


def test_scene_groups_keep_consecutive_runs_of_a_scene(tasks):
    from dataclasses import replace

    mixed = [tasks[0], tasks[1], replace(tasks[2], scene="other"), tasks[3], tasks[0]]
    assert scene_groups(mixed) == [[0, 1], [2], [3, 4]]
    assert scene_groups(mixed, 1) == [[0], [1], [2], [3], [4]]
    assert scene_groups(tasks, 3) == [[0, 1, 2], [3]]


def test_grouping_does_not_change_the_rows(tasks, local_rows):
    assert run_sweep(tasks, progress=False, group=1) == local_rows


def test_runner_survives_pickling(tasks, local_rows):
    import pickle

    runner = pickle.loads(pickle.dumps(SweepRunner(load_maps([tasks[0].scene]))))
    assert runner(tasks[1]) == local_rows[1]


def test_ray_sweep_on_its_own_local_instance_equals_local_sweep(tasks, local_rows):
    ray = pytest.importorskip("ray")
    assert not ray.is_initialized()
    pool = RayPool(num_cpus=2)  # starts a local head on 127.0.0.1 and stops it afterwards
    rows = run_sweep(tasks, pool=pool, progress=False, group=2)
    assert not ray.is_initialized() and not os.path.exists(pool.temp_dir)
    assert pool.init_seconds > 0
    assert rows == local_rows
    # two groups of two runs; each worker process unpickled the runner once
    assert sorted(t.index for t in pool.tasks) == [0, 1]
    first = [t for t in pool.tasks if t.first_in_worker]
    assert len(first) == len({t.pid for t in pool.tasks}) <= 2
    assert os.getpid() not in {t.pid for t in pool.tasks}


def test_the_pickable_method_checks_approaches_in_one_motion_scene(scene_file):
    """The pick method asks the approach check of a motion scene built once per prepared
    scene; the other methods ask nothing more than the useful selection."""
    from reachgrasp.evaluation.sweep import PICK_METHOD, SweepTask
    from reachgrasp.motion.precheck import ApproachCheck

    runner = SweepRunner(load_maps([scene_file], progress=False))
    pick = SweepTask(scene_file, PICK_METHOD, 300, 0)
    a, b = runner.acceptance(pick), runner.acceptance(pick)
    assert isinstance(a, ApproachCheck) and a is not b and a.ms is b.ms
    assert a.ms.prepared is runner.prepared(scene_file)
    assert all(runner.acceptance(SweepTask(scene_file, m, 300, 0)) is None
               for m in FIG4_METHODS)
    row = runner(pick)
    assert row.method == PICK_METHOD.label and row.n > 0
