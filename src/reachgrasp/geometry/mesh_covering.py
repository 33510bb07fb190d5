"""Spheres whose union contains a triangle mesh's surface (conservative mesh covering).

Every triangle of the (subdivided) mesh is assigned to one sphere that contains its three
vertices, hence the whole triangle (a ball is convex): the union of the spheres contains the
surface exactly, with no sampling gap. Centres start from k-means of points filling the
mesh's volume (so each sphere covers a chunk of the solid, not a patch of one face), then
alternate between assigning triangles and moving each centre to the approximate minimal
enclosing ball of its triangles' vertices; the sphere that sticks out farthest is split
until the budget is spent, and a last pass hands triangles to spheres that already contain
them so that the others shrink. Vertices in the mesh's own frame (metres).
"""

from __future__ import annotations

import numpy as np

__all__ = ["MESH_COVERING_VERSION", "mesh_covering_spheres", "cached_covering",
           "spheres_contain_triangles"]

# Bumped whenever the algorithm changes the spheres it returns (part of mesh robots' hash).
MESH_COVERING_VERSION = 2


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


def _min_ball_centres(V: np.ndarray, F: np.ndarray, label: np.ndarray, C: np.ndarray,
                      iters: int = 40) -> np.ndarray:
    """Badoiu-Clarkson iterations towards the minimal enclosing ball of the vertices of each
    sphere's triangles (``label (nT,)``)."""
    C = C.copy()
    for j in range(len(C)):
        Q = V[np.unique(F[label == j])]
        if len(Q) == 0:
            continue
        c = Q.mean(axis=0)
        for i in range(iters):
            d = Q - c
            far = Q[np.argmax(np.einsum("ij,ij->i", d, d))]
            c = c + (far - c) / (i + 2)
        C[j] = c
    return C


def _required(V: np.ndarray, F: np.ndarray, C: np.ndarray) -> np.ndarray:
    """``(nT, K)`` radius sphere k needs to contain triangle t (its farthest vertex)."""
    d2 = ((V * V).sum(axis=1)[:, None] - 2.0 * V @ C.T + (C * C).sum(axis=1)[None, :])
    D = np.sqrt(np.maximum(d2, 0.0))
    # exact distances where it matters: recompute the winners without cancellation
    req: np.ndarray = D[F].max(axis=1)
    return req


def _exact_required(V: np.ndarray, F: np.ndarray, C: np.ndarray, label: np.ndarray
                    ) -> np.ndarray:
    """``(nT,)`` radius the assigned sphere needs per triangle, computed directly."""
    return np.linalg.norm(V[F] - C[label][:, None, :], axis=2).max(axis=1)


def _lloyd(V: np.ndarray, F: np.ndarray, C: np.ndarray, rounds: int) -> np.ndarray:
    """Alternate triangle assignment (least radius needed) and minimal-ball centres."""
    for _ in range(rounds):
        label = np.argmin(_required(V, F, C), axis=1)
        C = C[np.unique(label)]
        label = np.argmin(_required(V, F, C), axis=1)
        C = _min_ball_centres(V, F, label, C)
    return C


