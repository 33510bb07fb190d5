"""The map cache names a map by everything it depends on, and takes over older copies' maps
only when their build key matches."""

from __future__ import annotations

import shutil

import numpy as np
import pytest

from reachgrasp.geometry.shapes import Box
from reachgrasp.reachability import cache
from reachgrasp.reachability.cache import cached_map, cached_map_path, map_path
from reachgrasp.reachability.storage import load
from reachgrasp.robots.registry import Robot, load_robot
from reachgrasp.transforms import pose_from_xyz_rpy


def _with_fixture(robot: Robot) -> Robot:
    wall = Box(size=np.array([0.1, 2.0, 2.0]), pose=pose_from_xyz_rpy([1.2, 0, 1], [0, 0, 0]),
               name="wall")
    return Robot(robot.model, robot.fixtures + [wall], robot.spec, robot.margin)


def test_fixtures_and_margin_give_another_cached_map(fetch, tmp_path, monkeypatch):
    monkeypatch.setenv("REACHGRASP_CACHE", str(tmp_path))
    same = map_path(load_robot("fetch"), "test-coarse")
    assert map_path(fetch, "test-coarse") == same
    other_margin = Robot(fetch.model, fetch.fixtures, fetch.spec, 0.02)
    paths = {same, map_path(_with_fixture(fetch), "test-coarse"),
             map_path(other_margin, "test-coarse"), map_path(fetch, "fetch-paper")}
    assert len(paths) == 4


class _Built(Exception):
    pass


def _no_build(*args, **kwargs):
    raise _Built


def test_an_older_copys_map_is_taken_over_only_with_the_same_build_key(
        fetch, coarse_reach, tmp_path, monkeypatch):
    monkeypatch.setenv("REACHGRASP_CACHE", str(tmp_path))
    monkeypatch.setattr(cache, "build_map", _no_build)
    old = cached_map_path("fetch", "test-coarse", fetch.model.model_hash)  # model-hash name
    shutil.copyfile(coarse_reach, old)
    got = cached_map(fetch, "test-coarse", progress=False)  # no build: taken over
    ref = load(coarse_reach)
    assert np.array_equal(got.reachable, ref.reachable)
    assert map_path(fetch, "test-coarse").exists() and old.exists()
    # the same model with another fixture: the old file's build key does not match
    with pytest.raises(_Built):
        cached_map(_with_fixture(fetch), "test-coarse", progress=False)


def _deflate_all(src, dst):
    """``src`` rewritten as the writers before the stored layout did: every member deflated."""
    import zipfile

    with zipfile.ZipFile(src) as zin, zipfile.ZipFile(dst, "w", zipfile.ZIP_DEFLATED,
                                                      compresslevel=1) as zout:
        for info in zin.infolist():
            zout.writestr(info.filename, zin.read(info.filename))


def test_a_cached_map_of_the_older_layout_is_written_again_once(fetch, coarse_reach, tmp_path,
                                                                monkeypatch):
    from reachgrasp.reachability.storage import packed_as_written

    monkeypatch.setenv("REACHGRASP_CACHE", str(tmp_path))
    monkeypatch.setattr(cache, "build_map", _no_build)
    assert packed_as_written(coarse_reach)
    path = map_path(fetch, "test-coarse")
    _deflate_all(coarse_reach, path)
    assert not packed_as_written(path)
    got = cached_map(fetch, "test-coarse", progress=False)
    assert packed_as_written(path)  # the joint values are stored as they are now
    ref = load(coarse_reach)
    again = load(path)
    for name in ("reachable", "joint_indices", "joint_values", "joint_alternatives", "sdf"):
        a, b, c = getattr(got, name), getattr(ref, name), getattr(again, name)
        assert a.tobytes() == b.tobytes() == c.tobytes(), name
    mtime = path.stat().st_mtime_ns
    cached_map(fetch, "test-coarse", progress=False)
    assert path.stat().st_mtime_ns == mtime  # once only
