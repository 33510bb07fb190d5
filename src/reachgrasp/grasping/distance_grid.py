"""The object's distance grid: a 3-D signed distance with gradients, trilinear queries (numba).

Not to be confused with the 6-D reachability SDF of :mod:`reachgrasp.reachability.sdf`.
A grid samples a signed distance field (metres, negative inside) on a regular lattice
``lo + h * (i, j, k)``; ``grad`` holds the unit outward gradient at each node. Queries outside
the lattice extend the field from the nearest boundary node (distance to the implied surface
point), so far-away points still get a sensible distance and direction.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property
from typing import NamedTuple

import numba as nb
import numpy as np

__all__ = ["DistanceGrid", "GridArrays", "grid_from_function", "lattice", "unit_gradient",
           "grid_distance", "grid_distance_gradient", "grid_query", "grid_lower_bound",
           "BLOCK"]

#: lattice cells per block edge of :attr:`DistanceGrid.block_min`
BLOCK = 2


class GridArrays(NamedTuple):
    """A distance grid for the kernels: lattice origin ``lo (3,)`` (m), ``pitch`` (m),
    ``values (nx, ny, nz)`` (m) and unit outward gradients ``grad (nx, ny, nz, 3)``."""

    lo: np.ndarray
    pitch: float
    values: np.ndarray
    grad: np.ndarray


@dataclass
class DistanceGrid:
    """Regular signed-distance lattice: ``values (nx, ny, nz)`` and ``grad (nx, ny, nz, 3)``."""

    lo: np.ndarray
    pitch: float
    values: np.ndarray
    grad: np.ndarray

    @property
    def arrays(self) -> GridArrays:
        """The grid as a :class:`GridArrays` bundle for the kernels."""
        return GridArrays(self.lo, float(self.pitch), self.values, self.grad)

    @property
    def shape(self) -> np.ndarray:
        return np.array(self.values.shape, dtype=np.int64)

    @cached_property
    def slope_bound(self) -> float:
        """A bound on how fast the interpolated distance changes inside the lattice (m per
        m): ``sqrt(3)`` times the largest difference of neighbouring nodes over the pitch
        (1 for an exact distance field), so ``|d(p) - d(c)| <= slope_bound * |p - c|``."""
        v = self.values
        step = max((float(np.abs(np.diff(v, axis=a)).max()) if v.shape[a] > 1 else 0.0)
                   for a in range(3))
        return float(np.sqrt(3.0) * step / self.pitch)

    @cached_property
    def block_min(self) -> np.ndarray:
        """Per block of :data:`BLOCK` ``^3`` lattice cells (block ``I`` holds cells
        ``BLOCK * I`` to ``BLOCK * I + BLOCK - 1`` along each axis): the smallest value of
        the block's nodes (m). A trilinear value in one of those cells is a convex
        combination of its nodes, so :func:`grid_distance` anywhere in the block, or
        clamped into it from outside the lattice, is at least this (less rounding)."""
        m = self.values
        for a in range(3):
            n = m.shape[a]
            cells = max(n - 1, 1)
            first = BLOCK * np.arange(-(-cells // BLOCK))
            idx = np.minimum(first[:, None] + np.arange(BLOCK + 1)[None, :], n - 1)
            m = np.take(m, idx, axis=a).min(axis=a + 1)
        return np.ascontiguousarray(m, dtype=np.float64)

    @property
    def hi(self) -> np.ndarray:
        return self.lo + (self.shape - 1) * self.pitch

    def query(self, points: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Signed distance ``(...)`` and unit outward gradient ``(..., 3)`` at ``points``."""
        p = np.ascontiguousarray(np.asarray(points, dtype=np.float64).reshape(-1, 3))
        d = np.empty(p.shape[0])
        g = np.empty((p.shape[0], 3))
        grid_query(p, self.arrays, d, g)
        shape = np.asarray(points).shape[:-1]
        return d.reshape(shape), g.reshape(shape + (3,))

    def signed_distance(self, points: np.ndarray) -> np.ndarray:
        return self.query(points)[0]



