"""An exact SDF kept up to date as cells of the map change, equal to a full recompute.

The ``"edt"`` transform of :mod:`reachgrasp.reachability.sdf` is separable: per x-slab it runs
1-D passes along yaw, pitch, roll, z and y, then one pass along x across the slabs. The first
four passes stay inside one (x, y) *column* (all z and orientations). :class:`IncrementalSdf`
keeps their result for every column (two float32 arrays of the grid's size, distances to the
nearest unreachable and to the nearest reachable cell); after a change it runs them again
only on the columns that hold a changed cell, then the y and x passes and the final combine
over the whole grid. Every line goes through the same kernels with the same inputs as in
:func:`~reachgrasp.reachability.sdf.compute_sdf`, so the field is the same bit for bit, for
any metric ratio, whenever ``compute_sdf`` takes its slab path (``nx >= 2 x numba threads``;
with the other path, pass order differs and the values agree bit for bit when the spacings
are integers, as with the default metric). An update costs those two passes plus the changed
columns: about a third of a full transform.
"""

from __future__ import annotations

import time
from typing import NamedTuple

import numba
import numpy as np

from reachgrasp.errors import InputError
from reachgrasp.reachability.grid import GridSpec
from reachgrasp.reachability.sdf import (
    _combine,
    _diagonal,
    _edt_pass,
    _slab_passes,
    axis_spacing,
)

__all__ = ["SdfUpdate", "IncrementalSdf"]


class SdfUpdate(NamedTuple):
    """What an update recomputed: (x, y) columns of the first passes, of all columns."""

    columns_recomputed: int
    columns: int
    seconds: float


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
        self.reachable = reach
        self._h_out = np.empty(reach.size, dtype=np.float32)
        self._h_in = np.empty(reach.size, dtype=np.float32)
        self._columns(np.arange(self._cols))
        self.sdf = self._finish()
        self.info["seconds"] = time.perf_counter() - t0

    def copy(self) -> IncrementalSdf:
        new = object.__new__(IncrementalSdf)
        new.__dict__.update(self.__dict__)
        new.info = dict(self.info)
        for name in ("reachable", "_h_out", "_h_in", "sdf"):
            setattr(new, name, getattr(self, name).copy())
        return new

    def _columns(self, cols: np.ndarray) -> None:
        """The column passes (yaw, pitch, roll, z) of the columns ``cols`` (flat x, y)."""
        if not len(cols):
            return
        sh = self.spec.shape
        per_col = int(np.prod(sh[2:]))
        sub = np.ascontiguousarray(self.reachable.reshape(self._cols, per_col)[cols])
        d_out = np.empty(sub.size, dtype=np.float32)
        d_in = np.empty(sub.size, dtype=np.float32)
        # columns as slabs of a (columns, 1, nz, nroll, npitch, nyaw) grid: the pass along the
        # length-1 axis leaves every value as it is
        shape = np.array((len(cols), 1) + tuple(sh[2:]), dtype=np.int64)
        with numba.parallel_chunksize(1):
            _slab_passes(sub.ravel(), d_out, d_in, shape, self.spacing, self.periodic)
        self._h_out.reshape(self._cols, per_col)[cols] = d_out.reshape(len(cols), per_col)
        self._h_in.reshape(self._cols, per_col)[cols] = d_in.reshape(len(cols), per_col)

    def _finish(self) -> np.ndarray:
        """The y and x passes and the combine, over the whole grid."""
        sh = self.spec.shape
        d_out, d_in = self._h_out.copy(), self._h_in.copy()
        nth = numba.get_num_threads()
        B = int(np.prod(sh[2:]))
        with numba.parallel_chunksize(1):
            _edt_pass(d_out, d_in, sh[0], sh[1], B, float(self.spacing[1]),
                      bool(self.periodic[1]), max(1, min(sh[0] * B, 32 * nth)))
            B0 = sh[1] * B
            _edt_pass(d_out, d_in, 1, sh[0], B0, float(self.spacing[0]),
                      bool(self.periodic[0]), max(1, min(B0, 32 * nth)))
        res = np.empty(self.reachable.size, dtype=np.float32)
        _combine(self.reachable.ravel(), d_out, d_in, np.float32(self.h), np.float32(self.big),
                 res)
        return res.reshape(sh)

    def update(self, reachable: np.ndarray) -> SdfUpdate:
        """Make the SDF that of ``reachable`` (same grid); returns what was recomputed."""
        t0 = time.perf_counter()
        new = np.ascontiguousarray(reachable, dtype=bool)
        if new.shape != self.spec.shape:
            raise InputError(f"reachability map has shape {new.shape}, grid is "
                             f"{self.spec.shape}")
        diff = (new != self.reachable).reshape(self._cols, -1).any(axis=1)
        cols = np.flatnonzero(diff)
        if len(cols):
            self.reachable = new.copy()
            self._columns(cols)
            self.sdf = self._finish()
        return SdfUpdate(len(cols), self._cols, time.perf_counter() - t0)
