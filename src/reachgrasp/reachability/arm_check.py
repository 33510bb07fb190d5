"""Do stored arm configurations hit a scene's obstacles? (the test behind the arm rule)

The checked spheres are the covering spheres (collision margin included) of every robot link
that moves (not on the base frame) and is not carried by the last chain frame: the hand's
links, whose contact with the scene is the planner's legality test. A configuration *hits* an
obstacle when one of those spheres comes closer than its radius to the obstacle's primitive
(:mod:`reachgrasp.geometry.packing`): the pairs the scene's collision checker tests between
the arm and that fixture. Positions in the robot base frame, metres.

Speed: spheres are grouped by link, and each link has a bounding sphere (centre in its chain
frame, radius covering its spheres). Signed distances are 1-Lipschitz, so a link whose
bounding sphere keeps ``radius + slack`` away from an obstacle cannot hit it; only the other
(link, obstacle) pairs are tested sphere by sphere. The decision is therefore the exact
sphere test. :meth:`ArmChecker.link_centres` precomputes the bounding-sphere centres of many
configurations (float32) for :meth:`ArmChecker.candidates`, a cull that never drops a hit
(the ``slack`` of 10 um covers float32 rounding); the hits are then confirmed with
:meth:`ArmChecker.hits` in float64.
"""

from __future__ import annotations

import contextlib
from collections.abc import Iterator
from typing import NamedTuple

import numba as nb
import numpy as np

from reachgrasp.geometry.kernels import posed_sdf
from reachgrasp.geometry.packing import primitive_bounds, primitive_of
from reachgrasp.geometry.shapes import Shape
from reachgrasp.robots.collision import CollisionModel
from reachgrasp.robots.kinematics import ChainArrays, chain_arrays, chain_frames
from reachgrasp.transforms import invert

__all__ = ["ArmSpheres", "ObstacleArrays", "CentreGrid", "ArmChecker", "obstacle_arrays",
           "threads_for"]

_SLACK = 1e-5  # m: float32 centres are within ~2e-7 m of the float64 ones


@contextlib.contextmanager
def threads_for(n_items: int, per_thread: int = 4096) -> Iterator[None]:
    """Run the numba kernels inside on one thread when there are fewer than ``per_thread``
    items: starting a parallel region costs more than such small work, much more on a
    loaded machine. (numba's thread count is per calling thread.)"""
    prev = nb.get_num_threads()
    want = 1 if n_items < per_thread else prev
    if want != prev:
        nb.set_num_threads(want)
    try:
        yield
    finally:
        if want != prev:
            nb.set_num_threads(prev)


class ArmSpheres(NamedTuple):
    """The checked spheres for the kernels, sorted by link: chain frame ``frame (S,)``,
    ``centre (S, 3)`` in that frame, ``radius (S,)`` (m, margin included); link ``l`` owns
    spheres ``start[l]:start[l + 1]``, lies on chain frame ``link_frame[l]`` and has the
    bounding sphere ``link_centre[l]`` (in that frame), ``link_radius[l]``."""

    frame: np.ndarray
    centre: np.ndarray
    radius: np.ndarray
    start: np.ndarray
    link_frame: np.ndarray
    link_centre: np.ndarray
    link_radius: np.ndarray


class ObstacleArrays(NamedTuple):
    """Obstacles for the kernels: primitive codes ``kind (M,)``, ``params (M, 3)``, inverse
    poses ``inv (M, 4, 4)`` (base frame to primitive frame) and axis-aligned bounds
    ``lo``, ``hi (M, 3)`` (base frame, m)."""

    kind: np.ndarray
    params: np.ndarray
    inv: np.ndarray
    lo: np.ndarray
    hi: np.ndarray


def obstacle_arrays(shapes: list[Shape]) -> ObstacleArrays:
    """Pack obstacle shapes (robot base frame) for the kernels."""
    prims = [primitive_of(s) for s in shapes]
    n = len(prims)
    bounds = np.array([primitive_bounds(s) for s in shapes], dtype=float).reshape(n, 2, 3)
    return ObstacleArrays(
        np.array([p.kind for p in prims], dtype=np.int64),
        np.array([p.params for p in prims], dtype=float).reshape(n, 3),
        np.ascontiguousarray(np.array([invert(p.pose) for p in prims]).reshape(n, 4, 4)),
        np.ascontiguousarray(bounds[:, 0]), np.ascontiguousarray(bounds[:, 1]))


