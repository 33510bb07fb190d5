"""The service's state: prepared scenes, kept in a least-recently-used store with a byte
budget, each replaced whole on an obstacle update.

A plan takes the scene's current :class:`~reachgrasp.workspace.prepare.PreparedScene` and
keeps using it; an obstacle update works on a copy and then swaps it in. Every change of one
scene id (an update, a reset by ``POST /scenes`` with that id, a delete) holds that id's
lock, so they are applied one after another and none is lost; plans need no lock.

A scene named by path is read here (never through a path the allow-list refused), keyed by
its resolved path and its content hash: an edited file is prepared again. Scene files,
inline scenes and every file they name pass :class:`~reachgrasp.service.files.FileAccess`.
"""

from __future__ import annotations

import hashlib
import itertools
import os
import stat
import threading
from collections import OrderedDict
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from reachgrasp.errors import InputError, ReachgraspError
from reachgrasp.reachability.embedding import EmbeddingUpdate
from reachgrasp.service.files import FileAccess, NeedsBuild, check_scene, redact, scene_paths
from reachgrasp.service.limits import ServiceLimits
from reachgrasp.workspace.prepare import PreparedScene, prepare
from reachgrasp.workspace.scene import Scene, bundled_scenes, scene_from_dict

__all__ = ["ServiceState", "UnknownScene", "scene_bytes"]


class UnknownScene(InputError):
    """A scene id or obstacle the service does not know (HTTP 404)."""


def scene_bytes(ps: PreparedScene) -> int:
    """Bytes of the numpy arrays a prepared scene holds of its own (the maps, robot and
    object it shares with other scenes are not counted)."""
    shared: set[int] = set()
    _walk([ps.rmap, ps.robot, ps.obj], shared, None)
    own: set[int] = set()
    return _walk([ps.embedding, ps.rmap_embedded, ps.collision], own, shared)


def _walk(roots: list, seen: set[int], skip: set[int] | None, budget: int = 200_000) -> int:
    total, stack = 0, list(roots)
    while stack and budget > 0:
        o = stack.pop()
        i = id(o)
        if o is None or i in seen or (skip is not None and i in skip):
            continue
        seen.add(i)
        budget -= 1
        if isinstance(o, np.ndarray):
            total += o.nbytes
        elif isinstance(o, dict):
            stack.extend(o.values())
        elif isinstance(o, (list, tuple, set, frozenset)):
            stack.extend(o)
        elif hasattr(o, "__dict__") and not isinstance(o, type) and not callable(o):
            stack.extend(vars(o).values())
        elif hasattr(o, "__slots__"):
            stack.extend(getattr(o, s, None) for s in o.__slots__)
    return total


@dataclass
class _Entry:
    ps: PreparedScene
    nbytes: int
    digest: str = ""  # content hash of the scene file (scenes loaded by path)