def lattice(lo: np.ndarray, hi: np.ndarray, pitch: float) -> tuple[np.ndarray, tuple[int, ...]]:
    """Node coordinates ``(N, 3)`` of the lattice covering ``[lo, hi]`` and its shape."""
    n = np.ceil((np.asarray(hi) - np.asarray(lo)) / pitch).astype(int) + 1
    axes = [lo[i] + pitch * np.arange(n[i]) for i in range(3)]
    pts = np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1).reshape(-1, 3)
    return pts, tuple(int(x) for x in n)


def unit_gradient(values: np.ndarray, pitch: float) -> np.ndarray:
    """Unit gradients ``(..., 3)`` of grid ``values`` by central differences (zero-safe)."""
    g = np.stack(np.gradient(values, pitch), axis=-1)
    n = np.linalg.norm(g, axis=-1, keepdims=True)
    return g / np.where(n > 1e-12, n, 1.0)


def grid_from_function(fn, lo: np.ndarray, hi: np.ndarray, pitch: float) -> DistanceGrid:
    """Sample ``fn(points (N,3)) -> signed distance (N,)`` on a lattice over ``[lo, hi]``."""
    lo = np.asarray(lo, dtype=float)
    pts, shape = lattice(lo, hi, pitch)
    vals = np.asarray(fn(pts), dtype=float).reshape(shape)
    return DistanceGrid(lo, float(pitch), np.ascontiguousarray(vals),
                   np.ascontiguousarray(unit_gradient(vals, pitch)))


@nb.njit(cache=True, fastmath=True, inline="always")
def _interp(x, y, z, lo, pitch, vals, grad):
    nx, ny, nz = vals.shape
    fx = (x - lo[0]) / pitch
    fy = (y - lo[1]) / pitch
    fz = (z - lo[2]) / pitch
    ix = min(max(int(np.floor(fx)), 0), nx - 2)
    iy = min(max(int(np.floor(fy)), 0), ny - 2)
    iz = min(max(int(np.floor(fz)), 0), nz - 2)
    tx = min(max(fx - ix, 0.0), 1.0)
    ty = min(max(fy - iy, 0.0), 1.0)
    tz = min(max(fz - iz, 0.0), 1.0)
    d = 0.0
    gx = 0.0
    gy = 0.0
    gz = 0.0
    for a in range(2):
        wa = tx if a else 1.0 - tx
        for b in range(2):
            wb = ty if b else 1.0 - ty
            for c in range(2):
                w = wa * wb * (tz if c else 1.0 - tz)
                d += w * vals[ix + a, iy + b, iz + c]
                gx += w * grad[ix + a, iy + b, iz + c, 0]
                gy += w * grad[ix + a, iy + b, iz + c, 1]
                gz += w * grad[ix + a, iy + b, iz + c, 2]
    n = np.sqrt(gx * gx + gy * gy + gz * gz)
    if n > 1e-12:
        gx /= n
        gy /= n
        gz /= n
    return d, gx, gy, gz


