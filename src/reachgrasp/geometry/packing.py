"""Shapes as arrays for the compiled kernels (:mod:`reachgrasp.geometry.kernels`).

Every shape becomes its primitive (:meth:`Shape.primitive`): the primitives themselves, and
a mesh its oriented bounding box, a container of the mesh (the one rule for meshes in robot
collision, hand legality and obstacle embedding).
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from reachgrasp.geometry.kernels import BOX, CYLINDER, SPHERE, local_sdf_batch
from reachgrasp.geometry.shapes import Shape
from reachgrasp.transforms import invert

__all__ = ["Primitive", "PackedShapes", "primitive_of", "pack_shapes", "primitive_distance",
           "primitive_bounds", "primitive_reach", "bounding_spheres"]


class Primitive(NamedTuple):
    """A shape's kernel primitive: code, ``params (3,)`` and ``pose (4, 4)`` of the primitive
    in the shape's parent frame."""

    kind: int
    params: np.ndarray
    pose: np.ndarray


class PackedShapes(NamedTuple):
    """Primitives packed for the kernels: codes ``kind (n,)``, inverse poses ``inv (n, 4, 4)``
    (parent frame to primitive frame) and ``params (n, 3)``."""

    kind: np.ndarray
    inv: np.ndarray
    params: np.ndarray


def primitive_of(shape: Shape) -> Primitive:
    """The primitive of ``shape`` posed in the shape's parent frame."""
    if not isinstance(shape, Shape):
        raise TypeError(f"unsupported shape {type(shape).__name__}")
    kind, prm, local = shape.primitive()
    pose = shape.pose if np.array_equal(local, np.eye(4)) else shape.pose @ local
    return Primitive(int(kind), np.asarray(prm, dtype=float), np.asarray(pose, dtype=float))


def pack_shapes(shapes: list[Shape]) -> PackedShapes:
    """Pack ``shapes`` (posed in one parent frame) for :func:`~.kernels.posed_sdf`."""
    prims = [primitive_of(s) for s in shapes]
    n = len(prims)
    return PackedShapes(
        np.array([p.kind for p in prims], dtype=np.int64),
        np.ascontiguousarray(np.array([invert(p.pose) for p in prims]).reshape(n, 4, 4)),
        np.ascontiguousarray(np.array([p.params for p in prims], dtype=float).reshape(n, 3)))


def primitive_reach(kind: np.ndarray, params: np.ndarray) -> np.ndarray:
    """Radius ``(n,)`` (m) of a sphere about each primitive's frame origin that contains it
    (codes ``kind (n,)`` and ``params (n, 3)`` as in :mod:`~.kernels`)."""
    out = np.empty(len(kind))
    for e, (k, p) in enumerate(zip(kind, params, strict=True)):
        if k == SPHERE:
            out[e] = p[0]
        elif k == BOX:
            out[e] = np.linalg.norm(p)
        elif k == CYLINDER:
            out[e] = np.hypot(p[0], p[1])
        else:  # capsule
            out[e] = p[0] + p[1]
    return out


def bounding_spheres(packed: PackedShapes) -> np.ndarray:
    """Spheres ``(n, 4)`` (centre in the parent frame, radius; m) that contain the packed
    primitives, radii rounded up by 1 nm: a point at distance ``D`` from a sphere's centre
    lies at least ``D - radius`` from its primitive, as :func:`~.kernels.posed_sdf`
    reports it."""
    n = len(packed.kind)
    out = np.empty((n, 4))
    # the primitives' centres: the translations of their poses (the inverses of ``inv``)
    out[:, :3] = -np.einsum("kba,kb->ka", packed.inv[:, :3, :3], packed.inv[:, :3, 3])
    out[:, 3] = primitive_reach(packed.kind, packed.params) * (1 + 1e-12) + 1e-9
    return out


def primitive_distance(shape: Shape, points: np.ndarray) -> np.ndarray:
    """Signed distance (m) of ``points (N, 3)`` (parent frame) to the shape's primitive:
    the shape itself, or a mesh's oriented bounding box."""
    kind, prm, pose = primitive_of(shape)
    P = np.asarray(points, dtype=float).reshape(-1, 3)
    Tinv = invert(pose)
    local = np.ascontiguousarray(P @ Tinv[:3, :3].T + Tinv[:3, 3])
    out = np.empty(len(local))
    local_sdf_batch(kind, prm, local, out)
    return out


def primitive_bounds(shape: Shape) -> np.ndarray:
    """Axis-aligned bounds ``[[xmin, ymin, zmin], [xmax, ymax, zmax]]`` (parent frame) of the
    shape's primitive (for a mesh, of its oriented bounding box)."""
    kind, _, local = shape.primitive()
    if np.array_equal(local, np.eye(4)):
        return shape.bounds()
    kind, prm, pose = primitive_of(shape)
    s = np.array([[i, j, k] for i in (-1, 1) for j in (-1, 1) for k in (-1, 1)], dtype=float)
    w = (s * prm) @ pose[:3, :3].T + pose[:3, 3]
    return np.stack([w.min(axis=0), w.max(axis=0)])