class ServiceState:
    """Prepared scenes of one robot, by id, within ``limits`` (kept scenes), reading files
    only through ``access``."""

    def __init__(self, robot: str, access: FileAccess | None = None,
                 limits: ServiceLimits | None = None) -> None:
        self.robot = robot
        self.access = access or FileAccess()
        self.limits = limits or ServiceLimits()
        self._scenes: OrderedDict[str, _Entry] = OrderedDict()
        self._locks: dict[str, threading.Lock] = {}
        self._lock = threading.Lock()
        self._ids = itertools.count(1)

    # ------------------------------------------------------------------ loading
    def _read(self, spec: str) -> tuple[str, dict, Path | None, str]:
        """A scene named by bundled name or path: ``(id, mapping, folder, content hash)``."""
        bundled = bundled_scenes()
        if spec in bundled:
            p = Path(os.path.realpath(bundled[spec]))
        else:
            p = self.access.check("scene", spec)
        try:  # non-blocking and not through a symlink: a FIFO or a swapped link is refused
            fd = os.open(p, os.O_RDONLY | os.O_NONBLOCK | getattr(os, "O_NOFOLLOW", 0))
        except FileNotFoundError:
            raise UnknownScene(f"no scene with id '{spec[:80]}', and no scene file there"
                               ) from None
        except OSError as exc:
            raise InputError(f"'scene': cannot be read ({exc.strerror})") from None
        with os.fdopen(fd, "rb") as fh:
            if not stat.S_ISREG(os.fstat(fd).st_mode):
                raise InputError("'scene': not a regular file")
            raw = fh.read(self.limits.max_scene_file_bytes + 1)
        if len(raw) > self.limits.max_scene_file_bytes:
            raise InputError(f"'scene': the file is above "
                             f"{self.limits.max_scene_file_bytes:,} bytes")
        import yaml

        from reachgrasp.fileio import parse_yaml

        try:
            data = parse_yaml(raw.decode("utf-8"))
        except (yaml.YAMLError, UnicodeDecodeError):
            raise InputError("'scene': the file is not a valid YAML scene") from None
        if not isinstance(data, dict):
            raise InputError("'scene': the file is not a scene mapping")
        sid = spec if spec in bundled else str(p)
        data.setdefault("name", spec if spec in bundled else f"{p.parent.name}/{p.stem}")
        return sid, data, p.parent, hashlib.sha256(raw).hexdigest()

    def _build(self, d: dict, base: Path | None, from_file: bool) -> PreparedScene:
        """Check a scene mapping (robot, files, map) and prepare it."""
        from_file = from_file or bool(scene_paths(d))  # errors may quote a file's content
        scene = self._scene(d, base, from_file)
        try:
            ps = prepare(scene)
            ps.loaded_hand()  # every file the scene names is read here
            return ps
        except ReachgraspError as exc:
            if not from_file:
                raise
            raise type(exc)(f"'scene' file: {redact(str(exc))}") from None

    def load(self, spec: str | dict) -> Scene:
        """A scene by bundled name, allowed path or mapping, checked (robot, files, map) but
        not prepared: for requests that prepare it their own way (``POST /base``)."""
        if isinstance(spec, dict):
            return self._scene(spec, None, bool(scene_paths(spec)))
        if "/" not in spec and spec not in bundled_scenes():
            raise UnknownScene(f"no scene file or bundled scene '{spec[:80]}'")
        _, data, base, _ = self._read(spec)
        return self._scene(data, base, spec not in bundled_scenes())

    def _scene(self, d: dict, base: Path | None, from_file: bool) -> Scene:
        """Check a scene mapping: its robot, the files it names, its map."""
        robot = d.get("robot")
        if robot != self.robot:
            what = "the scene file" if from_file else "the scene"
            shown = "another robot" if from_file or not isinstance(robot, str) else \
                f"'{robot[:40]}'"
            raise InputError(f"this server plans for robot '{self.robot}', {what} is for "
                             f"{shown}")
        check_scene(self.access, d, base)
        try:
            scene = scene_from_dict(d, base, name=str(d.get("name", "inline"))[:200])
            self._check_map(scene)
            return scene
        except (NeedsBuild, UnknownScene):
            raise
        except ReachgraspError as exc:
            if not from_file:
                raise
            raise type(exc)(f"'scene' file: {redact(str(exc))}") from None

    def _check_map(self, scene: Scene) -> None:
        """A map the scene needs must exist unless builds are allowed (:class:`NeedsBuild`)."""
        if self.limits.allow_builds or scene.reachability.endswith(".reach"):
            return
        from reachgrasp.reachability.cache import is_cached
        from reachgrasp.workspace import resources

        grid = scene.reachability or None
        if not is_cached(resources.robot(scene.robot), grid):
            g = scene.reachability or "(the robot's default)"
            raise NeedsBuild(f"the reachability map of robot '{self.robot}' on grid {g} is "
                             f"not built: run 'reachgrasp reach build --robot {self.robot}"
                             f"{' --grid ' + scene.reachability if scene.reachability else ''}"
                             "' first (or start the server with --allow-builds)")

    # ------------------------------------------------------------------ the store
    def _keep(self, sid: str, entry: _Entry) -> None:
        """Store ``entry`` under ``sid`` (caller holds ``self._lock``) and drop the least
        recently used scenes beyond the budget (never the one just stored)."""
        self._scenes[sid] = entry
        self._scenes.move_to_end(sid)
        total = sum(e.nbytes for e in self._scenes.values())
        while len(self._scenes) > 1 and (total > self.limits.scene_bytes
                                         or len(self._scenes) > self.limits.max_scenes):
            old, e = self._scenes.popitem(last=False)
            self._locks.pop(old, None)
            total -= e.nbytes

    def _scene_lock(self, sid: str) -> threading.Lock:
        with self._lock:
            return self._locks.setdefault(sid, threading.Lock())

    def get(self, spec: str | dict) -> tuple[str, PreparedScene]:
        """A prepared scene by id, else by bundled name or path (prepared once per content,
        kept under its resolved path), else from a scene mapping (this request only)."""
        if isinstance(spec, dict):
            return "", self._build(spec, None, from_file=False)
        with self._lock:
            e = self._scenes.get(spec)
            if e is not None and not e.digest:  # a kept scene (POST /scenes)
                self._scenes.move_to_end(spec)
                return spec, e.ps
        if "/" not in spec and spec not in bundled_scenes():
            raise UnknownScene(f"no scene with id '{spec[:80]}' (known: "
                               f"{', '.join(self.ids()) or 'none'})")
        sid, data, base, digest = self._read(spec)
        with self._scene_lock(sid):
            with self._lock:
                e = self._scenes.get(sid)
                if e is not None and e.digest == digest:
                    self._scenes.move_to_end(sid)
                    return sid, e.ps
            ps = self._build(data, base, from_file=spec not in bundled_scenes())
            with self._lock:
                self._keep(sid, _Entry(ps, scene_bytes(ps), digest))
        return sid, ps

    def add(self, spec: str | dict, sid: str | None) -> tuple[str, PreparedScene]:
        """Prepare a scene and keep it under ``sid`` (default: the next free ``s<N>``); a
        reset of an existing id waits for that scene's update in progress."""
        if isinstance(spec, dict):
            ps = self._build(spec, None, from_file=False)
        else:
            ps = self.get(spec)[1]
        with self._lock:
            if sid is None:
                sid = next(f"s{i}" for i in self._ids if f"s{i}" not in self._scenes)
        n = scene_bytes(ps)
        with self._scene_lock(sid), self._lock:
            self._keep(sid, _Entry(ps, n))
        return sid, ps

    def delete(self, sid: str) -> None:
        """Forget the kept scene ``sid`` (after its update in progress)."""
        with self._scene_lock(sid), self._lock:
            if sid not in self._scenes:
                raise UnknownScene(f"no scene with id '{sid[:80]}'")
            del self._scenes[sid]
            self._locks.pop(sid, None)

    def ids(self) -> list[str]:
        with self._lock:
            return [k for k, e in self._scenes.items() if not e.digest]

    def kept_bytes(self) -> int:
        with self._lock:
            return sum(e.nbytes for e in self._scenes.values())

    def update(self, sid: str, fn: Callable[[PreparedScene], EmbeddingUpdate]
               ) -> tuple[PreparedScene, EmbeddingUpdate]:
        """Apply ``fn(copy)`` to a copy of scene ``sid`` and swap it in; returns both."""
        with self._scene_lock(sid):
            with self._lock:
                e = self._scenes.get(sid)
                if e is None or e.digest:
                    raise UnknownScene(f"no scene with id '{sid[:80]}'")
            new = e.ps.copy()
            out = fn(new)
            with self._lock:
                if self._scenes.get(sid) is e:  # not dropped meanwhile
                    self._keep(sid, _Entry(new, scene_bytes(new)))
        return new, out