@nb.njit(cache=True, fastmath=True, inline="always")
def grid_distance(x, y, z, lo, pitch, vals):
    """Signed distance only (no gradient) at one point.

    Outside the lattice it returns ``sqrt(d(c)^2 + |p - c|^2)`` with ``c`` the clamped point,
    a lower bound of the true distance (the object lies inside the lattice box)."""
    nx, ny, nz = vals.shape
    fx = (x - lo[0]) / pitch
    fy = (y - lo[1]) / pitch
    fz = (z - lo[2]) / pitch
    gap = 0.0
    if fx < 0.0 or fy < 0.0 or fz < 0.0 or fx > nx - 1 or fy > ny - 1 or fz > nz - 1:
        cx = min(max(fx, 0.0), nx - 1.0)
        cy = min(max(fy, 0.0), ny - 1.0)
        cz = min(max(fz, 0.0), nz - 1.0)
        gap = pitch * np.sqrt((fx - cx) ** 2 + (fy - cy) ** 2 + (fz - cz) ** 2)
        fx, fy, fz = cx, cy, cz
    ix = min(int(fx), nx - 2)
    iy = min(int(fy), ny - 2)
    iz = min(int(fz), nz - 2)
    tx = fx - ix
    ty = fy - iy
    tz = fz - iz
    c00 = vals[ix, iy, iz] * (1 - tx) + vals[ix + 1, iy, iz] * tx
    c01 = vals[ix, iy, iz + 1] * (1 - tx) + vals[ix + 1, iy, iz + 1] * tx
    c10 = vals[ix, iy + 1, iz] * (1 - tx) + vals[ix + 1, iy + 1, iz] * tx
    c11 = vals[ix, iy + 1, iz + 1] * (1 - tx) + vals[ix + 1, iy + 1, iz + 1] * tx
    c0 = c00 * (1 - ty) + c10 * ty
    c1 = c01 * (1 - ty) + c11 * ty
    d = c0 * (1 - tz) + c1 * tz
    if gap > 0.0:
        return np.sqrt(d * d + gap * gap)
    return d


@nb.njit(cache=True, fastmath=True, inline="always")
def grid_lower_bound(x, y, z, lo, pitch, shape, bmin):
    """A lower bound (m) of :func:`grid_distance` at one point: the :attr:`DistanceGrid.
    block_min` of the block holding the point's lattice cell (``shape`` the lattice's
    node counts), minus 1e-9 m for rounding. One read from a small array."""
    nx, ny, nz = shape
    fx = min(max((x - lo[0]) / pitch, 0.0), nx - 1.0)
    fy = min(max((y - lo[1]) / pitch, 0.0), ny - 1.0)
    fz = min(max((z - lo[2]) / pitch, 0.0), nz - 1.0)
    ix = min(int(fx), nx - 2) // BLOCK
    iy = min(int(fy), ny - 2) // BLOCK
    iz = min(int(fz), nz - 2) // BLOCK
    return bmin[ix, iy, iz] - 1e-9


@nb.njit(cache=True, fastmath=True, inline="always")
def grid_distance_gradient(x, y, z, lo, pitch, vals, grad):
    """Signed distance and unit outward gradient at one point (see module docstring)."""
    nx, ny, nz = vals.shape
    hx = lo[0] + (nx - 1) * pitch
    hy = lo[1] + (ny - 1) * pitch
    hz = lo[2] + (nz - 1) * pitch
    cx = min(max(x, lo[0]), hx)
    cy = min(max(y, lo[1]), hy)
    cz = min(max(z, lo[2]), hz)
    if cx == x and cy == y and cz == z:
        return _interp(x, y, z, lo, pitch, vals, grad)
    d, gx, gy, gz = _interp(cx, cy, cz, lo, pitch, vals, grad)
    # implied closest surface point of the clamped query, then Euclidean extension
    sx = cx - d * gx
    sy = cy - d * gy
    sz = cz - d * gz
    vx = x - sx
    vy = y - sy
    vz = z - sz
    dist = np.sqrt(vx * vx + vy * vy + vz * vz)
    if dist > 1e-12:
        return dist, vx / dist, vy / dist, vz / dist
    return d, gx, gy, gz


@nb.njit(cache=True, nogil=True)
def grid_query(points, grid, out_d, out_g):
    """Distances ``out_d (N,)`` and unit gradients ``out_g (N, 3)`` at ``points (N, 3)``
    of the :class:`GridArrays` ``grid``."""
    lo, pitch, vals, grad = grid
    for i in range(points.shape[0]):
        d, gx, gy, gz = grid_distance_gradient(points[i, 0], points[i, 1], points[i, 2], lo,
                                               pitch, vals, grad)
        out_d[i] = d
        out_g[i, 0] = gx
        out_g[i, 1] = gy
        out_g[i, 2] = gz
