"""Convex decomposition of an object mesh (its collision shape in physics), cached on disk.

:func:`convex_parts` returns the convex pieces of a trimesh mesh in the mesh frame (metres):
the convex hull when the mesh is convex enough, else V-HACD (trimesh + vhacdx) or CoACD. The
pieces are cached in ``<reachgrasp cache>/physics/decomp-<key>.npz``, the key hashing the
mesh's vertices and faces and the decomposition parameters; files are written atomically.
A decomposition that has to be computed (V-HACD or CoACD, which can take a minute) says so
on stderr, once when it starts and once when it ends.
"""

from __future__ import annotations

import hashlib
import sys
import time
import warnings
from dataclasses import dataclass
from typing import Any

import numpy as np

from reachgrasp.disk_cache import DiskCache
from reachgrasp.errors import MeshError
from reachgrasp.physics.params import DecompositionParams

__all__ = ["ConvexParts", "convex_parts", "mesh_key"]

FORMAT_VERSION = 1


@dataclass(frozen=True)
class ConvexParts:
    """Convex pieces: ``vertices[i] (n_i, 3)`` and ``faces[i] (m_i, 3)`` in the mesh frame (m),
    ``method`` used (``hull``, ``vhacd`` or ``coacd``), ``fill`` = mesh volume / hull volume."""

    vertices: tuple[np.ndarray, ...]
    faces: tuple[np.ndarray, ...]
    method: str
    fill: float
    key: str

    def __len__(self) -> int:
        return len(self.vertices)

    def meshes(self) -> list:
        import trimesh

        return [trimesh.Trimesh(v, f, process=False) for v, f in
                zip(self.vertices, self.faces, strict=True)]


def mesh_key(mesh, p: DecompositionParams) -> str:
    """Hex digest of the mesh geometry and the decomposition parameters."""
    h = hashlib.sha256()
    h.update(np.ascontiguousarray(mesh.vertices, dtype=np.float64).tobytes())
    h.update(np.ascontiguousarray(mesh.faces, dtype=np.int64).tobytes())
    h.update(repr((FORMAT_VERSION, p.method, p.convex_fill, p.max_hulls, p.resolution,
                   p.coacd_threshold, p.min_part_volume)).encode())
    return h.hexdigest()[:24]


_CACHE = DiskCache("physics", "convex decomposition")


def _fill(mesh) -> float:
    hull = mesh.convex_hull
    if hull.volume <= 0:
        raise MeshError("object mesh has no volume")
    vol = abs(mesh.volume) if mesh.is_watertight else 0.0
    return float(min(vol / hull.volume, 1.0))


def _decompose(mesh, p: DecompositionParams, method: str) -> list:
    if method == "hull":
        return [mesh.convex_hull]
    if method == "coacd":
        try:
            import coacd
        except ImportError:
            raise MeshError("decomposition method coacd needs the coacd package "
                            "(pip install coacd)") from None
        import trimesh

        coacd.set_log_level("error")
        parts = coacd.run_coacd(coacd.Mesh(np.asarray(mesh.vertices), np.asarray(mesh.faces)),
                                threshold=p.coacd_threshold, max_convex_hull=p.max_hulls)
        return [trimesh.Trimesh(v, f).convex_hull for v, f in parts]
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            parts = mesh.convex_decomposition(maxConvexHulls=p.max_hulls,
                                              resolution=p.resolution)
    except (ImportError, ValueError) as exc:
        raise MeshError(f"V-HACD decomposition failed (needs vhacdx): {exc}") from None
    if not isinstance(parts, list):
        parts = [parts]
    return [q.convex_hull for q in parts]


def _compute(mesh, p: DecompositionParams, key: str, announce: bool = True) -> ConvexParts:
    fill = _fill(mesh)
    method = p.method
    if method == "auto":
        method = "hull" if fill >= p.convex_fill else "vhacd"
    t = time.perf_counter()
    if method != "hull" and announce:
        print(f"reachgrasp: decomposing the object mesh ({len(mesh.faces):,} faces) into "
              f"convex parts with {method.upper()} (once: the result is cached)...",
              file=sys.stderr, flush=True)
    parts = [q for q in _decompose(mesh, p, method) if q.volume >= p.min_part_volume]
    if not parts:
        parts = [mesh.convex_hull]
    if method != "hull" and announce:
        print(f"reachgrasp: decomposed into {len(parts)} convex parts in "
              f"{time.perf_counter() - t:.1f} s", file=sys.stderr, flush=True)
    return ConvexParts(tuple(np.asarray(q.vertices, float) for q in parts),
                       tuple(np.asarray(q.faces, np.int64) for q in parts), method, fill, key)


def _save(key: str, cp: ConvexParts) -> None:
    arrays: dict[str, Any] = {"method": np.array(cp.method), "fill": np.array(cp.fill),
                              "version": np.array(FORMAT_VERSION)}
    for i, (v, f) in enumerate(zip(cp.vertices, cp.faces, strict=True)):
        arrays[f"v{i}"], arrays[f"f{i}"] = v, f
    _CACHE.write(f"decomp-{key}", arrays)


def _load(key: str) -> ConvexParts | None:
    """The stored decomposition of ``key``; None when absent, unreadable or partial."""
    def decode(z) -> ConvexParts | None:
        if int(z["version"]) != FORMAT_VERSION:
            return None
        n = sum(1 for k in z.files if k.startswith("v") and k[1:].isdigit())
        verts = tuple(np.asarray(z[f"v{i}"], float) for i in range(n))
        faces = tuple(np.asarray(z[f"f{i}"], np.int64) for i in range(n))
        return ConvexParts(verts, faces, str(z["method"]), float(z["fill"]), key)

    return _CACHE.read(f"decomp-{key}", decode)


_MEMO: dict[str, ConvexParts] = {}


def convex_parts(mesh, params: DecompositionParams | None = None,
                 cache: bool = True, announce: bool = True) -> ConvexParts:
    """Convex pieces of ``mesh`` (trimesh, metres), from memory, the disk cache or computed
    (``announce``: a line on stderr when a decomposition starts and ends)."""
    p = params or DecompositionParams()
    key = mesh_key(mesh, p)
    if key in _MEMO:
        return _MEMO[key]
    cp = _load(key) if cache else None
    if cp is None:
        cp = _compute(mesh, p, key, announce)
        if cache:
            _save(key, cp)
    _MEMO[key] = cp
    return cp
