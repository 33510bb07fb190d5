"""On-disk cache of reachability maps of robots on grid presets or custom grids.

``cached_map("fetch", "fetch-paper")`` loads ``$REACHGRASP_CACHE`` (default
``~/.cache/reachgrasp``) ``/fetch-fetch-paper-<model hash>.reach`` or builds it once (about a
minute for fetch-paper on two cores) and saves it atomically. Any robot (a robot file) and
any grid work the same way. A map built for an older robot model is never reused: the model
hash is part of the name and checked on load; a damaged file is built again. Maps of format 2
(with alternative arm configurations) carry ``-v2`` in their name; a format-1 map of the
same build key is brought up to date once (:func:`~.build.with_alternatives`) rather than
built again, and left in place for older copies of reachgrasp. Processes that want the same
missing map at once build it once: the first holds a lock
(:func:`reachgrasp.fileio.file_lock`), the others wait for it and then load its map.
"""

from __future__ import annotations

import os
import shutil
import sys
from pathlib import Path

from reachgrasp.errors import FileFormatError, InputError
from reachgrasp.fileio import file_lock
from reachgrasp.reachability.build import (
    BUILD_IK_SETTINGS,
    build_key,
    build_map,
    with_alternatives,
)
from reachgrasp.reachability.grid import GridSpec
from reachgrasp.reachability.grid_default import robot_grid
from reachgrasp.reachability.grid_file import grid_key
from reachgrasp.reachability.storage import ReachabilityMap, load, save
from reachgrasp.robots.registry import Robot

__all__ = ["cache_dir", "cached_map", "cached_map_path"]


def cache_dir() -> Path:
    d = Path(os.environ.get("REACHGRASP_CACHE", Path.home() / ".cache" / "reachgrasp"))
    try:
        d.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise InputError(f"cannot create the map cache {d}: {exc.strerror or exc} (set "
                         "REACHGRASP_CACHE to a writable folder)") from None
    return d


def cached_map_path(robot_name: str, grid: str, model_hash: str, version: int = 2) -> Path:
    """Where the cache keeps the map of robot ``robot_name`` (model hash ``model_hash``) on
    the grid named ``grid`` (a preset's name or :func:`grid_key`); format 2 maps (with
    alternative configurations) carry ``-v2`` in the name."""
    stem = f"{robot_name}-{grid}-{model_hash[:12]}"
    return cache_dir() / (f"{stem}-v2.reach" if version == 2 else f"{stem}.reach")


def cached_map(robot: str | Robot, grid: str | dict | GridSpec | None = None,
               progress: bool = True) -> ReachabilityMap:
    """The reachability map of ``robot`` (a bundled name, a robot file or a loaded robot) on
    ``grid`` (preset name, grid file, mapping or spec; default: the robot's default grid),
    built on first use (:func:`cached_map_path` names the file)."""
    from reachgrasp.robots.registry import load_robot

    rob = load_robot(robot) if isinstance(robot, str) else robot
    spec = robot_grid(rob, grid)
    path = cached_map_path(rob.name, grid_key(spec), rob.model.model_hash)

    def cached(p: Path) -> ReachabilityMap:
        return load(p, expect_model_hash=rob.model.model_hash, expect_robot=rob.name)

    if path.exists():
        try:
            return cached(path)
        except FileFormatError as exc:  # damaged: built again below, under the lock
            print(f"reachgrasp: rebuilding the damaged cached map ({exc})", file=sys.stderr)

    def waiting() -> None:
        print(f"reachgrasp: waiting for another process building {path}", file=sys.stderr,
              flush=True)

    with file_lock(path, on_wait=waiting):
        if path.exists():  # built by the process we waited for (or damaged)
            try:
                return cached(path)
            except FileFormatError:
                pass
        # format 1, built with the same seed: add the alternatives
        old = cached_map_path(rob.name, grid_key(spec), rob.model.model_hash, version=1)
        if old.exists():
            try:
                rmap = cached(old)
            except FileFormatError:
                rmap = None
            bound = spec.bind_default(rob.model.base, rob.model.tip)
            if rmap is not None and rmap.build.get("key") == build_key(rob, bound, 0,
                                                                       BUILD_IK_SETTINGS):
                rmap = with_alternatives(rmap, rob)
                save(rmap, path)
                return rmap
        chunks = path.with_name(path.name + ".chunks")
        rmap = build_map(rob, spec, chunk_dir=chunks, progress=progress)
        save(rmap, path)
        shutil.rmtree(chunks, ignore_errors=True)
    return rmap
