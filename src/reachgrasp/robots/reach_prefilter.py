"""A cheap necessary condition for IK targets: the tip's sampled reach.

From the tip poses of many random configurations (cached per model, in the process and in
``$REACHGRASP_CACHE/prefilter``): the tip position lies
in a seen voxel, and the direction of the last joint's axis (rotation about it is free, so
it is ignored) lies in a direction bin seen in a coarser position voxel (0.1 m; 8 polar
bands of equal area x 16 azimuth sectors); both masks are dilated by one bin in every
direction. Poses in the base frame, metres.
"""

from __future__ import annotations

import numpy as np

from reachgrasp.disk_cache import DiskCache, cache_key
from reachgrasp.robots.kinematics import forward_kinematics, jacobian
from reachgrasp.robots.model import RobotModel

__all__ = ["ReachPrefilter"]


class ReachPrefilter:
    """The sampled reach of ``model``'s tip from ``samples`` random configurations,
    positions binned in ``voxel`` (m) cells."""

    def __init__(self, model: RobotModel, samples: int = 400_000, voxel: float = 0.04) -> None:
        self.model = model
        self._voxel = voxel
        self._ws: tuple | None = None
        self._dws: tuple | None = None
        self._build(samples)

    def _build(self, n: int) -> None:
        """Workspace masks from the tip poses of ``n`` random configurations (cached per model).

        Two necessary conditions, both dilated by one bin in every direction: the tip position
        lies in a seen voxel (``voxel``), and the direction of the last joint's axis
        (rotation about it is free, so it is ignored) lies in a direction bin seen in that
        coarser position voxel (0.1 m; 8 polar bands, equal area, x 16 azimuth sectors).
        """
        key = (self.model.model_hash, n, self._voxel)
        hit = _WS_CACHE.get(key) or _read_disk(key)
        if hit is not None:
            self._ws, self._dws = hit
            _WS_CACHE[key] = hit
            return
        rng = np.random.default_rng(12345)
        Q = self.model.random_configurations(n, rng)
        F = forward_kinematics(self.model, Q)
        pts = F[:, :3, 3]
        self._ws = _dilated_mask(pts, self._voxel, None)
        self._dws = None
        w = jacobian(self.model, Q[0])[3:, -1]
        if np.linalg.norm(w) > 0.5:  # last joint revolute: its axis in the tip frame
            axis = F[0, :3, :3].T @ w
            d = F[:, :3, :3] @ axis
            self._dws = (axis, _dilated_mask(pts, _DIR_VOXEL, _direction_bins(d)))
        _WS_CACHE[key] = (self._ws, self._dws)
        _write_disk(key, self._ws, self._dws)

    def maybe_reachable(self, targets: np.ndarray) -> np.ndarray:
        """Cheap necessary condition for ``targets`` ``(N, 4, 4)`` (or positions ``(N, 3)``):
        inside the dilated sampled workspace, in position and in tool-axis direction."""
        T = np.asarray(targets, float)
        pos = T[:, :3, 3] if T.ndim == 3 else T
        if self._ws is None:
            return np.ones(len(pos), dtype=bool)
        out = _mask_lookup(self._ws, pos, None)
        if T.ndim == 3 and self._dws is not None:
            axis, mask = self._dws
            out &= _mask_lookup(mask, pos, _direction_bins(T[:, :3, :3] @ axis))
        return out


_WS_CACHE: dict = {}
_DISK_VERSION = 1


_DISK = DiskCache("prefilter", "prefilter cache")


def _disk_key(key: tuple) -> str:
    """The entry name of ``key`` in ``$REACHGRASP_CACHE/prefilter``."""
    return cache_key(repr((_DISK_VERSION,) + key), digits=20)


def _decode(z) -> tuple:
    ws = (np.array(z["lo"]), float(z["v"]), np.array(z["mask"]))
    dws = ((np.array(z["axis"]), (np.array(z["dlo"]), float(z["dv"]), np.array(z["dmask"])))
           if "axis" in z.files else None)
    return ws, dws


