"""Solid shapes with batched signed distance (metres): box, sphere, cylinder, capsule, mesh.

A shape is posed by ``pose`` (4x4, the shape frame in its parent frame: a link frame for
robot geometry, the robot base frame for fixtures and obstacles). Boxes are centred on their
frame; cylinders and capsules are centred with their axis along the frame's z; ``length`` is
the full length. Signed distance is negative inside; for the primitives it is the compiled
kernel of :mod:`reachgrasp.geometry.kernels`, for a mesh a sampled grid of the mesh itself
(the kernels use a mesh's oriented bounding box, :meth:`Shape.primitive`).

Shapes are also read from plain mappings (YAML/TOML), e.g.::

    {type: box, size: [0.6, 1.2, 0.05], xyz: [0.8, 0, 0.7], rpy: [0, 0, 0]}
    {type: cylinder, radius: 0.05, length: 0.3, xyz: [...]}
    {type: mesh, path: obstacle.stl, scale: 1.0, xyz: [...]}
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from reachgrasp.errors import InputError, MeshError
from reachgrasp.geometry.kernels import BOX, CAPSULE, CYLINDER, SPHERE, local_sdf_batch
from reachgrasp.geometry.mesh_io import describe_size, read_mesh
from reachgrasp.transforms import check_finite, invert, pose_from_xyz_rpy, pose_to_xyz_rpy

__all__ = [
    "Shape",
    "Box",
    "Sphere",
    "Cylinder",
    "Capsule",
    "Mesh",
    "shape_from_dict",
    "shape_to_dict",
    "load_shapes",
]


#: Largest sampled distance grid of a mesh shape (nodes; 8 bytes each).
MAX_GRID_NODES = 20_000_000
#: Largest size of a primitive shape (m): a bigger number is a unit mistake.
MAX_SHAPE_SIZE = 1000.0


def _identity() -> np.ndarray:
    return np.eye(4)


@dataclass
class Shape:
    """Base class: a solid with a pose (4x4, metres) in its parent frame."""

    pose: np.ndarray = field(default_factory=_identity)
    name: str = ""

    def _local(self, points: np.ndarray) -> np.ndarray:
        pts = np.asarray(points, dtype=float)
        Tinv = invert(self.pose)
        return pts @ Tinv[:3, :3].T + Tinv[:3, 3]

    def signed_distance(self, points: np.ndarray) -> np.ndarray:
        """Signed distance (m) of ``points (..., 3)`` in the parent frame; negative inside."""
        return self._local_sdf(self._local(points))

    def _local_sdf(self, p: np.ndarray) -> np.ndarray:
        kind, prm, _ = self.primitive()
        flat = np.ascontiguousarray(p, dtype=np.float64).reshape(-1, 3)
        out = np.empty(flat.shape[0])
        local_sdf_batch(kind, prm, flat, out)
        return out.reshape(np.shape(p)[:-1])

    def primitive(self) -> tuple[int, np.ndarray, np.ndarray]:  # pragma: no cover - abstract
        """``(shape code, params (3,), pose (4x4) of the primitive in the shape frame)`` for
        the compiled kernels (:mod:`reachgrasp.geometry.kernels`)."""
        raise NotImplementedError

    def bounds(self) -> np.ndarray:
        """Axis-aligned bounds ``[[xmin, ymin, zmin], [xmax, ymax, zmax]]`` in the parent frame."""
        c = self._local_corners()
        w = c @ self.pose[:3, :3].T + self.pose[:3, 3]
        return np.stack([w.min(axis=0), w.max(axis=0)])

    def _local_corners(self) -> np.ndarray:  # pragma: no cover - abstract
        raise NotImplementedError

    def support_radius(self) -> float:
        """Radius of a sphere about the shape origin that contains the shape (m)."""
        return float(np.linalg.norm(self._local_corners(), axis=1).max())


def _box_corners(h: np.ndarray) -> np.ndarray:
    s = np.array([[i, j, k] for i in (-1, 1) for j in (-1, 1) for k in (-1, 1)], dtype=float)
    return s * h


@dataclass
class Box(Shape):
    """Box of full edge lengths ``size`` (m), centred on its frame."""

    size: np.ndarray = field(default_factory=lambda: np.ones(3))

    def primitive(self):
        return BOX, 0.5 * np.asarray(self.size, dtype=float), np.eye(4)

    def _local_corners(self):
        return _box_corners(0.5 * np.asarray(self.size, dtype=float))


@dataclass
class Sphere(Shape):
    """Sphere of ``radius`` (m) about its frame origin."""

    radius: float = 0.1

    def primitive(self):
        return SPHERE, np.array([self.radius, 0.0, 0.0], dtype=float), np.eye(4)

    def _local_corners(self):
        return _box_corners(np.full(3, self.radius))

    def support_radius(self):
        return float(self.radius)


@dataclass
class Cylinder(Shape):
    """Cylinder of ``radius`` and full ``length`` (m), axis along local z, centred."""

    radius: float = 0.1
    length: float = 0.2

    def primitive(self):
        return CYLINDER, np.array([self.radius, 0.5 * self.length, 0.0], dtype=float), np.eye(4)

    def _local_corners(self):
        return _box_corners(np.array([self.radius, self.radius, 0.5 * self.length]))


@dataclass
class Capsule(Shape):
    """Capsule: segment of full ``length`` along local z, swept by ``radius`` (m)."""

    radius: float = 0.05
    length: float = 0.2

    def primitive(self):
        return CAPSULE, np.array([self.radius, 0.5 * self.length, 0.0], dtype=float), np.eye(4)

    def _local_corners(self):
        return _box_corners(np.array([self.radius, self.radius, 0.5 * self.length + self.radius]))


@dataclass
class Mesh(Shape):
    """Watertight triangle mesh (any format trimesh reads), scaled to metres.

    Signed distance uses a precomputed grid (``resolution`` m) built on first use, trilinear
    inside the grid, and falls back to the distance to the bounding box outside it.
    """

    path: str = ""
    scale: float = 1.0
    resolution: float = 0.01
    _mesh: object = field(default=None, repr=False)
    _grid: tuple | None = field(default=None, repr=False)
    _cover: dict = field(default_factory=dict, repr=False)
    _arrays: tuple | None = field(default=None, repr=False)  # (vertices, faces, bounds)
    _obb: tuple | None = field(default=None, repr=False)  # (half extents, 4x4 pose)
    _make: Callable[[], Any] | None = field(default=None, repr=False)

    @classmethod
    def from_trimesh(cls, mesh, pose=None, name="", resolution=0.01) -> Mesh:
        m = cls(pose=_identity() if pose is None else np.asarray(pose, float), name=name,
                resolution=resolution)
        m._mesh = mesh
        return m

    @classmethod
    def from_arrays(cls, vertices: np.ndarray, faces: np.ndarray, *, pose=None, name="",
                    bounds: np.ndarray, obb: tuple[np.ndarray, np.ndarray],
                    mesh: Callable[[], Any], resolution: float = 0.01) -> Mesh:
        """A mesh known by its arrays (shape frame, m): ``bounds (2, 3)``, the oriented
        bounding box ``obb`` (half extents, 4x4 pose) and ``mesh()``, which gives the
        trimesh when something needs it (the collision kernels do not)."""
        m = cls(pose=_identity() if pose is None else np.asarray(pose, float), name=name,
                resolution=resolution)
        m._arrays = (vertices, faces, np.asarray(bounds, dtype=float))
        m._obb = (np.asarray(obb[0], dtype=float), np.asarray(obb[1], dtype=float))
        m._make = mesh
        return m

    @property
    def mesh(self):
        if self._mesh is None and self._make is not None:
            self._mesh = self._make()
        if self._mesh is None:
            mesh = read_mesh(self.path, self.scale, "mesh")
            if not mesh.is_watertight:
                try:
                    mesh = mesh.convex_hull
                except Exception as exc:  # qhull: a flat or degenerate mesh
                    raise MeshError(f"mesh {self.path} is not watertight and has no convex "
                                    f"hull ({type(exc).__name__}): flat or degenerate") from None
            if not (float(np.min(mesh.extents)) > 1e-4 and abs(float(mesh.volume)) > 1e-12):
                raise MeshError(f"mesh {self.path} ({describe_size(mesh.extents)}) encloses no "
                                "volume: a flat surface is no solid obstacle")
            self._mesh = mesh
        return self._mesh

    def _local_corners(self):
        lo, hi = self.mesh.bounds if self._arrays is None else self._arrays[2]
        c, h = 0.5 * (lo + hi), 0.5 * (hi - lo)
        return _box_corners(h) + c

    def primitive(self):
        """The mesh's oriented bounding box (the one rule for meshes in the kernels)."""
        if self._obb is not None:
            return BOX, self._obb[0].copy(), self._obb[1].copy()
        obb = self.mesh.bounding_box_oriented
        return (BOX, 0.5 * np.asarray(obb.primitive.extents, dtype=float),
                np.asarray(obb.primitive.transform, dtype=float))

    def covering(self, n_spheres: int = 16) -> tuple[np.ndarray, ...]:
        """Spheres (centres ``(K, 3)`` in the shape frame, radii ``(K,)``, m) whose union
        contains the mesh surface, and a box per sphere holding the same part of the surface
        (poses ``(K, 4, 4)`` in the shape frame, half extents ``(K, 3)``); see
        :func:`~.mesh_covering.cached_covering`."""
        if n_spheres not in self._cover:
            from reachgrasp.geometry.mesh_covering import cached_covering

            V, F = (self.mesh.vertices, self.mesh.faces) if self._arrays is None \
                else self._arrays[:2]
            self._cover[n_spheres] = cached_covering(V, F, n_spheres)
        return tuple(a.copy() for a in self._cover[n_spheres])

    def _build_grid(self):
        import trimesh

        mesh = self.mesh
        lo, hi = mesh.bounds
        pad = 3 * self.resolution
        lo, hi = lo - pad, hi + pad
        n = np.floor((hi - lo) / self.resolution).astype(np.int64) + 1
        if float(np.prod(n.astype(float))) > MAX_GRID_NODES:
            raise MeshError(f"mesh '{self.name or self.path}' is {describe_size(hi - lo - 2 * pad)}"
                            f": its distance grid at {self.resolution:g} m would need "
                            f"{float(np.prod(n.astype(float))):.3g} nodes (limit "
                            f"{MAX_GRID_NODES:,}); is it in millimetres? (scale: 0.001)")
        axes = [np.arange(lo[i], hi[i] + self.resolution, self.resolution) for i in range(3)]
        pts = np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1).reshape(-1, 3)
        # trimesh: positive inside; we store negative inside.
        sd = -trimesh.proximity.signed_distance(mesh, pts)
        self._grid = (lo, np.array([len(a) for a in axes]), sd.reshape([len(a) for a in axes]))

    def _local_sdf(self, p):
        if self._grid is None:
            self._build_grid()
        lo, n, sd = self._grid
        f = (p - lo) / self.resolution
        i0 = np.clip(np.floor(f).astype(int), 0, n - 2)
        t = np.clip(f - i0, 0.0, 1.0)
        out = np.zeros(p.shape[:-1])
        for dx in (0, 1):
            for dy in (0, 1):
                for dz in (0, 1):
                    w = ((t[..., 0] if dx else 1 - t[..., 0]) * (t[..., 1] if dy else 1 - t[..., 1])
                         * (t[..., 2] if dz else 1 - t[..., 2]))
                    out += w * sd[i0[..., 0] + dx, i0[..., 1] + dy, i0[..., 2] + dz]
        # Outside the sampled grid: distance to the grid box plus the boundary value.
        gmax = lo + (n - 1) * self.resolution
        excess = np.linalg.norm(np.maximum(np.maximum(lo - p, p - gmax), 0.0), axis=-1)
        return out + excess


