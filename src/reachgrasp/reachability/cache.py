"""On-disk cache of reachability maps of robots on grid presets or custom grids.

``cached_map("fetch", "fetch-paper")`` loads ``$REACHGRASP_CACHE`` (default
``~/.cache/reachgrasp``) ``/fetch-fetch-paper-<model hash>.reach`` or builds it once (about a
minute for fetch-paper on two cores) and saves it atomically. Any robot (a robot file) and
any grid work the same way. A map built for an older robot
model is never reused: the model hash is part of the name and checked on load.
"""

from __future__ import annotations

import os
import shutil
from pathlib import Path

from reachgrasp.reachability.build import build_map
from reachgrasp.reachability.grid import GridSpec
from reachgrasp.reachability.grid_default import robot_grid
from reachgrasp.reachability.grid_file import grid_key
from reachgrasp.reachability.storage import ReachabilityMap, load, save
from reachgrasp.robots.registry import Robot

__all__ = ["cache_dir", "cached_map"]


def cache_dir() -> Path:
    d = Path(os.environ.get("REACHGRASP_CACHE", Path.home() / ".cache" / "reachgrasp"))
    d.mkdir(parents=True, exist_ok=True)
    return d


def cached_map(robot: str | Robot, grid: str | dict | GridSpec | None = None,
               progress: bool = True) -> ReachabilityMap:
    """The reachability map of ``robot`` (a bundled name, a robot file or a loaded robot) on
    ``grid`` (preset name, grid file, mapping or spec; default: the robot's default grid),
    built on first use. Files are named ``ROBOT-GRID-<model hash>.reach`` with GRID the
    preset's name (or a digest of the bounds and steps, :func:`grid_key`)."""
    from reachgrasp.robots.registry import load_robot

    rob = load_robot(robot) if isinstance(robot, str) else robot
    spec = robot_grid(rob, grid)
    path = cache_dir() / f"{rob.name}-{grid_key(spec)}-{rob.model.model_hash[:12]}.reach"
    if path.exists():
        return load(path, expect_model_hash=rob.model.model_hash, expect_robot=rob.name)
    chunks = path.with_name(path.name + ".chunks")
    rmap = build_map(rob, spec, chunk_dir=chunks, progress=progress)
    save(rmap, path)
    shutil.rmtree(chunks, ignore_errors=True)
    return rmap
