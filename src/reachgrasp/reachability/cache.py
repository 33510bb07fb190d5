"""On-disk cache of reachability maps for bundled robots and grid presets.

``cached_map("fetch", "fetch-paper")`` loads ``$REACHGRASP_CACHE`` (default
``~/.cache/reachgrasp``) ``/fetch-fetch-paper-<model hash>.reach`` or builds it once (about a
minute for fetch-paper on two cores) and saves it atomically. A map built for an older robot
model is never reused: the model hash is part of the name and checked on load. Maps of
format 2 (with alternative arm configurations) carry ``-v2`` in their name; a format-1 map of
the same build key is brought up to date once (:func:`~.build.with_alternatives`) rather
than built again, and left in place for older copies of reachgrasp.
"""

from __future__ import annotations

import os
import shutil
from pathlib import Path

from reachgrasp.reachability.build import (
    BUILD_IK_SETTINGS,
    build_key,
    build_map,
    with_alternatives,
)
from reachgrasp.reachability.grid import preset
from reachgrasp.reachability.storage import ReachabilityMap, load, save

__all__ = ["cache_dir", "cached_map"]


def cache_dir() -> Path:
    d = Path(os.environ.get("REACHGRASP_CACHE", Path.home() / ".cache" / "reachgrasp"))
    d.mkdir(parents=True, exist_ok=True)
    return d


def cached_map(robot_name: str, grid: str, progress: bool = True) -> ReachabilityMap:
    """The reachability map of a bundled robot on a grid preset, built on first use."""
    from reachgrasp.robots.registry import load_robot

    spec = preset(grid)
    robot = load_robot(robot_name, tip=spec.link)
    stem = f"{robot_name}-{grid}-{robot.model.model_hash[:12]}"
    path = cache_dir() / f"{stem}-v2.reach"  # format 2: with alternative configurations
    if path.exists():
        return load(path, expect_model_hash=robot.model.model_hash, expect_robot=robot.name)
    old = cache_dir() / f"{stem}.reach"  # format 1, built with the same seed: add them
    if old.exists():
        rmap = load(old, expect_model_hash=robot.model.model_hash, expect_robot=robot.name)
        if rmap.build.get("key") == build_key(robot, spec, 0, BUILD_IK_SETTINGS):
            rmap = with_alternatives(rmap, robot)
            save(rmap, path)
            return rmap
    chunks = path.with_name(path.name + ".chunks")
    rmap = build_map(robot, spec, chunk_dir=chunks, progress=progress)
    save(rmap, path)
    shutil.rmtree(chunks, ignore_errors=True)
    return rmap
