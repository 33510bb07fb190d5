"""Reachability map build: valid cells, determinism across workers, resume after kill -9."""

from __future__ import annotations

import subprocess
import sys
import textwrap

import numba
import numpy as np
import pytest

from reachgrasp.errors import InputError
from reachgrasp.reachability.build import build_map, chunk_count
from reachgrasp.reachability.grid import preset
from reachgrasp.robots.kinematics import forward_kinematics
from reachgrasp.robots.registry import load_robot
from reachgrasp.transforms import rotation_angle


@pytest.fixture(scope="module")
def coarse_map(fetch):
    return build_map(fetch, preset("test-coarse"), seed=1, progress=False)


def test_every_stored_solution_reaches_its_cell_without_collision(fetch, coarse_map):
    m = coarse_map
    assert 0.1 < m.n_reachable / m.spec.n_cells < 0.6
    np.testing.assert_array_equal(np.flatnonzero(m.reachable), m.joint_indices)
    T = m.spec.matrices_of(m.joint_indices)
    q = m.joint_values.astype(float)
    F = forward_kinematics(fetch.model, q)
    # float32 storage costs a little precision on top of the 1 mm / 0.01 rad tolerance
    assert np.linalg.norm(F[:, :3, 3] - T[:, :3, 3], axis=1).max() < 1.1e-3
    assert rotation_angle(F[:, :3, :3], T[:, :3, :3]).max() < 1.1e-2
    assert not fetch.collision.in_collision(q).any()
    assert m.sdf is not None and np.all((m.sdf > 0) == m.reachable)
    assert m.robot == "fetch" and m.model_hash == fetch.model.model_hash


def test_same_map_whatever_the_number_of_workers(fetch, coarse_map):
    n = numba.config.NUMBA_NUM_THREADS
    other = build_map(fetch, preset("test-coarse"), seed=1, workers=1 if n > 1 else n,
                      progress=False)
    np.testing.assert_array_equal(other.reachable, coarse_map.reachable)
    np.testing.assert_array_equal(other.joint_values, coarse_map.joint_values)
    np.testing.assert_array_equal(other.joint_alternatives, coarse_map.joint_alternatives)


def test_alternatives_are_other_valid_configurations_and_reproducible(fetch, coarse_map):
    from reachgrasp.reachability.build import ALTERNATIVES, with_alternatives

    A = coarse_map.joint_alternatives
    assert A.shape == (len(coarse_map.joint_indices), ALTERNATIVES, fetch.model.dof)
    ok = np.isfinite(A).all(axis=2)
    assert ok.sum(axis=1).mean() > 1.5  # most cells have several
    rows, k = np.nonzero(ok)
    q = A[rows, k].astype(float)
    T = coarse_map.spec.matrices_of(coarse_map.joint_indices[rows])
    F = forward_kinematics(fetch.model, q)
    assert np.linalg.norm(F[:, :3, 3] - T[:, :3, 3], axis=1).max() < 1.1e-3
    assert rotation_angle(F[:, :3, :3], T[:, :3, :3]).max() < 1.1e-2
    assert not fetch.collision.in_collision(q).any()
    differ = np.abs(q - coarse_map.joint_values[rows]).max(axis=1)
    assert differ.min() >= 1e-2  # not a copy of the first configuration
    # a map without them (format 1) gets the same arrays for its build seed
    import dataclasses

    bare = dataclasses.replace(coarse_map, joint_alternatives=np.zeros((0, 0, 0), np.float32))
    assert bare.joint_alternatives.shape[1] == 0
    np.testing.assert_array_equal(with_alternatives(bare, fetch).joint_alternatives, A)


def test_far_cells_are_unreachable(coarse_map):
    xyz = coarse_map.spec.poses_of(np.arange(coarse_map.spec.n_cells))[:, :3]
    far = np.linalg.norm(xyz - [0.03, 0, 0.9], axis=1) > 1.3
    assert far.any() and not coarse_map.reachable.ravel()[far].any()


def test_grid_for_another_link_is_refused(staubli):
    with pytest.raises(InputError, match="grid is for link"):
        build_map(staubli, preset("test-coarse").bind("base_link", "wrist_roll_link"),
                  progress=False)


def test_resume_after_kill_9(tmp_path, coarse_map):
    chunks = tmp_path / "map.reach.chunks"
    script = textwrap.dedent(f"""
        import os, signal
        from reachgrasp.executors import LocalPool
        from reachgrasp.reachability.build import build_map
        from reachgrasp.reachability.grid import preset
        from reachgrasp.robots.registry import load_robot

        class Dying(LocalPool):
            def imap_unordered(self, fn, chunks):
                for k, r in enumerate(super().imap_unordered(fn, chunks)):
                    if k == 7:
                        os.kill(os.getpid(), signal.SIGKILL)
                    yield r

        build_map(load_robot("fetch"), preset("test-coarse"), seed=1, progress=False,
                  chunk_dir={str(chunks)!r}, executor=Dying())
    """)
    proc = subprocess.run([sys.executable, "-c", script], capture_output=True)
    assert proc.returncode == -9
    written = sorted(chunks.glob("chunk_*.npz"))
    assert len(written) == 7 and not list(chunks.glob("*.tmp"))
    resumed = build_map(load_robot("fetch"), preset("test-coarse"), seed=1, progress=False,
                        chunk_dir=chunks)
    assert resumed.build["resumed_chunks"] == 7
    assert chunk_count(resumed.spec) == 36
    np.testing.assert_array_equal(resumed.reachable, coarse_map.reachable)


def test_chunks_of_another_build_are_not_reused(tmp_path, fetch):
    chunks = tmp_path / "c"
    build_map(fetch, preset("test-coarse"), seed=1, progress=False, chunk_dir=chunks)
    again = build_map(fetch, preset("test-coarse"), seed=2, progress=False, chunk_dir=chunks)
    assert again.build["resumed_chunks"] == 0