_TYPES = {"box": Box, "sphere": Sphere, "cylinder": Cylinder, "capsule": Capsule, "mesh": Mesh}


def shape_from_dict(d: dict, base_dir: Path | None = None) -> Shape:
    """Build a shape from a mapping (see module docstring); raises :class:`InputError`."""
    if not isinstance(d, dict) or "type" not in d:
        raise InputError(f"shape needs a 'type' ({', '.join(_TYPES)}): got {d!r}")
    kind = str(d["type"]).lower()
    if kind not in _TYPES:
        raise InputError(f"unknown shape type '{kind}' (expected one of {', '.join(_TYPES)})")
    raw_name = d.get("name", "")
    if not isinstance(raw_name, (str, int, float)) or isinstance(raw_name, bool):
        raise InputError(f"shape name must be a string, got {raw_name!r}")
    name = str(raw_name)
    label = f"shape '{name or kind}'"
    xyz = check_finite(f"{label} xyz", d.get("xyz", [0, 0, 0]))
    rpy = check_finite(f"{label} rpy", d.get("rpy", [0, 0, 0]))
    if xyz.shape != (3,) or rpy.shape != (3,):
        raise InputError(f"{label}: xyz and rpy need 3 numbers each")
    pose = pose_from_xyz_rpy(xyz, rpy)

    def positive(key, n=1):
        if key not in d:
            raise InputError(f"{label} needs '{key}'")
        v = check_finite(f"{label} {key}", d[key])
        if v.shape != (() if n == 1 else (n,)):
            raise InputError(f"{label}: {key} needs {n} number{'s' if n > 1 else ''}")
        if np.any(v <= 0):
            raise InputError(f"{label}: {key} must be positive")
        if np.any(v > MAX_SHAPE_SIZE):
            raise InputError(f"{label}: {key} {v.max():g} m is above {MAX_SHAPE_SIZE:g} m "
                             "(sizes are metres)")
        return v

    if kind == "box":
        return Box(pose=pose, name=name, size=positive("size", 3))
    if kind == "sphere":
        return Sphere(pose=pose, name=name, radius=float(positive("radius")))
    if kind in ("cylinder", "capsule"):
        return _TYPES[kind](pose=pose, name=name, radius=float(positive("radius")),
                            length=float(positive("length")))
    raw_path = d.get("path")
    if not isinstance(raw_path, str) or not raw_path:
        raise InputError(f"{label} needs 'path' (a mesh file)")
    path = Path(raw_path)
    if base_dir is not None and not path.is_absolute():
        path = base_dir / path
    scale = check_finite(f"{label} scale", d.get("scale", 1.0))
    if scale.shape != () or not scale > 0:
        raise InputError(f"{label}: scale must be one positive number")
    return Mesh(pose=pose, name=name, path=str(path), scale=float(scale))


