"""What scenes of one robot share, loaded once per process: robots, maps, arm indexes, hands.

A new scene then costs only its own work (object pose, obstacles, embedding, planning): the
robot model and its collision model, the reachability map (a grid preset from the cache or
a ``.reach`` path; a file is read again when its size or modification time changes), the
arm index of the map (:class:`~reachgrasp.reachability.embedding.ArmIndex`) and the hand
descriptions are kept here. Every function is safe to call from several threads.
"""

from __future__ import annotations

import os
import threading
from collections.abc import Callable
from typing import Any

from reachgrasp.errors import FileFormatError
from reachgrasp.grasping.hands import Hand, load_hand
from reachgrasp.reachability.arm_check import ArmChecker
from reachgrasp.reachability.cache import cached_map
from reachgrasp.reachability.embedding import ArmIndex, plain_sdf
from reachgrasp.reachability.sdf_update import IncrementalSdf
from reachgrasp.reachability.storage import ReachabilityMap, load
from reachgrasp.robots.registry import Robot, load_robot

__all__ = ["robot", "reach_map", "arm_index", "sdf_state", "hand", "clear"]

_LOCK = threading.RLock()
_CACHE: dict[tuple, Any] = {}


def _get(key: tuple, make: Callable[[], Any]) -> Any:
    with _LOCK:
        if key not in _CACHE:
            _CACHE[key] = make()
        return _CACHE[key]


def clear() -> None:
    """Forget everything loaded (tests; a long-running process after a map rebuild)."""
    with _LOCK:
        _CACHE.clear()


def robot(name: str) -> Robot:
    """The robot ``name`` (bundled name or robot file; its collision model built once)."""
    def make() -> Robot:
        r = load_robot(name)
        r.collision  # noqa: B018 (build the cached collision model now)
        return r
    return _get(("robot", name), make)


def reach_map(robot_name: str, reachability: str, progress: bool = True) -> ReachabilityMap:
    """The map of a scene's ``reachability`` entry: a ``.reach`` path, a grid preset or grid
    file, or empty (the robot's default grid), from the map cache."""
    r = robot(robot_name)
    if reachability.endswith(".reach"):
        try:
            st = os.stat(reachability)
        except OSError:
            raise FileFormatError(f"reachability file not found: {reachability}") from None
        key: tuple = ("map", os.path.abspath(reachability), st.st_size, st.st_mtime_ns)
        m = _get(key, lambda: load(reachability))
    else:
        m = _get(("map", robot_name, reachability),
                 lambda: cached_map(r, reachability or None, progress=progress))
    if m.robot != r.name or m.model_hash != r.model.model_hash:
        raise FileFormatError(f"reachability file {reachability} was built for robot "
                              f"'{m.robot}' (model {m.model_hash[:12]}), not for the "
                              f"scene's '{r.name}' (model {r.model.model_hash[:12]})")
    if m.spec.link != r.model.tip:
        raise FileFormatError(f"reachability file is for link '{m.spec.link}', the robot's "
                              f"reachability link is '{r.model.tip}'")
    return m


def arm_index(robot_name: str, rmap: ReachabilityMap) -> ArmIndex:
    """The arm index of ``rmap`` (one per map object) for the robot ``robot_name``."""
    r = robot(robot_name)
    checker = _get(("checker", robot_name), lambda: ArmChecker(r.collision))
    return _get(("arm", robot_name, id(rmap)), lambda: (rmap, ArmIndex(checker, rmap)))[1]


def sdf_state(rmap: ReachabilityMap) -> IncrementalSdf | None:
    """The updatable SDF of ``rmap``'s plain reachability (one per map object; read-only:
    scenes work on copies), from the second scene on: a process that prepares one scene
    computes its embedded SDF directly instead."""
    with _LOCK:
        uses = _CACHE.get(("sdf-uses", id(rmap)), 0) + 1
        _CACHE[("sdf-uses", id(rmap))] = uses
    if uses < 2:
        return None
    return _get(("sdf", id(rmap)), lambda: (rmap, plain_sdf(rmap)))[1]


def hand(name: str) -> Hand:
    """The hand description ``name`` (a bundled name or a YAML path)."""
    return _get(("hand", name), lambda: load_hand(name))
