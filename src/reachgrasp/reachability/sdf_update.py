"""An exact SDF kept up to date as cells of the map change, equal to a full recompute.

The ``"edt"`` transform of :mod:`reachgrasp.reachability.sdf` is separable: per x-slab it runs
1-D passes along yaw, pitch, roll, z and y, then one pass along x across the slabs.
:class:`IncrementalSdf` keeps the squared distances (to the nearest unreachable and to the
nearest reachable cell, float32) after three stages: the four passes that stay inside one
(x, y) *column* (all z and orientations), then the y pass, then the x pass. After a change it
runs the column passes on the columns holding a changed cell, the y pass on the x-slabs of
those columns, the x pass on the (y, z, orientation) lines whose y-pass result changed, and
the final combine on those lines. Every line goes through the same kernels with the same
inputs as in :func:`~reachgrasp.reachability.sdf.compute_sdf`, so the field is the same bit
for bit, for any metric ratio, whenever ``compute_sdf`` takes its slab path (``nx >= 2 x
numba threads``; with its other path the pass order differs, and the values agree bit for
bit when the spacings are integers, as with the default metric).
"""

from __future__ import annotations

import time
from typing import NamedTuple

import numba
import numpy as np
from numba import njit, prange

from reachgrasp.errors import InputError
from reachgrasp.reachability.arm_check import threads_for
from reachgrasp.reachability.grid import GridSpec
from reachgrasp.reachability.sdf import (
    _diagonal,
    _line_scratch,
    _lines,
    _slab_passes,
    axis_spacing,
)

__all__ = ["SdfUpdate", "IncrementalSdf"]


class SdfUpdate(NamedTuple):
    """What an update recomputed: (x, y) columns of the first passes, of all columns."""

    columns_recomputed: int
    columns: int
    seconds: float