def _read_disk(key: tuple) -> tuple | None:
    """The masks saved by an earlier process (None if absent or unreadable)."""
    return _DISK.read(_disk_key(key), _decode)


def _write_disk(key: tuple, ws: tuple, dws: tuple | None) -> None:
    """Save the masks atomically; a read-only cache is no error."""
    arrays = {"lo": ws[0], "v": ws[1], "mask": ws[2]}
    if dws is not None:
        arrays.update(axis=dws[0], dlo=dws[1][0], dv=dws[1][1], dmask=dws[1][2])
    _DISK.write(_disk_key(key), arrays)


_DIR_VOXEL = 0.1  # m, position voxel of the direction mask
_N_POLAR, _N_AZIM = 8, 16


def _direction_bins(d: np.ndarray) -> np.ndarray:
    """(polar band, azimuth sector) of unit vectors ``d (N, 3)``; bands equal in area."""
    pb = np.clip(np.floor((1.0 - d[:, 2]) * 0.5 * _N_POLAR), 0, _N_POLAR - 1).astype(np.int64)
    az = np.floor((np.arctan2(d[:, 1], d[:, 0]) + np.pi) / (2 * np.pi) * _N_AZIM)
    return np.stack([pb, az.astype(np.int64) % _N_AZIM], axis=1)


def _dilated_mask(pts: np.ndarray, v: float, dirs: np.ndarray | None) -> tuple:
    """Occupancy of position voxels (and direction bins), dilated by one bin each way.

    Returns ``(lo, v, mask)``; ``mask`` is (X, Y, Z) or (X, Y, Z, polar, azimuth). The polar
    caps (first and last band) are made azimuth-free: near a pole the sectors are narrow.
    """
    lo = pts.min(axis=0) - 3 * v
    idx = np.floor((pts - lo) / v).astype(np.int64)
    shape = tuple(idx.max(axis=0) + 4)
    if dirs is None:
        occ = np.zeros(shape, dtype=bool)
        occ[idx[:, 0], idx[:, 1], idx[:, 2]] = True
    else:
        occ = np.zeros(shape + (_N_POLAR, _N_AZIM), dtype=bool)
        occ[idx[:, 0], idx[:, 1], idx[:, 2], dirs[:, 0], dirs[:, 1]] = True
        occ[..., 0, :] = occ[..., 0, :].any(axis=-1, keepdims=True)
        occ[..., -1, :] = occ[..., -1, :].any(axis=-1, keepdims=True)
    dil = occ.copy()
    for ax in range(3):  # positions (separable dilation = the 3x3x3 neighbourhood)
        cur = dil.copy()
        dil |= np.roll(cur, 1, ax) | np.roll(cur, -1, ax)
    if dirs is not None:
        cur = dil.copy()
        dil[..., 1:, :] |= cur[..., :-1, :]
        dil[..., :-1, :] |= cur[..., 1:, :]
        cur = dil.copy()
        dil |= np.roll(cur, 1, 4) | np.roll(cur, -1, 4)
    return lo, v, dil


def _mask_lookup(ws: tuple, pos: np.ndarray, dirs: np.ndarray | None) -> np.ndarray:
    lo, v, mask = ws
    idx = np.floor((pos - lo) / v).astype(np.int64)
    inside = np.all((idx >= 0) & (idx < np.array(mask.shape[:3])), axis=1)
    out = np.zeros(len(pos), dtype=bool)
    ii = idx[inside]
    if dirs is None:
        out[inside] = mask[ii[:, 0], ii[:, 1], ii[:, 2]]
    else:
        dd = dirs[inside]
        out[inside] = mask[ii[:, 0], ii[:, 1], ii[:, 2], dd[:, 0], dd[:, 1]]
    return out
