"""Spheres whose union contains a triangle mesh's surface (conservative mesh covering).

Every triangle of the (subdivided) mesh is assigned to one sphere that contains its three
vertices, hence the whole triangle (a ball is convex): the union of the spheres contains the
surface exactly, with no sampling gap. Centres are chosen inside the solid, each with the
radius of its distance to the surface plus a tolerance, so a sphere reaches only about that
tolerance out of the mesh; a greedy cover picks them, the tolerance is the smallest that
the sphere budget allows. Vertices in the mesh's own frame (metres).
"""

from __future__ import annotations

import numpy as np

__all__ = ["MESH_COVERING_VERSION", "mesh_covering_spheres", "cached_covering",
           "spheres_contain_triangles"]

# Bumped whenever the algorithm changes the spheres it returns (part of mesh robots' hash).
MESH_COVERING_VERSION = 5

# The greedy cover sees at most this many candidate centres and surface vertices (voxel
# thinned); containment does not depend on it, since the radii hold every triangle.
_CAND_CAP = 3000
_VERTEX_CAP = 4000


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


def _radii(V: np.ndarray, F: np.ndarray, C: np.ndarray, base: np.ndarray
           ) -> tuple[np.ndarray, np.ndarray]:
    """Assignment ``(nT,)`` and radii ``(K,)`` containing the assigned triangles: each
    triangle goes to the sphere it overshoots least (``base (K,)`` the intended radii);
    triangles already inside a larger sphere move there so that the others shrink."""
    req = _required(V, F, C)
    label = np.argmin(req - base[None, :], axis=1)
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


def _thin(P: np.ndarray, cap: int, pitch: float) -> np.ndarray:
    """Indices (sorted) of at most ``cap`` points of ``P``: one per voxel (the first in
    order), the voxel ``pitch`` (m) grown by 1.25x until few enough remain."""
    idx = np.arange(len(P))
    while len(idx) > cap:
        cell = np.floor((P - P.min(axis=0)) / pitch).astype(np.int64)
        key = (cell[:, 0] * (cell[:, 1].max() + 1) + cell[:, 1]) * (cell[:, 2].max() + 1) \
            + cell[:, 2]
        idx = np.sort(np.unique(key, return_index=True)[1])
        pitch *= 1.25
    return idx


def _greedy(excess: np.ndarray, tol: float, limit: int) -> list[int] | None:
    """Greedy set cover: ball j holds vertex v when ``excess[j, v] <= tol`` (its distance
    minus the ball's depth, m); None if more than ``limit`` balls are needed. Each step takes
    the ball holding the most uncovered vertices (the lowest index among equals)."""
    member = excess <= tol
    gain = member.sum(axis=1, dtype=np.int64)  # uncovered vertices each ball holds
    left = np.ones(member.shape[1], dtype=bool)
    chosen: list[int] = []
    while left.any():
        if len(chosen) >= limit:
            return None
        j = int(np.argmax(gain))
        if gain[j] == 0:
            return None
        chosen.append(j)
        newly = np.flatnonzero(left & member[j])
        gain -= member[:, newly].sum(axis=1, dtype=np.int64)
        left[newly] = False
    return chosen


def _smallest_tol(excess: np.ndarray, tol: float, limit: int, refine: int = 4
                  ) -> tuple[float, list[int]]:
    """The smallest tolerance (m) found whose greedy cover needs at most ``limit`` balls:
    ``tol`` grown by 1.5x until one does, then ``refine`` bisection steps (geometric) between
    the last failure and the first success; with that cover's balls."""
    lo, chosen = 0.0, _greedy(excess, tol, limit)
    while chosen is None:
        lo, tol = tol, tol * 1.5
        chosen = _greedy(excess, tol, limit)
    for _ in range(refine if lo > 0 else 0):
        mid = float(np.sqrt(lo * tol))
        c = _greedy(excess, mid, limit)
        if c is None:
            lo = mid
        else:
            tol, chosen = mid, c
    return tol, chosen