@nb.njit(cache=True, inline="always")
def _box_gap(x, y, z, lo, hi):
    """Euclidean distance (m) from a point to the box ``[lo, hi]`` (0 inside)."""
    ex = max(lo[0] - x, x - hi[0], 0.0)
    ey = max(lo[1] - y, y - hi[1], 0.0)
    ez = max(lo[2] - z, z - hi[2], 0.0)
    return np.sqrt(ex * ex + ey * ey + ez * ez)


@nb.njit(cache=True, inline="always")
def _link_may_hit(x, y, z, r, obs, m):
    """The bounding sphere ``(x, y, z), r`` may reach obstacle ``m`` (with the slack)."""
    r = r + _SLACK
    if _box_gap(x, y, z, obs.lo[m], obs.hi[m]) >= r:
        return False
    return posed_sdf(obs.kind[m], obs.inv[m], obs.params[m], x, y, z) < r


@nb.njit(cache=True)
def _config_hits(q, chain, arm, obs, frames, pre):
    """True if configuration ``q`` hits any obstacle of ``obs`` (exact sphere test)."""
    chain_frames(q, chain, frames, pre)
    L = arm.link_frame.shape[0]
    M = obs.kind.shape[0]
    for li in range(L):
        F = frames[arm.link_frame[li]]
        c = arm.link_centre[li]
        x = F[0, 0] * c[0] + F[0, 1] * c[1] + F[0, 2] * c[2] + F[0, 3]
        y = F[1, 0] * c[0] + F[1, 1] * c[1] + F[1, 2] * c[2] + F[1, 3]
        z = F[2, 0] * c[0] + F[2, 1] * c[1] + F[2, 2] * c[2] + F[2, 3]
        for m in range(M):
            if not _link_may_hit(x, y, z, arm.link_radius[li], obs, m):
                continue
            for i in range(arm.start[li], arm.start[li + 1]):
                s = arm.centre[i]
                sx = F[0, 0] * s[0] + F[0, 1] * s[1] + F[0, 2] * s[2] + F[0, 3]
                sy = F[1, 0] * s[0] + F[1, 1] * s[1] + F[1, 2] * s[2] + F[1, 3]
                sz = F[2, 0] * s[0] + F[2, 1] * s[1] + F[2, 2] * s[2] + F[2, 3]
                if posed_sdf(obs.kind[m], obs.inv[m], obs.params[m], sx, sy, sz) \
                        < arm.radius[i]:
                    return True
    return False


