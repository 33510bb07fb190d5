"""The one rule of the package's ``.npz`` disk caches: key, place, atomic write, rebuild.

An entry of cache ``folder`` lives at ``cache_root()/folder/<key>.npz``
(:func:`reachgrasp.fileio.cache_root`). :func:`cache_key` hashes what the entry depends on
(SHA-256 of the parts, in order). :meth:`DiskCache.read` hands the open archive to a
``decode`` function and gives None for a missing, partial, foreign or damaged entry
(:data:`reachgrasp.fileio.DAMAGED`, or ``decode`` returning None), so the caller computes the
value again and :meth:`DiskCache.write` replaces the entry atomically
(:func:`reachgrasp.fileio.atomic_write`). An unwritable cache is no error: it only costs the
computation. The caches: objects (:mod:`reachgrasp.grasping.object_store`), mesh coverings
(:func:`reachgrasp.geometry.mesh_covering.cached_covering`), IK prefilter masks
(:mod:`reachgrasp.robots.reach_prefilter`) and convex decompositions
(:mod:`reachgrasp.physics.decomposition`).
"""

from __future__ import annotations

import hashlib
from collections.abc import Callable, Mapping
from pathlib import Path
from typing import Any, TypeVar

import numpy as np

from reachgrasp.errors import InputError
from reachgrasp.fileio import DAMAGED, atomic_write, cache_root

__all__ = ["DiskCache", "cache_key"]

T = TypeVar("T")


def cache_key(*parts: bytes | str, digits: int = 32) -> str:
    """The first ``digits`` hex digits of the SHA-256 of ``parts`` (strings as UTF-8),
    concatenated in order."""
    h = hashlib.sha256()
    for p in parts:
        h.update(p.encode() if isinstance(p, str) else p)
    return h.hexdigest()[:digits]


class DiskCache:
    """The ``.npz`` entries of one cache folder (``what`` names it in messages)."""

    def __init__(self, folder: str, what: str) -> None:
        self.folder = folder
        self.what = what

    def path(self, key: str) -> Path:
        """Where entry ``key`` lives (the folder is read at each call: ``$REACHGRASP_CACHE``
        may change)."""
        return cache_root() / self.folder / f"{key}.npz"

    def read(self, key: str, decode: Callable[[Any], T | None]) -> T | None:
        """``decode(archive)`` of entry ``key`` (an open ``np.load`` archive, no pickles), or
        None when the entry is absent, damaged, or ``decode`` refuses it."""
        try:
            with np.load(self.path(key), allow_pickle=False) as z:
                return decode(z)
        except DAMAGED:
            return None

    def write(self, key: str, arrays: Mapping[str, Any]) -> bool:
        """Store ``arrays`` as entry ``key`` atomically; False when the cache is unwritable."""
        p = self.path(key)
        try:
            p.parent.mkdir(parents=True, exist_ok=True)
            with atomic_write(p, "wb", what=self.what) as fh:
                np.savez(fh, **arrays)
        except (OSError, InputError):
            return False
        return True
