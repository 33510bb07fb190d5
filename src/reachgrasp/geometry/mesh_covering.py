"""Spheres whose union contains a triangle mesh's surface (conservative mesh covering).

Every triangle of the (subdivided) mesh is assigned to one sphere that contains its three
vertices, hence the whole triangle (a ball is convex): the union of the spheres contains the
surface exactly, with no sampling gap. Centres start from k-means of points filling the
mesh's volume (so each sphere covers a chunk of the solid, not a patch of one face), then
alternate between assigning triangles and moving each centre to the approximate minimal
enclosing ball of its triangles' vertices; a last pass hands triangles to spheres that
already contain them so that the others shrink. Vertices in the mesh's own frame (metres).
"""

from __future__ import annotations

import numpy as np

__all__ = ["MESH_COVERING_VERSION", "mesh_covering_spheres", "spheres_contain_triangles"]

# Bumped whenever the algorithm changes the spheres it returns (part of mesh robots' hash).
MESH_COVERING_VERSION = 1


def _subdivide(V: np.ndarray, F: np.ndarray, max_edge: float) -> tuple[np.ndarray, np.ndarray]:
    import trimesh

    try:
        V2, F2 = trimesh.remesh.subdivide_to_size(V, F, max_edge=max_edge, max_iter=12)
    except ValueError:  # a sliver that would need more passes: keep the finest reached
        V2, F2 = V, F
    return np.asarray(V2, float), np.asarray(F2, np.int64)


def _volume_points(V: np.ndarray, F: np.ndarray, pitch: float) -> np.ndarray:
    """Points filling the mesh's volume (voxel centres, surface voxels filled); they only
    seed the centres, containment does not depend on them."""
    import trimesh

    mesh = trimesh.Trimesh(V, F, process=False)
    try:
        pts = np.asarray(mesh.voxelized(pitch).fill().points, float)
    except Exception:  # degenerate meshes (flat, a few triangles): the vertices
        pts = V
    return pts if len(pts) >= 4 else V


def _min_ball_centres(P: np.ndarray, label: np.ndarray, C: np.ndarray,
                      iters: int = 60) -> np.ndarray:
    """Badoiu-Clarkson iterations towards the minimal enclosing ball of each cluster."""
    C = C.copy()
    for j in range(len(C)):
        Q = P[label == j]
        if len(Q) == 0:
            continue
        c = Q.mean(axis=0)
        for i in range(iters):
            far = Q[np.argmax(((Q - c) ** 2).sum(axis=1))]
            c = c + (far - c) / (i + 2)
        C[j] = c
    return C


def _required(T: np.ndarray, C: np.ndarray) -> np.ndarray:
    """``(nT, K)`` radius sphere k needs to contain triangle t (its farthest vertex)."""
    d = np.linalg.norm(T[:, :, None, :] - C[None, None, :, :], axis=3)  # (nT, 3, K)
    req: np.ndarray = d.max(axis=1)
    return req


def mesh_covering_spheres(vertices: np.ndarray, faces: np.ndarray, n_spheres: int = 16,
                          max_edge: float | None = None, rounds: int = 6, seed: int = 0
                          ) -> tuple[np.ndarray, np.ndarray]:
    """Centres ``(K, 3)`` and radii ``(K,)`` (K <= ``n_spheres``) whose union contains every
    triangle of ``faces (M, 3)`` over ``vertices (N, 3)``.

    ``max_edge`` (m): triangles are first split until no edge is longer (default 1/12 of the
    mesh's largest extent), so one sphere need not reach along a long sliver. Deterministic
    for a given ``seed``.
    """
    from scipy.cluster.vq import kmeans2

    V = np.asarray(vertices, float).reshape(-1, 3)
    F = np.asarray(faces, np.int64).reshape(-1, 3)
    if len(F) == 0:
        raise ValueError("mesh has no triangles")
    ext = float(np.ptp(V[F.ravel()], axis=0).max())
    if ext <= 0:
        return V[F[:1, 0]].copy(), np.full(1, 1e-9)
    V, F = _subdivide(V, F, max_edge if max_edge is not None else ext / 12.0)
    T = V[F]  # (nT, 3, 3)
    vol = _volume_points(V, F, ext / 24.0)
    k = int(max(1, min(n_spheres, len(vol))))
    C, _ = kmeans2(vol, k, minit="++", seed=seed)
    C = np.asarray(C, float)
    label = np.zeros(len(T), np.int64)
    for _ in range(rounds):
        label = np.argmin(_required(T, C), axis=1)
        used = np.unique(label)
        C = C[used]
        label = np.searchsorted(used, label)
        # every vertex of a triangle votes for its sphere's minimal ball
        C = _min_ball_centres(T.reshape(-1, 3), np.repeat(label, 3), C)
    req = _required(T, C)
    label = np.argmin(req, axis=1)
    R = np.zeros(len(C))
    np.maximum.at(R, label, req[np.arange(len(T)), label])
    # hand triangles to a sphere that already contains them, largest spheres first
    for j in np.argsort(-R):
        mine = np.flatnonzero(label == j)
        if len(mine) == 0:
            continue
        ok = req[mine] <= R[None, :]
        ok[:, j] = False
        moved = ok.any(axis=1)
        label[mine[moved]] = np.argmax(ok[moved], axis=1)
        rest = mine[~moved]
        R[j] = req[rest, j].max() if len(rest) else 0.0
    keep = np.flatnonzero(np.bincount(label, minlength=len(C)) > 0)
    R = R[keep] * (1.0 + 1e-12) + 1e-12  # floating-point slack for the containment test
    return np.ascontiguousarray(C[keep]), R


def spheres_contain_triangles(vertices: np.ndarray, faces: np.ndarray, centres: np.ndarray,
                              radii: np.ndarray) -> bool:
    """True if every triangle lies inside one sphere (its three vertices do)."""
    T = np.asarray(vertices, float)[np.asarray(faces, np.int64)]
    req = _required(T, np.asarray(centres, float))
    return bool(np.all((req <= np.asarray(radii)[None, :]).any(axis=1)))