@nb.njit(cache=True, parallel=True)
def _hits(Q, chain, arm, obs, out):
    J = chain.origins.shape[0]
    n = Q.shape[0]
    nchunks = min(n, 256)
    for c in nb.prange(nchunks):
        frames = np.empty((J + 1, 4, 4))
        pre = np.empty((J, 4, 4))
        for k in range(c * n // nchunks, (c + 1) * n // nchunks):
            out[k] = _config_hits(Q[k], chain, arm, obs, frames, pre)


@nb.njit(cache=True, inline="always")
def _stored_hits(r, k, Q0, QA, chain, arm, obs, q, frames, pre):
    """Configuration ``k`` of row ``r`` (``Q0[r]`` for 0, ``QA[r, k - 1]`` after, float32)
    hits an obstacle (exact test, in float64 as :func:`_hits`)."""
    src = Q0[r] if k == 0 else QA[r, k - 1]
    for j in range(q.shape[0]):
        q[j] = np.float64(src[j])
    return _config_hits(q, chain, arm, obs, frames, pre)


@nb.njit(cache=True, parallel=True)
def _first_free(rows, start, cand0, Q0, QA, ok, chain, arm, obs, out):
    """``out[i]``: the first configuration ``k >= start[i]`` of row ``rows[i]`` that exists
    (``ok[r, k - 1]`` for an alternative) and hits nothing, -1 when none does; ``cand0[i]``
    False: configuration 0 surely hits nothing (a cull)."""
    J = chain.origins.shape[0]
    K = 1 + QA.shape[1]
    n = rows.shape[0]
    nchunks = min(n, 256)
    for c in nb.prange(nchunks):
        frames = np.empty((J + 1, 4, 4))
        pre = np.empty((J, 4, 4))
        q = np.empty(Q0.shape[1])
        for i in range(c * n // nchunks, (c + 1) * n // nchunks):
            r = rows[i]
            res = -1
            for k in range(start[i], K):
                if k == 0:
                    if not cand0[i] or not _stored_hits(r, 0, Q0, QA, chain, arm, obs, q,
                                                        frames, pre):
                        res = 0
                        break
                elif ok[r, k - 1] and not _stored_hits(r, k, Q0, QA, chain, arm, obs, q,
                                                       frames, pre):
                    res = k
                    break
            out[i] = res


@nb.njit(cache=True, parallel=True)
def _link_centres(Q, chain, arm, out):
    J = chain.origins.shape[0]
    L = arm.link_frame.shape[0]
    n = Q.shape[0]
    nchunks = min(n, 256)
    for c in nb.prange(nchunks):
        frames = np.empty((J + 1, 4, 4))
        pre = np.empty((J, 4, 4))
        for k in range(c * n // nchunks, (c + 1) * n // nchunks):
            chain_frames(Q[k], chain, frames, pre)
            for li in range(L):
                F = frames[arm.link_frame[li]]
                p = arm.link_centre[li]
                for a in range(3):
                    out[k, li, a] = F[a, 0] * p[0] + F[a, 1] * p[1] + F[a, 2] * p[2] + F[a, 3]


@nb.njit(cache=True, parallel=True)
def _candidates(centres, rows, arm, obs, out):
    n = rows.shape[0]
    L = arm.link_frame.shape[0]
    M = obs.kind.shape[0]
    for k in nb.prange(n):
        r = rows[k]
        hit = False
        for li in range(L):
            x = np.float64(centres[r, li, 0])
            y = np.float64(centres[r, li, 1])
            z = np.float64(centres[r, li, 2])
            for m in range(M):  # a second slack for the float32 centres
                if _link_may_hit(x, y, z, arm.link_radius[li] + _SLACK, obs, m):
                    hit = True
                    break
            if hit:
                break
        out[k] = hit


class CentreGrid(NamedTuple):
    """Precomputed bounding-sphere centres bucketed per link in one voxel grid (origin
    ``lo (3,)``, ``cell`` m, ``dims (3,)``): link ``l``'s rows sorted by voxel are
    ``order[l]``, those of voxel ``v`` are ``order[l, start[l, v]:start[l, v + 1]]``."""

    lo: np.ndarray
    cell: float
    dims: np.ndarray
    order: np.ndarray
    start: np.ndarray


@nb.njit(cache=True)
def _bucket(centres, lo, cell, dims, order, start):
    """Counting sort of every (row, link) centre by voxel (see :class:`CentreGrid`)."""
    R, L = centres.shape[0], centres.shape[1]
    V = dims[0] * dims[1] * dims[2]
    key = np.empty(R, dtype=np.int64)
    for li in range(L):
        for v in range(V + 1):
            start[li, v] = 0
        for r in range(R):
            k = 0
            for a in range(3):
                i = int((centres[r, li, a] - lo[a]) / cell)
                i = min(max(i, 0), dims[a] - 1)
                k = k * dims[a] + i
            key[r] = k
            start[li, k + 1] += 1
        for v in range(V):
            start[li, v + 1] += start[li, v]
        fill = start[li, :V].copy()
        for r in range(R):
            order[li, fill[key[r]]] = r
            fill[key[r]] += 1


@nb.njit(cache=True, parallel=True)
def _grid_candidates(centres, grid_lo, cell, dims, order, start, arm, obs, out):
    """``out[r]`` |= some link centre of row ``r`` within reach of an obstacle (a cull that
    only visits the voxels near each obstacle; the same test as :func:`_candidates`). The
    (link, obstacle) pairs run in parallel; they only ever set entries of ``out`` to True."""
    L = arm.link_frame.shape[0]
    M = obs.kind.shape[0]
    for p in nb.prange(L * M):
        li, m = p // M, p % M
        i0 = np.empty(3, dtype=np.int64)
        i1 = np.empty(3, dtype=np.int64)
        rad = arm.link_radius[li] + _SLACK
        for a in range(3):  # voxels the grown obstacle box touches (one cell of play)
            i0[a] = min(max(int(np.floor((obs.lo[m, a] - rad - 2 * _SLACK - grid_lo[a])
                                         / cell)) - 1, 0), dims[a] - 1)
            i1[a] = min(max(int(np.floor((obs.hi[m, a] + rad + 2 * _SLACK - grid_lo[a])
                                         / cell)) + 1, 0), dims[a] - 1)
        for ix in range(i0[0], i1[0] + 1):
            for iy in range(i0[1], i1[1] + 1):
                for iz in range(i0[2], i1[2] + 1):
                    v = (ix * dims[1] + iy) * dims[2] + iz
                    for e in range(start[li, v], start[li, v + 1]):
                        r = order[li, e]
                        if out[r]:
                            continue
                        if _link_may_hit(np.float64(centres[r, li, 0]),
                                         np.float64(centres[r, li, 1]),
                                         np.float64(centres[r, li, 2]), rad, obs, m):
                            out[r] = True


class ArmChecker:
    """The arm-versus-obstacle test of a robot (see module docstring).

    ``collision`` is the robot's own collision model (its spheres and margin are used; its
    fixtures are not checked here).
    """

    def __init__(self, collision: CollisionModel) -> None:
        model = collision.model
        self.model = model
        self.chain: ChainArrays = chain_arrays(model)
        last = model.n_frames - 1
        by_link: dict[str, list[int]] = {}
        for i, (f, owner) in enumerate(zip(collision.s_frame, collision.s_owner, strict=True)):
            if 0 < int(f) < last:
                by_link.setdefault(owner, []).append(i)
        frame, centre, radius, start = [], [], [], [0]
        lf, lc, lr = [], [], []
        for idx in by_link.values():
            c = collision.s_centre[idx]
            r = collision.s_radius[idx]
            mid = 0.5 * (c.min(axis=0) + c.max(axis=0))
            frame += [int(collision.s_frame[idx[0]])] * len(idx)
            centre.append(c)
            radius.append(r)
            start.append(start[-1] + len(idx))
            lf.append(int(collision.s_frame[idx[0]]))
            lc.append(mid)
            lr.append(float(np.max(np.linalg.norm(c - mid, axis=1) + r)))
        self.arm = ArmSpheres(
            np.array(frame, dtype=np.int64),
            np.ascontiguousarray(np.concatenate(centre) if centre else np.zeros((0, 3))),
            np.concatenate(radius) if radius else np.zeros(0),
            np.array(start, dtype=np.int64), np.array(lf, dtype=np.int64),
            np.ascontiguousarray(np.array(lc, dtype=float).reshape(-1, 3)),
            np.array(lr, dtype=float))

    @property
    def n_links(self) -> int:
        return int(self.arm.link_frame.shape[0])

    def hits(self, Q: np.ndarray, obstacles: ObstacleArrays) -> np.ndarray:
        """Boolean ``(N,)``: configuration ``Q[k]`` (``(N, dof)``, finite) hits an obstacle."""
        Q = np.ascontiguousarray(Q, dtype=np.float64).reshape(-1, self.model.dof)
        out = np.zeros(len(Q), dtype=np.bool_)
        if len(Q) and len(obstacles.kind) and self.n_links:
            with threads_for(len(Q), 1024):
                _hits(Q, self.chain, self.arm, obstacles, out)
        return out

    def first_free(self, rows: np.ndarray, start: np.ndarray, cand0: np.ndarray,
                   Q0: np.ndarray, QA: np.ndarray, ok: np.ndarray,
                   obstacles: ObstacleArrays) -> np.ndarray:
        """For each of ``rows``, the first of its stored configurations (float32 ``Q0 (R,
        dof)``, then ``QA (R, A, dof)`` where ``ok (R, A)``) from ``start`` that hits nothing
        (-1: none), in one compiled pass; ``cand0``: configuration 0 may hit (a cull)."""
        rows = np.ascontiguousarray(rows, dtype=np.int64)
        start = np.ascontiguousarray(start, dtype=np.int64)
        out = np.full(len(rows), -1, dtype=np.int64)
        if not len(rows):
            return out
        if not (len(obstacles.kind) and self.n_links):  # nothing hits: the first that exists
            exists = np.c_[np.ones((len(rows), 1), bool), ok[rows]]
            ex = exists & (np.arange(exists.shape[1])[None, :] >= start[:, None])
            return np.where(ex.any(axis=1), ex.argmax(axis=1), -1)
        with threads_for(len(rows), 1024):
            _first_free(rows, start, np.ascontiguousarray(cand0, dtype=np.bool_), Q0, QA, ok,
                        self.chain, self.arm, obstacles, out)
        return out

    def link_centres(self, Q: np.ndarray) -> np.ndarray:
        """Bounding-sphere centres ``(N, n_links, 3)`` float32 (base frame) of ``Q (N, dof)``."""
        Q = np.ascontiguousarray(Q, dtype=np.float64).reshape(-1, self.model.dof)
        out = np.empty((len(Q), self.n_links, 3), dtype=np.float64)
        if len(Q) and self.n_links:
            with threads_for(len(Q), 2048):
                _link_centres(Q, self.chain, self.arm, out)
        return out.astype(np.float32)

    def centre_grid(self, centres: np.ndarray, cell: float = 0.1) -> CentreGrid:
        """Bucket precomputed :meth:`link_centres` ``(R, n_links, 3)`` for
        :meth:`grid_candidates`."""
        R = centres.shape[0]
        flat = centres.reshape(-1, 3) if R else np.zeros((1, 3), np.float32)
        # column by column: numpy's reduction of an (N, 3) array over axis 0 is far slower
        lo32 = np.array([flat[:, a].min() for a in range(3)], dtype=np.float32)
        hi = np.array([flat[:, a].max() for a in range(3)], dtype=np.float32)
        lo = lo32.astype(np.float64) - cell
        dims = np.maximum(np.ceil((hi - lo) / cell).astype(np.int64) + 2, 1)
        V = int(np.prod(dims))
        order = np.empty((self.n_links, R), dtype=np.int64)
        start = np.empty((self.n_links, V + 1), dtype=np.int64)
        if R and self.n_links:
            _bucket(centres, lo, float(cell), dims, order, start)
        return CentreGrid(lo, float(cell), dims, order, start)

    def grid_candidates(self, centres: np.ndarray, grid: CentreGrid,
                        obstacles: ObstacleArrays) -> np.ndarray:
        """Boolean ``(R,)`` over every row of ``centres``: as :meth:`candidates` for all
        rows, visiting only the rows bucketed near the obstacles."""
        out = np.zeros(centres.shape[0], dtype=np.bool_)
        if len(out) and len(obstacles.kind) and self.n_links:
            _grid_candidates(centres, grid.lo, grid.cell, grid.dims, grid.order, grid.start,
                             self.arm, obstacles, out)
        return out

    def candidates(self, centres: np.ndarray, rows: np.ndarray,
                   obstacles: ObstacleArrays) -> np.ndarray:
        """Boolean ``(len(rows),)``: configuration ``rows[k]`` (its precomputed
        :meth:`link_centres` row) may hit an obstacle; False means it surely does not."""
        rows = np.ascontiguousarray(rows, dtype=np.int64)
        out = np.zeros(len(rows), dtype=np.bool_)
        if len(rows) and len(obstacles.kind) and self.n_links:
            with threads_for(len(rows) * len(obstacles.kind), 32768):
                _candidates(centres, rows, self.arm, obstacles, out)
        return out
