"""Which files the service may open: an allow-list of folders, checked after normalising.

A path from a request (a scene file, and every path inside a scene: robot file, hand file,
object mesh, obstacle meshes, ``.reach`` map or grid file) is made absolute (relative to the
scene file's folder, else to the server's working folder), normalised and its symlinks
resolved (:func:`os.path.realpath`), and must then lie under one of the allowed folders. The
answer does not depend on whether the file exists: a path outside gets
:class:`Forbidden` (HTTP 403) naming the request field, never the file's content or
existence. Files inside the allowed folders are the operator's and are trusted (a robot file
there may name its own meshes).

Errors raised while reading a file's content go through :func:`redact`, which drops the
values they quote, so that no part of a file comes back in an answer.
"""

from __future__ import annotations

import os
import re
from collections.abc import Iterable
from pathlib import Path

import reachgrasp
from reachgrasp.errors import InputError
from reachgrasp.fileio import cache_root

__all__ = ["Forbidden", "NeedsBuild", "FileAccess", "redact", "scene_paths", "check_scene"]


class Forbidden(InputError):
    """A request names a file outside the server's data folders (HTTP 403)."""


class NeedsBuild(InputError):
    """A request needs a reachability map that is not built (HTTP 409)."""


_GOT = re.compile(r"[,:;]?\s*\bgot\b.*$", re.S)
_QUOTED = re.compile(r"'[^']*'|\"[^\"]*\"|\{.*?\}|\[.*?\]|\(.*?\)", re.S)


def redact(msg: str) -> str:
    """``msg`` without the values it quotes (``got ...`` tails, quoted strings, mappings,
    lists, parentheses): the part of an error that may repeat a file's content."""
    first = (msg.splitlines() or [""])[0]
    out = _QUOTED.sub("...", _GOT.sub("", first)).strip()
    return re.sub(r"\s+", " ", out)


class FileAccess:
    """The folders the service may read (``roots``, resolved); default: the package's
    bundled data and the cache folder."""

    def __init__(self, extra: Iterable[str | Path] = (), defaults: bool = True) -> None:
        roots: list[Path] = []
        if defaults:
            roots += [Path(reachgrasp.__file__).parent, cache_root()]
        for d in extra:
            p = Path(d)
            if not p.is_dir():
                raise InputError(f"--data-dir {d}: not a folder")
            roots.append(p)
        self.roots = tuple(dict.fromkeys(Path(os.path.realpath(r)) for r in roots))

    def check(self, field: str, path: str | os.PathLike, base: Path | None = None) -> Path:
        """``path`` resolved (relative to ``base``), if under an allowed folder; else
        :class:`Forbidden` naming ``field``."""
        raw = os.fspath(path)
        if not isinstance(raw, str) or not raw or "\x00" in raw:
            raise Forbidden(f"'{field}': not an allowed path")
        p = Path(raw)
        if not p.is_absolute():
            p = (base if base is not None else Path.cwd()) / p
        real = Path(os.path.realpath(p))
        for root in self.roots:
            if real == root or real.is_relative_to(root):
                return real
        raise Forbidden(f"'{field}': the path is outside the server's data folders "
                        "(--data-dir)")


def _is_path(value: str, suffixes: tuple[str, ...]) -> bool:
    return value.lower().endswith(suffixes)


def scene_paths(d: dict) -> list[tuple[str, str]]:
    """The ``(field, path)`` pairs of a parsed scene mapping that name files (see the module
    docstring): what :meth:`FileAccess.check` must pass before the scene is built."""
    out: list[tuple[str, str]] = []
    for key, suffixes in (("robot", (".yaml", ".yml")), ("hand", (".yaml", ".yml")),
                          ("reachability", (".reach", ".yaml", ".yml"))):
        v = d.get(key)
        if isinstance(v, str) and _is_path(v, suffixes):
            out.append((f"scene.{key}", v))
    obj = d.get("object")
    if isinstance(obj, dict) and isinstance(obj.get("spec"), str):
        spec = obj["spec"]
        kind, _, rest = spec.partition(":")
        if kind.lower() == "ycb":
            if not re.fullmatch(r"[A-Za-z0-9_\-]+", rest):
                out.append(("scene.object.spec", "/"))  # never an allowed folder itself
        elif kind.lower() not in ("cylinder", "box", "sphere", "bottle", "mug"):
            out.append(("scene.object.spec", spec))
    shapes = [("scene.table", d.get("table"))]
    if isinstance(d.get("obstacles"), list):
        shapes += [(f"scene.obstacles[{i}]", o) for i, o in enumerate(d["obstacles"])]
    for field, s in shapes:
        if isinstance(s, dict) and s.get("path") is not None:
            out.append((f"{field}.path", str(s["path"])))
    return out


def check_scene(access: FileAccess, d: dict, base: Path | None) -> None:
    """Every file a scene mapping names must pass ``access`` (:class:`Forbidden` else)."""
    for field, path in scene_paths(d):
        access.check(field, path, base)