@njit(cache=True, parallel=True)
def _passes_at(D1, D2, starts, n, B, lines, w, periodic):
    """The pass along an axis of length ``n`` (stride ``B``) over the lines
    ``starts[i] + lines[j]`` for every i, j (flat offsets of the lines' first cells)."""
    L = starts.shape[0] * lines.shape[0]
    nchunks = min(L, 256)
    for c in prange(nchunks):
        f, out, pos, fv, z, cost = _line_scratch(n, w, periodic)
        for k in range(c * L // nchunks, (c + 1) * L // nchunks):
            i = k // lines.shape[0]
            j = k - i * lines.shape[0]
            _lines(D1, D2, starts[i] + lines[j], n, B, w, periodic, 0, 1, f, out, pos, fv, z,
                   cost)


@njit(cache=True, parallel=True)
def _combine_at(reach, d_out, d_in, h, big, res, lines, n, B):
    """:func:`~reachgrasp.reachability.sdf._combine` on the cells ``lines[j] + i * B``."""
    L = lines.shape[0]
    for j in prange(L):
        for i in range(n):
            c = lines[j] + i * B
            if reach[c]:
                v = d_out[c]
                res[c] = big if v == np.inf else np.sqrt(v) - h
            else:
                v = d_in[c]
                res[c] = -big if v == np.inf else -(np.sqrt(v) - h)


class IncrementalSdf:
    """The exact SDF of ``reachable`` (grid ``spec``, metric ``ratio`` / ``res_trans`` /
    ``res_rot`` as in :func:`~reachgrasp.reachability.sdf.compute_sdf`), updatable."""

    def __init__(self, reachable: np.ndarray, spec: GridSpec, ratio: float = 1.0,
                 res_trans: float | None = None, res_rot: float | None = None) -> None:
        reach = np.ascontiguousarray(reachable, dtype=bool)
        if reach.shape != spec.shape:
            raise InputError(f"reachability map has shape {reach.shape}, grid is {spec.shape}")
        t0 = time.perf_counter()
        self.spec = spec
        self.spacing = axis_spacing(spec, ratio, res_trans, res_rot)
        self.periodic = np.array(spec.periodic)
        self.big = _diagonal(spec.shape, self.spacing, spec.periodic)
        self.h = 0.5 * float(self.spacing.min())
        self.info = {"method": "edt", "ratio": float(ratio),
                     "res_trans": None if res_trans is None else float(res_trans),
                     "res_rot": None if res_rot is None else float(res_rot),
                     "spacing": [float(s) for s in self.spacing], "offset": self.h,
                     "saturation": self.big, "seconds": 0.0}
        nx, ny = spec.shape[:2]
        self._cols = nx * ny
        self._B = int(np.prod(spec.shape[2:]))  # cells per column
        self.reachable = reach
        n = reach.size
        # squared distances after the column passes (h_), the y pass (g_), the x pass (d_)
        self._h = (np.empty(n, np.float32), np.empty(n, np.float32))
        self._columns(np.arange(self._cols))
        self._g = (self._h[0].copy(), self._h[1].copy())
        self._y_pass(np.arange(nx))
        self._d = (self._g[0].copy(), self._g[1].copy())
        lines = np.arange(ny * self._B, dtype=np.int64)
        self._x_pass(lines)
        self.sdf = np.empty(spec.shape, dtype=np.float32)
        self._combine(lines)
        self.info["seconds"] = time.perf_counter() - t0

    def copy(self) -> IncrementalSdf:
        new = object.__new__(IncrementalSdf)
        new.__dict__.update(self.__dict__)
        new.info = dict(self.info)
        new.reachable = self.reachable.copy()
        new.sdf = self.sdf.copy()
        for name in ("_h", "_g", "_d"):
            setattr(new, name, tuple(a.copy() for a in getattr(self, name)))
        return new

    def _columns(self, cols: np.ndarray) -> None:
        """The column passes (yaw, pitch, roll, z) of the columns ``cols`` (flat x, y)."""
        if not len(cols):
            return
        B = self._B
        sub = np.ascontiguousarray(self.reachable.reshape(self._cols, B)[cols])
        d_out = np.empty(sub.size, dtype=np.float32)
        d_in = np.empty(sub.size, dtype=np.float32)
        # columns as slabs of a (columns, 1, nz, nroll, npitch, nyaw) grid: the pass along the
        # length-1 axis leaves every value as it is
        shape = np.array((len(cols), 1) + tuple(self.spec.shape[2:]), dtype=np.int64)
        with numba.parallel_chunksize(1), threads_for(sub.size, 1 << 16):
            _slab_passes(sub.ravel(), d_out, d_in, shape, self.spacing, self.periodic)
        self._h[0].reshape(self._cols, B)[cols] = d_out.reshape(len(cols), B)
        self._h[1].reshape(self._cols, B)[cols] = d_in.reshape(len(cols), B)

    def _y_pass(self, slabs: np.ndarray) -> None:
        """The y pass on the x-slabs ``slabs`` (from the column stage into the y stage)."""
        ny, B = self.spec.shape[1], self._B
        g0, g1 = self._g
        h0, h1 = self._h
        for x in slabs:
            sl = slice(x * ny * B, (x + 1) * ny * B)
            g0[sl] = h0[sl]
            g1[sl] = h1[sl]
        starts = np.asarray(slabs, dtype=np.int64) * ny * B
        with threads_for(len(slabs) * ny * B, 1 << 16):
            _passes_at(g0, g1, starts, ny, B, np.arange(B, dtype=np.int64),
                       float(self.spacing[1]), bool(self.periodic[1]))

    def _x_pass(self, lines: np.ndarray) -> None:
        """The x pass on the (y, z, orientation) ``lines`` (flat offsets within a slab)."""
        nx = self.spec.shape[0]
        B0 = self.spec.shape[1] * self._B
        d0, d1 = self._d
        for g, d in zip(self._g, self._d, strict=True):
            idx = lines[None, :] + (np.arange(nx, dtype=np.int64) * B0)[:, None]
            d[idx] = g[idx]
        with threads_for(len(lines) * nx, 1 << 16):
            _passes_at(d0, d1, np.zeros(1, np.int64), nx, B0, lines, float(self.spacing[0]),
                       bool(self.periodic[0]))

    def _combine(self, lines: np.ndarray) -> None:
        nx = self.spec.shape[0]
        B0 = self.spec.shape[1] * self._B
        with threads_for(len(lines) * nx, 1 << 16):
            _combine_at(self.reachable.ravel(), self._d[0], self._d[1], np.float32(self.h),
                        np.float32(self.big), self.sdf.reshape(-1), lines, nx, B0)

    def update(self, reachable: np.ndarray) -> SdfUpdate:
        """Make the SDF that of ``reachable`` (same grid); returns what was recomputed."""
        t0 = time.perf_counter()
        new = np.ascontiguousarray(reachable, dtype=bool)
        sh = self.spec.shape
        if new.shape != sh:
            raise InputError(f"reachability map has shape {new.shape}, grid is {sh}")
        nx, ny, B = sh[0], sh[1], self._B
        diff = (new != self.reachable).reshape(self._cols, B).any(axis=1)
        cols = np.flatnonzero(diff)
        if len(cols):
            self.reachable = new.copy()
            self._columns(cols)
            slabs = np.unique(cols // ny)
            old_g = [g.reshape(nx, ny * B)[slabs].copy() for g in self._g]
            self._y_pass(slabs)
            changed = np.zeros(ny * B, dtype=bool)
            for g, o in zip(self._g, old_g, strict=True):
                changed |= (g.reshape(nx, ny * B)[slabs] != o).any(axis=0)
            # a line whose inputs kept their values can still change class at changed cells
            changed |= diff.reshape(nx, ny).any(axis=0).repeat(B)
            lines = np.flatnonzero(changed).astype(np.int64)
            self._x_pass(lines)
            self._combine(lines)
        return SdfUpdate(len(cols), self._cols, time.perf_counter() - t0)
