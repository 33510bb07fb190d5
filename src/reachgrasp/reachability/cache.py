"""On-disk cache of reachability maps of robots on grid presets or custom grids.

``cached_map("fetch", "fetch-paper")`` loads ``$REACHGRASP_CACHE`` (default
``~/.cache/reachgrasp``) ``/fetch-fetch-paper-<build key>-v2.reach`` or builds it once (about
a minute for fetch-paper on two cores) and saves it atomically. Any robot (a robot file) and
any grid work the same way. The build key (:func:`~.build.build_key`) covers everything the
map depends on: the robot model, its collision margin and fixtures, the grid, the seed and
the IK settings; so a map built for an older model, another margin or other fixtures is never
reused, and the model hash is checked on load too; a damaged file is built again. Maps that
older copies of reachgrasp named by the model hash alone (format 2, ``-v2``, and format 1)
are taken over when their stored build key matches: a format-1 map is brought up to date once
(:func:`~.build.with_alternatives`) rather than built again; both are left in place for those
copies. Processes that want the same
missing map at once build it once: the first holds a lock
(:func:`reachgrasp.fileio.file_lock`), the others wait for it and then load its map.
"""

from __future__ import annotations

import shutil
import sys
from pathlib import Path

from reachgrasp.errors import FileFormatError, InputError
from reachgrasp.fileio import cache_root, file_lock
from reachgrasp.reachability.build import (
    BUILD_IK_SETTINGS,
    build_key,
    build_map,
    with_alternatives,
)
from reachgrasp.reachability.grid import GridSpec
from reachgrasp.reachability.grid_default import robot_grid
from reachgrasp.reachability.grid_file import grid_key
from reachgrasp.reachability.storage import ReachabilityMap, load, packed_as_written, save
from reachgrasp.robots.registry import Robot

__all__ = ["is_cached", "cache_dir", "cached_map", "cached_map_path", "map_path"]


def cache_dir() -> Path:
    d = cache_root()
    try:
        d.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise InputError(f"cannot create the map cache {d}: {exc.strerror or exc} (set "
                         "REACHGRASP_CACHE to a writable folder)") from None
    return d


def cached_map_path(robot_name: str, grid: str, key: str, version: int = 2) -> Path:
    """Where the cache keeps the map of robot ``robot_name`` on the grid named ``grid`` (a
    preset's name or :func:`grid_key`) under ``key``: the map's build key (older copies used
    the model hash); format 2 maps (with alternative configurations) carry ``-v2`` in the
    name."""
    stem = f"{robot_name}-{grid}-{key[:12]}"
    return cache_dir() / (f"{stem}-v2.reach" if version == 2 else f"{stem}.reach")


def _grid_and_key(robot: Robot, grid: str | dict | GridSpec | None) -> tuple[GridSpec, str]:
    """``robot``'s grid for ``grid`` and the build key its cached map is made with."""
    spec = robot_grid(robot, grid)
    bound = spec.bind_default(robot.model.base, robot.model.tip)
    return spec, build_key(robot, bound, 0, BUILD_IK_SETTINGS)


def map_path(robot: Robot, grid: str | dict | GridSpec | None = None) -> Path:
    """The cache path of ``robot``'s map on ``grid`` (see :func:`cached_map`)."""
    spec, key = _grid_and_key(robot, grid)
    return cached_map_path(robot.name, grid_key(spec), key)


def is_cached(robot: Robot, grid: str | dict | GridSpec | None = None) -> bool:
    """Whether :func:`cached_map` would find ``robot``'s map on ``grid`` in the cache (this
    layout or an older copy's) instead of building it."""
    spec, key = _grid_and_key(robot, grid)
    name = grid_key(spec)
    return any(cached_map_path(robot.name, name, k, v).exists()
               for k, v in ((key, 2), (robot.model.model_hash, 2), (robot.model.model_hash, 1)))


def cached_map(robot: str | Robot, grid: str | dict | GridSpec | None = None,
               progress: bool = True) -> ReachabilityMap:
    """The reachability map of ``robot`` (a bundled name, a robot file or a loaded robot) on
    ``grid`` (preset name, grid file, mapping or spec; default: the robot's default grid),
    built on first use (:func:`cached_map_path` names the file)."""
    from reachgrasp.robots.registry import load_robot

    rob = load_robot(robot) if isinstance(robot, str) else robot
    spec, key = _grid_and_key(rob, grid)
    path = cached_map_path(rob.name, grid_key(spec), key)

    def cached(p: Path) -> ReachabilityMap:
        return load(p, expect_model_hash=rob.model.model_hash, expect_robot=rob.name)

    if path.exists():
        try:
            rmap = cached(path)
        except FileFormatError as exc:  # damaged: built again below, under the lock
            print(f"reachgrasp: rebuilding the damaged cached map ({exc})", file=sys.stderr)
        else:
            if not packed_as_written(path):  # an older layout: written again, once
                with file_lock(path):
                    if not packed_as_written(path):
                        save(rmap, path)
            return rmap

    def waiting() -> None:
        print(f"reachgrasp: waiting for another process building {path}", file=sys.stderr,
              flush=True)

    with file_lock(path, on_wait=waiting):
        if path.exists():  # built by the process we waited for (or damaged)
            try:
                return cached(path)
            except FileFormatError:
                pass
        # an older copy's map named by the model hash, built with the same key: format 2 is
        # taken as it is, format 1 gets the alternatives
        for version in (2, 1):
            old = cached_map_path(rob.name, grid_key(spec), rob.model.model_hash, version)
            if not old.exists():
                continue
            try:
                rmap = cached(old)
            except FileFormatError:
                continue
            if rmap.build.get("key") == key:
                if version == 1:
                    rmap = with_alternatives(rmap, rob)
                save(rmap, path)
                return rmap
        chunks = path.with_name(path.name + ".chunks")
        rmap = build_map(rob, spec, chunk_dir=chunks, progress=progress)
        save(rmap, path)
        shutil.rmtree(chunks, ignore_errors=True)
    return rmap
