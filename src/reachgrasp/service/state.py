"""The service's state: prepared scenes, each replaced whole on an obstacle update.

A plan takes the scene's current :class:`~reachgrasp.workspace.prepare.PreparedScene` and
keeps using it; an obstacle update works on a copy and then swaps it in (one update at a time
per scene), so plans never see a half-updated scene and need no lock.
"""

from __future__ import annotations

import itertools
import threading
from collections.abc import Callable
from pathlib import Path

from reachgrasp.errors import InputError
from reachgrasp.reachability.embedding import EmbeddingUpdate
from reachgrasp.workspace.prepare import PreparedScene, prepare
from reachgrasp.workspace.scene import Scene, load_scene, scene_from_dict

__all__ = ["ServiceState", "UnknownScene"]


class UnknownScene(InputError):
    """A scene id or obstacle the service does not know (HTTP 404)."""


class ServiceState:
    """Prepared scenes of one robot, by id."""

    def __init__(self, robot: str) -> None:
        self.robot = robot
        self._scenes: dict[str, PreparedScene] = {}
        self._locks: dict[str, threading.Lock] = {}
        self._lock = threading.Lock()
        self._ids = itertools.count(1)

    def _load(self, spec: str | dict) -> Scene:
        if isinstance(spec, dict):
            scene = scene_from_dict(spec, None, name=str(spec.get("name", "inline")))
        else:
            scene = load_scene(spec)
        if scene.robot != self.robot:
            raise InputError(f"this server plans for robot '{self.robot}', the scene is for "
                             f"'{scene.robot}'")
        return scene

    def get(self, spec: str | dict) -> tuple[str, PreparedScene]:
        """A prepared scene by id, else by bundled name or path (prepared once, kept under that
        name), else from a scene mapping (prepared for this request only)."""
        if isinstance(spec, str):
            with self._lock:
                if spec in self._scenes:
                    return spec, self._scenes[spec]
            if not Path(spec).is_file() and "/" not in spec:
                raise UnknownScene(f"no scene with id '{spec}' (known: "
                                   f"{', '.join(self._scenes) or 'none'})")
            ps = prepare(self._load(spec))
            with self._lock:
                return spec, self._scenes.setdefault(spec, ps)
        return "", prepare(self._load(spec))

    def add(self, spec: str | dict, sid: str | None) -> tuple[str, PreparedScene]:
        """Prepare a scene and keep it under ``sid`` (default: the next free ``s<N>``)."""
        ps = prepare(self._load(spec))
        with self._lock:
            if sid is None:
                sid = next(f"s{i}" for i in self._ids if f"s{i}" not in self._scenes)
            self._scenes[sid] = ps
        return sid, ps

    def ids(self) -> list[str]:
        with self._lock:
            return list(self._scenes)

    def update(self, sid: str, fn: Callable[[PreparedScene], EmbeddingUpdate]
               ) -> tuple[PreparedScene, EmbeddingUpdate]:
        """Apply ``fn(copy)`` to a copy of scene ``sid`` and swap it in; returns both."""
        with self._lock:
            if sid not in self._scenes:
                raise UnknownScene(f"no scene with id '{sid}'")
            lock = self._locks.setdefault(sid, threading.Lock())
        with lock:
            new = self._scenes[sid].copy()
            out = fn(new)
            with self._lock:
                self._scenes[sid] = new
        return new, out