def mesh_covering_spheres(vertices: np.ndarray, faces: np.ndarray, n_spheres: int = 16,
                          max_edge: float | None = None, seed: int = 0,
                          with_boxes: bool = False) -> tuple:
    """Centres ``(K, 3)`` and radii ``(K,)`` (K <= ``n_spheres``) whose union contains every
    triangle of ``faces (M, 3)`` over ``vertices (N, 3)``; with ``with_boxes`` also
    ``(poses (K, 4, 4), half extents (K, 3))`` of a box per sphere that contains the same
    triangles (the union of the boxes contains the surface too).

    ``max_edge`` (m): triangles are first split until no edge is longer (default 1/40 of the
    mesh's largest extent). Candidate centres fill the volume (and lie on the surface); a
    candidate at distance ``d`` from the surface gets radius ``d + tol``, which reaches at
    most about ``tol`` out of the solid. The smallest ``tol`` whose greedy cover of the
    vertices needs at most ``n_spheres`` balls is searched (grown by 1.5x from 1/100 of the
    extent, then bisected); the greedy sees voxel-thinned candidates and vertices (at most
    3,000 and 4,000). Then every triangle goes to the ball that needs the least radius to
    hold its three vertices, and each radius becomes exactly what its triangles need, so the
    thinning never costs containment. Deterministic
    (``seed`` is kept for the signature's stability).
    """
    from scipy.spatial import cKDTree

    V = np.asarray(vertices, float).reshape(-1, 3)
    F = np.asarray(faces, np.int64).reshape(-1, 3)
    if len(F) == 0:
        raise ValueError("mesh has no triangles")
    ext = float(np.ptp(V[F.ravel()], axis=0).max())
    if ext <= 0:
        C0 = V[F[:1, 0]].copy()
        out0 = (C0, np.full(1, 1e-9))
        return (*out0, (np.eye(4)[None], np.full((1, 3), 1e-9))) if with_boxes else out0
    V, F = _subdivide(V, F, max_edge if max_edge is not None else ext / 40.0)
    used = np.unique(F)
    Vu = V[used]
    surf = cKDTree(Vu)
    vol = _volume_points(V, F, ext / 30.0)
    cand = np.vstack([vol, Vu[:: max(1, len(Vu) // 2000)]])
    cand = cand[_thin(cand, _CAND_CAP, ext / 50.0)]
    depth = surf.query(cand)[0]
    Vg = Vu[_thin(Vu, _VERTEX_CAP, ext / 100.0)]
    excess = np.empty((len(cand), len(Vg)), np.float32)
    for a in range(0, len(cand), 512):  # distances in blocks (bounded temporaries)
        c = cand[a:a + 512]
        excess[a:a + 512] = np.linalg.norm(c[:, None, :] - Vg[None, :, :], axis=2) - \
            depth[a:a + 512, None]
    tol, chosen = _smallest_tol(excess, ext / 100.0, n_spheres)
    C = cand[chosen]
    label, R = _radii(V, F, C, depth[chosen] + tol)
    keep = np.flatnonzero(np.bincount(label, minlength=len(C)) > 0)
    R = R[keep] * (1.0 + 1e-12) + 1e-12  # floating-point slack for the containment test
    C = np.ascontiguousarray(C[keep])
    if not with_boxes:
        return C, R
    return C, R, _cluster_boxes(V, F, np.searchsorted(keep, label))


def _cluster_boxes(V: np.ndarray, F: np.ndarray, label: np.ndarray
                   ) -> tuple[np.ndarray, np.ndarray]:
    """Oriented bounding box of each sphere's triangles: poses ``(K, 4, 4)`` and half
    extents ``(K, 3)`` (a box holding the vertices holds their triangles)."""
    import trimesh

    K = int(label.max()) + 1
    poses, halves = np.tile(np.eye(4), (K, 1, 1)), np.zeros((K, 3))
    for j in range(K):
        P = V[np.unique(F[label == j])]
        try:
            to_origin, ext = trimesh.bounds.oriented_bounds(P)
            pose = np.linalg.inv(to_origin)
        except Exception:  # degenerate point sets: an axis-aligned box
            lo, hi = P.min(axis=0), P.max(axis=0)
            pose, ext = np.eye(4), hi - lo
            pose[:3, 3] = 0.5 * (lo + hi)
        local = (P - pose[:3, 3]) @ pose[:3, :3]
        half = np.maximum(np.abs(local).max(axis=0), 0.5 * np.asarray(ext))
        poses[j], halves[j] = pose, half * (1.0 + 1e-9) + 1e-9
    return poses, halves


def cached_covering(vertices: np.ndarray, faces: np.ndarray, n_spheres: int = 16
                    ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """:func:`mesh_covering_spheres` with boxes: ``(centres, radii, box poses, box half
    extents)``, kept on disk under ``$REACHGRASP_CACHE/coverings/`` (default
    ``~/.cache/reachgrasp``), keyed by the mesh's vertices and faces, ``n_spheres`` and
    :data:`MESH_COVERING_VERSION`; written atomically. An unreadable or unwritable cache only
    costs the computation."""
    from reachgrasp.disk_cache import DiskCache, cache_key

    V = np.ascontiguousarray(vertices, dtype=np.float64)
    F = np.ascontiguousarray(faces, dtype=np.int64)
    key = cache_key(V.tobytes(), F.tobytes(), f"|{n_spheres}|{MESH_COVERING_VERSION}")
    cache = DiskCache("coverings", "covering cache")
    names = ("centres", "radii", "box_poses", "box_halves")

    def decode(z):
        if int(z["version"]) != MESH_COVERING_VERSION:
            return None
        c, r, bp, bh = (np.array(z[k]) for k in names)
        return c, r, bp, bh

    got = cache.read(key, decode)
    if got is not None:
        return got
    C, R, (BP, BH) = mesh_covering_spheres(V, F, n_spheres, with_boxes=True)
    cache.write(key, {"centres": C, "radii": R, "box_poses": BP, "box_halves": BH,
                      "version": MESH_COVERING_VERSION, "n_spheres": n_spheres})
    return C, R, BP, BH


def spheres_contain_triangles(vertices: np.ndarray, faces: np.ndarray, centres: np.ndarray,
                              radii: np.ndarray) -> bool:
    """True if every triangle lies inside one sphere (its three vertices do)."""
    V, C = np.asarray(vertices, float), np.asarray(centres, float)
    d = np.linalg.norm(V[:, None, :] - C[None, :, :], axis=2)  # (N, K)
    inside = d <= np.asarray(radii)[None, :]
    return bool(np.all(inside[np.asarray(faces, np.int64)].all(axis=1).any(axis=1)))