def shape_to_dict(s: Shape) -> dict:
    """Inverse of :func:`shape_from_dict` (plain floats, for JSON/YAML metadata)."""
    xyzrpy = pose_to_xyz_rpy(s.pose)
    d: dict = {"name": s.name, "xyz": xyzrpy[:3].tolist(), "rpy": xyzrpy[3:].tolist()}
    if isinstance(s, Box):
        d.update(type="box", size=np.asarray(s.size, float).tolist())
    elif isinstance(s, Sphere):
        d.update(type="sphere", radius=float(s.radius))
    elif isinstance(s, Capsule):
        d.update(type="capsule", radius=float(s.radius), length=float(s.length))
    elif isinstance(s, Cylinder):
        d.update(type="cylinder", radius=float(s.radius), length=float(s.length))
    elif isinstance(s, Mesh):
        d.update(type="mesh", path=s.path, scale=float(s.scale))
    return d


def load_shapes(path: str | Path) -> list[Shape]:
    """Read a YAML file holding a list of shapes (or ``{obstacles: [...]}``)."""
    from reachgrasp.fileio import read_yaml

    p = Path(path)
    data = read_yaml(p, "obstacle file")
    if isinstance(data, dict):
        data = data.get("obstacles", data.get("shapes"))
    if not isinstance(data, list):
        raise InputError(f"{p}: expected a list of shapes or a mapping with 'obstacles'")
    return [shape_from_dict(d, p.parent) for d in data]
