"""Loaded objects kept on disk, so that a later process skips the mesh work and trimesh.

A :class:`~reachgrasp.grasping.objects.GraspObject` takes a mesh (built, read or repaired
with trimesh) and its signed-distance grid, both slow next to a warm plan, and so is
trimesh's own import. The store keeps the finished object's arrays (the
surface planned on, the grid, centre of mass and radius, and the derived data a scene needs
from the mesh: bounds, the clearance check's surface samples, the oriented bounding box) in
``$REACHGRASP_CACHE/objects/<key>.npz`` (default ``~/.cache/reachgrasp``). The key hashes:

* the object spec, grid pitch and pad;
* the bytes of the mesh file for a file or ``ycb:`` spec (a changed file is a new key);
* the source text of the modules that build objects, and the numpy, scipy and trimesh
  versions (another code version, a second installed copy that differs, gets its own key).

Entries are kept by :class:`reachgrasp.disk_cache.DiskCache` (atomic writes; an entry that
cannot be read or does not match its key is rebuilt and replaced, and a read-only cache only
costs the computation). The material is not part of the entry (the caller sets it).
"""

from __future__ import annotations

import hashlib
import json
from importlib import metadata
from pathlib import Path
from typing import Any

import numpy as np

from reachgrasp.disk_cache import DiskCache, cache_key

__all__ = ["STORE_VERSION", "entry_key", "read_entry", "write_entry"]

#: Layout version of an entry (part of the key).
STORE_VERSION = 1

_PACKAGE = Path(__file__).resolve().parents[1]
_SOURCES = ("grasping/objects.py", "grasping/object_store.py", "grasping/distance_grid.py",
            "geometry/shapes.py", "geometry/mesh_io.py")
_ARRAYS = {"vertices": (np.float64, 2), "faces": (np.int64, 2), "grid_lo": (np.float64, 1),
           "grid_values": (np.float64, 3), "grid_grad": (np.float64, 4),
           "center_of_mass": (np.float64, 1), "bounds": (np.float64, 2),
           "surface_samples": (np.float64, 2), "obb_half": (np.float64, 1),
           "obb_pose": (np.float64, 2)}
_code: str | None = None
_CACHE = DiskCache("objects", "object cache")


def _code_hash() -> str:
    """Hash of the object-building sources and of the libraries they call."""
    global _code
    if _code is None:
        h = hashlib.sha256()
        for rel in _SOURCES:
            h.update(rel.encode() + b"\0" + (_PACKAGE / rel).read_bytes())
        for dist in ("numpy", "scipy", "trimesh"):
            try:
                h.update(f"{dist}={metadata.version(dist)};".encode())
            except metadata.PackageNotFoundError:
                h.update(f"{dist}=none;".encode())
        _code = h.hexdigest()
    return _code


def entry_key(spec: str, pitch: float, pad: float, source: Path | None) -> str:
    """The key of an object: spec, grid pitch and pad (m), the mesh file's bytes
    (``source``, None for a built-in shape) and the code version (32 hex digits)."""
    head = f"v{STORE_VERSION}|{spec}|{pitch!r}|{pad!r}|{_code_hash()}|"
    if source is None:
        return cache_key(head)
    return cache_key(head, hashlib.sha256(source.read_bytes()).digest())


def _decode(z) -> tuple[dict, dict[str, np.ndarray]]:
    return json.loads(str(z["header"])), {k: np.array(z[k]) for k in _ARRAYS}


def read_entry(key: str) -> tuple[dict, dict[str, np.ndarray]] | None:
    """``(header, arrays)`` of entry ``key``, or None when it is absent, unreadable or not
    the entry of ``key`` (every array present with its dtype and rank)."""
    got = _CACHE.read(key, _decode)
    if got is None:
        return None
    header, arrays = got
    if not isinstance(header, dict) or header.get("key") != key:
        return None
    for k, (dtype, ndim) in _ARRAYS.items():
        if arrays[k].dtype != dtype or arrays[k].ndim != ndim:
            return None
    return header, arrays


def write_entry(key: str, header: dict, arrays: dict[str, np.ndarray]) -> None:
    """Store entry ``key`` atomically; an unwritable cache is no error."""
    data: dict[str, Any] = {k: np.ascontiguousarray(arrays[k], dtype=dt)
                            for k, (dt, _) in _ARRAYS.items()}
    _CACHE.write(key, {"header": np.array(json.dumps({**header, "key": key})), **data})
