"""Triangle meshes of primitive shapes, and of a hand batched over many grasps.

Every mesh is a pair ``(vertices (V, 3) float64, faces (F, 3) int64)``; vertices are in the
shape's parent frame (``shape.pose`` applied), metres.
"""

from __future__ import annotations

import numpy as np

from reachgrasp.geometry.shapes import Box, Capsule, Cylinder, Mesh, Shape, Sphere

__all__ = ["shape_mesh", "merge_meshes", "transform_points", "HandMesh"]

#: Facets around a cylinder, capsule or the object's primitive meshes.
SECTIONS = 24


def transform_points(T: np.ndarray, points: np.ndarray) -> np.ndarray:
    """``T (..., 4, 4)`` applied to ``points (V, 3)``: ``(..., V, 3)``."""
    T = np.asarray(T, float)
    return points @ np.swapaxes(T[..., :3, :3], -1, -2) + T[..., None, :3, 3]


def shape_mesh(shape: Shape, sections: int = SECTIONS) -> tuple[np.ndarray, np.ndarray]:
    """Triangles of a primitive (or mesh) shape in its parent frame."""
    import trimesh

    if isinstance(shape, Box):
        m = trimesh.creation.box(extents=np.asarray(shape.size, float))
    elif isinstance(shape, Sphere):
        m = trimesh.creation.icosphere(subdivisions=2, radius=float(shape.radius))
    elif isinstance(shape, Capsule):
        m = trimesh.creation.capsule(height=float(shape.length), radius=float(shape.radius),
                                     count=[sections, sections // 2])
    elif isinstance(shape, Cylinder):
        m = trimesh.creation.cylinder(radius=float(shape.radius), height=float(shape.length),
                                      sections=sections)
    elif isinstance(shape, Mesh):
        m = shape.mesh
    else:  # pragma: no cover - every Shape subclass is handled above
        raise TypeError(f"no mesh for {type(shape).__name__}")
    v = transform_points(shape.pose, np.asarray(m.vertices, float))
    return v, np.asarray(m.faces, np.int64)


def merge_meshes(parts: list[tuple[np.ndarray, np.ndarray]]) -> tuple[np.ndarray, np.ndarray]:
    """One mesh from several (face indices shifted)."""
    if not parts:
        return np.zeros((0, 3)), np.zeros((0, 3), np.int64)
    offs = np.cumsum([0] + [len(v) for v, _ in parts[:-1]])
    return (np.concatenate([v for v, _ in parts]),
            np.concatenate([f + o for (_, f), o in zip(parts, offs, strict=True)]))


class HandMesh:
    """A hand's link shapes as one mesh per grasp, posed in the hand root frame.

    ``posed(link_frames)`` maps link frames ``(N, n_links, 4, 4)`` (root frame) to vertices
    ``(N, V, 3)``; all grasps share ``faces (F, 3)``.
    """

    def __init__(self, hand):
        self.hand = hand
        per_link = [merge_meshes([shape_mesh(s) for s in lk.shapes]) for lk in hand.links]
        self.link_of_vertex = np.concatenate(
            [np.full(len(v), i) for i, (v, _) in enumerate(per_link)]).astype(np.int64)
        self.local, self.faces = merge_meshes(per_link)  # vertices in their link frames

    def posed(self, link_frames: np.ndarray) -> np.ndarray:
        F = np.asarray(link_frames, float)[:, self.link_of_vertex]  # (N, V, 4, 4)
        return np.einsum("nvij,vj->nvi", F[..., :3, :3], self.local) + F[..., :3, 3]

    def grasp_vertices(self, joints: np.ndarray) -> np.ndarray:
        """Vertices ``(N, V, 3)`` in the hand root frame for joint values ``(N, n_joints)``."""
        J = np.atleast_2d(np.asarray(joints, float))
        frames = self.hand.link_poses(np.eye(4), J)
        return self.posed(frames)