def _radii(V: np.ndarray, F: np.ndarray, C: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Assignment ``(nT,)`` and radii ``(K,)`` containing the assigned triangles; triangles
    already inside a larger sphere move there so that the others shrink."""
    req = _required(V, F, C)
    label = np.argmin(req, axis=1)
    R = np.zeros(len(C))
    np.maximum.at(R, label, req[np.arange(len(F)), label])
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
    # the radii from direct distances (the Gram form above can round low)
    R = np.zeros(len(C))
    np.maximum.at(R, label, _exact_required(V, F, C, label))
    return label, R


def _fibonacci(n: int) -> np.ndarray:
    i = np.arange(n) + 0.5
    z = 1 - 2 * i / n
    a = np.pi * (1 + 5 ** 0.5) * i
    rho = np.sqrt(1 - z * z)
    return np.stack([rho * np.cos(a), rho * np.sin(a), z], axis=1)


def _bulge(C: np.ndarray, R: np.ndarray, surf, V: np.ndarray, normals: np.ndarray,
           n_dirs: int = 96) -> np.ndarray:
    """``(K,)`` how far (m) each sphere's exposed boundary (outside every other sphere)
    reaches out of the mesh: distance of boundary points to the nearest surface vertex,
    counted where they lie on the outer side of that vertex's normal."""
    B = C[:, None, :] + R[:, None, None] * _fibonacci(n_dirs)[None]  # (K, n, 3)
    P = B.reshape(-1, 3)
    d_other = np.linalg.norm(P[:, None, :] - C[None], axis=2) - R[None]  # (K n, K)
    own = np.repeat(np.arange(len(C)), n_dirs)
    d_other[np.arange(len(P)), own] = np.inf
    exposed = d_other.min(axis=1) > 0
    dist, idx = surf.query(P)
    outward = np.einsum("ij,ij->i", P - V[idx], normals[idx]) > 0
    out = np.where(exposed & outward, dist, 0.0).reshape(len(C), n_dirs)
    bulge: np.ndarray = out.max(axis=1)
    return bulge


def mesh_covering_spheres(vertices: np.ndarray, faces: np.ndarray, n_spheres: int = 16,
                          max_edge: float | None = None, rounds: int = 4, seed: int = 0
                          ) -> tuple[np.ndarray, np.ndarray]:
    """Centres ``(K, 3)`` and radii ``(K,)`` (K <= ``n_spheres``) whose union contains every
    triangle of ``faces (M, 3)`` over ``vertices (N, 3)``.

    ``max_edge`` (m): triangles are first split until no edge is longer (default 1/30 of the
    mesh's largest extent), so one sphere need not reach along a long sliver. Starting from
    a quarter of the spheres, the sphere whose exposed boundary reaches farthest out of the
    mesh is split in two until ``n_spheres``.
    Deterministic for a given ``seed``.
    """
    import trimesh
    from scipy.cluster.vq import kmeans2
    from scipy.spatial import cKDTree

    V = np.asarray(vertices, float).reshape(-1, 3)
    F = np.asarray(faces, np.int64).reshape(-1, 3)
    if len(F) == 0:
        raise ValueError("mesh has no triangles")
    ext = float(np.ptp(V[F.ravel()], axis=0).max())
    if ext <= 0:
        return V[F[:1, 0]].copy(), np.full(1, 1e-9)
    V, F = _subdivide(V, F, max_edge if max_edge is not None else ext / 30.0)
    surf = cKDTree(V)
    vol = _volume_points(V, F, ext / 24.0)
    k0 = int(max(1, min(max(1, n_spheres // 4), len(vol))))
    C, _ = kmeans2(vol, k0, minit="++", seed=seed)
    C = _lloyd(V, F, np.asarray(C, float), rounds)
    normals = np.asarray(trimesh.Trimesh(V, F, process=False).vertex_normals, float)
    while len(C) < n_spheres:
        label, R = _radii(V, F, C)
        j = int(np.argmax(_bulge(C, R, surf, V, normals)))
        near = cKDTree(C).query(vol)[1]
        cell = vol[near == j]
        if len(cell) < 2:
            cell = V[np.unique(F[label == j])]
        if len(cell) < 2:
            break
        two, _ = kmeans2(cell, 2, minit="++", seed=seed + len(C))
        C = _lloyd(V, F, np.vstack([np.delete(C, j, axis=0), two]), 1)
    C = _lloyd(V, F, C, 1)
    label, R = _radii(V, F, C)
    keep = np.flatnonzero(np.bincount(label, minlength=len(C)) > 0)
    R = R[keep] * (1.0 + 1e-12) + 1e-12  # floating-point slack for the containment test
    return np.ascontiguousarray(C[keep]), R


def cached_covering(vertices: np.ndarray, faces: np.ndarray, n_spheres: int = 16
                    ) -> tuple[np.ndarray, np.ndarray]:
    """:func:`mesh_covering_spheres`, kept on disk under
    ``$REACHGRASP_CACHE/coverings/`` (default ``~/.cache/reachgrasp``), keyed by the mesh's
    vertices and faces, ``n_spheres`` and :data:`MESH_COVERING_VERSION`; written atomically.
    An unreadable or unwritable cache only costs the computation."""
    import hashlib
    import os
    import tempfile
    from pathlib import Path

    V = np.ascontiguousarray(vertices, dtype=np.float64)
    F = np.ascontiguousarray(faces, dtype=np.int64)
    h = hashlib.sha256(V.tobytes() + F.tobytes() + f"|{n_spheres}|{MESH_COVERING_VERSION}".encode())
    d = Path(os.environ.get("REACHGRASP_CACHE", Path.home() / ".cache" / "reachgrasp"))
    path = d / "coverings" / f"{h.hexdigest()[:32]}.npz"
    try:
        with np.load(path) as z:
            if int(z["version"]) == MESH_COVERING_VERSION:
                return np.array(z["centres"]), np.array(z["radii"])
    except (OSError, KeyError, ValueError):
        pass
    C, R = mesh_covering_spheres(V, F, n_spheres)
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(dir=path.parent, suffix=".tmp")
        with os.fdopen(fd, "wb") as f:
            np.savez(f, centres=C, radii=R, version=MESH_COVERING_VERSION,
                     n_spheres=n_spheres)
        os.replace(tmp, path)
    except OSError:
        pass
    return C, R


def spheres_contain_triangles(vertices: np.ndarray, faces: np.ndarray, centres: np.ndarray,
                              radii: np.ndarray) -> bool:
    """True if every triangle lies inside one sphere (its three vertices do)."""
    V, C = np.asarray(vertices, float), np.asarray(centres, float)
    d = np.linalg.norm(V[:, None, :] - C[None, :, :], axis=2)  # (N, K)
    inside = d <= np.asarray(radii)[None, :]
    return bool(np.all(inside[np.asarray(faces, np.int64)].all(axis=1).any(axis=1)))
