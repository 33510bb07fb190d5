"""6-D pose grid of a reachability space (x, y, z in metres; roll, pitch, yaw in radians).

Every axis follows ``np.arange(min, max, step)`` semantics: ``max`` is excluded, so the cell
values are ``min + i * step`` for ``i in range(n)`` with ``n = round((max - min) / step)``
(rounded, so float drift never adds or drops a cell). Angle axes that span exactly one turn
(``n * step == 2 pi``) are *periodic*: index ``n`` is index ``0``. Orientations use the ZYX
convention of :mod:`reachgrasp.transforms`: ``R = Rz(yaw) Ry(pitch) Rx(roll)``. Poses are of
the reachability link (``link``) in the robot frame (``frame``).

Flat indices are C order over the shape ``(nx, ny, nz, nroll, npitch, nyaw)``.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass

import numpy as np

from reachgrasp.errors import InputError
from reachgrasp.transforms import check_finite, pose_from_xyz_rpy

__all__ = ["GridSpec", "preset", "PRESETS", "AXIS_NAMES", "COORD_LIMIT", "check_coordinates"]

AXIS_NAMES = ("x", "y", "z", "roll", "pitch", "yaw")
TWO_PI = 2.0 * np.pi
#: Largest pose coordinate accepted by queries (metres or radians): beyond it a distance in
#: cells squared overflows and an angle's cell is lost to rounding.
COORD_LIMIT = 1e6


def check_coordinates(p: np.ndarray, what: str = "poses") -> None:
    """Raise :class:`InputError` unless every entry of ``p`` is finite and within
    :data:`COORD_LIMIT`."""
    if p.size and not float(np.abs(p).max()) <= COORD_LIMIT:
        if not np.all(np.isfinite(p)):
            raise InputError(f"{what} contain NaN or infinite values")
        raise InputError(f"{what} have coordinates beyond +-1e6 (metres or "
                         "radians)")


def _count(lo: float, hi: float, step: float) -> int:
    n = (hi - lo) / step
    r = int(round(n))
    # arange semantics: ceil((hi - lo) / step), but robust to float drift near integers.
    return r if abs(n - r) < 1e-6 else int(np.ceil(n))


@dataclass(frozen=True)
class GridSpec:
    """Axis bounds and steps of a 6-D reachability grid (see module docstring)."""

    x_min: float
    x_max: float
    x_step: float
    y_min: float
    y_max: float
    y_step: float
    z_min: float
    z_max: float
    z_step: float
    roll_min: float = -np.pi
    roll_max: float = np.pi
    roll_step: float = np.pi
    pitch_min: float = -np.pi
    pitch_max: float = np.pi
    pitch_step: float = np.pi / 4
    yaw_min: float = -np.pi
    yaw_max: float = np.pi
    yaw_step: float = np.pi / 4
    frame: str = ""
    link: str = ""
    rotation: str = "zyx-rpy"

    def __post_init__(self):
        for a in AXIS_NAMES:
            lo, hi, st = (getattr(self, f"{a}_{k}") for k in ("min", "max", "step"))
            if not all(np.isfinite([lo, hi, st])):
                raise InputError(f"grid axis {a}: bounds and step must be finite")
            if st <= 0 or hi <= lo:
                raise InputError(f"grid axis {a}: need step > 0 and max > min")
            if a in AXIS_NAMES[3:] and hi - lo > TWO_PI + 1e-9:
                raise InputError(f"grid axis {a}: angle range exceeds 2 pi")
        if self.rotation != "zyx-rpy":
            raise InputError(f"unsupported rotation convention '{self.rotation}' (zyx-rpy)")

    # ------------------------------------------------------------------ frames
    @property
    def is_bound(self) -> bool:
        """True when the grid names its robot frame and reachability link."""
        return bool(self.frame) and bool(self.link)

    def bind(self, frame: str, link: str) -> GridSpec:
        """The same bounds and steps for reachability link ``link`` in robot frame ``frame``."""
        from dataclasses import replace

        return replace(self, frame=frame, link=link)

    def bind_default(self, frame: str, link: str) -> GridSpec:
        """This grid, with ``frame`` and ``link`` filling whichever of the two it leaves
        empty (a preset gets the robot's frames; a bound grid stays as it is)."""
        return self.bind(self.frame or frame, self.link or link)

    def unbound(self) -> GridSpec:
        """Bounds and steps only (frame and link cleared)."""
        return self.bind("", "")

    # ------------------------------------------------------------------ geometry
    @property
    def mins(self) -> np.ndarray:
        return np.array([getattr(self, f"{a}_min") for a in AXIS_NAMES], dtype=float)

    @property
    def maxs(self) -> np.ndarray:
        return np.array([getattr(self, f"{a}_max") for a in AXIS_NAMES], dtype=float)

    @property
    def steps(self) -> np.ndarray:
        return np.array([getattr(self, f"{a}_step") for a in AXIS_NAMES], dtype=float)

    @property
    def shape(self) -> tuple[int, int, int, int, int, int]:
        n = [_count(getattr(self, f"{a}_min"), getattr(self, f"{a}_max"),
                    getattr(self, f"{a}_step")) for a in AXIS_NAMES]
        return (n[0], n[1], n[2], n[3], n[4], n[5])

    @property
    def n_cells(self) -> int:
        return int(np.prod(self.shape, dtype=np.int64))

    @property
    def periodic(self) -> tuple[bool, bool, bool, bool, bool, bool]:
        """Per axis: True for angle axes whose cells cover exactly one full turn."""
        sh = self.shape
        st = self.steps
        p = [bool(k >= 3 and abs(sh[k] * st[k] - TWO_PI) < 1e-6) for k in range(6)]
        return (p[0], p[1], p[2], p[3], p[4], p[5])

    def axes(self) -> list[np.ndarray]:
        """The six axis value arrays (``min + i * step``)."""
        return [self.mins[k] + np.arange(n) * self.steps[k] for k, n in enumerate(self.shape)]

    # ------------------------------------------------------------------ index <-> pose
    def unravel(self, flat_indices) -> np.ndarray:
        """Flat indices ``(N,)`` to per-axis indices ``(N, 6)`` (int64)."""
        idx = np.asarray(flat_indices, dtype=np.int64)
        if np.any(idx < 0) or np.any(idx >= self.n_cells):
            raise InputError(f"flat index out of range [0, {self.n_cells})")
        return np.stack(np.unravel_index(idx, self.shape), axis=-1).astype(np.int64)

    def poses_of(self, flat_indices) -> np.ndarray:
        """Cell poses ``(N, 6)``: x, y, z (m), roll, pitch, yaw (rad)."""
        ijk = self.unravel(flat_indices)
        return self.mins + ijk * self.steps

    def matrices_of(self, flat_indices) -> np.ndarray:
        """Cell poses as 4x4 matrices ``(N, 4, 4)``."""
        p = self.poses_of(flat_indices)
        return pose_from_xyz_rpy(p[..., :3], p[..., 3:])

    def nearest_index(self, xyzrpy) -> np.ndarray | int:
        """Flat index of the nearest cell to ``(6,)`` or ``(N, 6)`` poses.

        Angles are wrapped on periodic axes; other coordinates are clamped to the grid.
        Returns an int for a single pose, an int64 array otherwise.
        """
        p = check_finite("pose", xyzrpy)
        single = p.ndim == 1
        p = np.atleast_2d(p)
        if p.ndim != 2 or p.shape[-1] != 6:
            raise InputError(f"nearest_index needs (N, 6) xyz+rpy poses, got {p.shape}")
        check_coordinates(p)
        sh = np.array(self.shape)
        per = np.array(self.periodic)
        f = (p - self.mins) / self.steps
        f = np.where(per, np.mod(f, sh), np.clip(f, 0, sh - 1))  # in range before rounding
        i = np.rint(f).astype(np.int64)
        i = np.where(per, np.mod(i, sh), np.clip(i, 0, sh - 1))
        flat = np.ravel_multi_index(tuple(i.T), self.shape).astype(np.int64)
        return int(flat[0]) if single else flat

    # ------------------------------------------------------------------ io
    def to_dict(self) -> dict:
        d = asdict(self)
        return {k: (float(v) if isinstance(v, (float, np.floating)) else v) for k, v in d.items()}

    @classmethod
    def from_dict(cls, d: dict) -> GridSpec:
        if not isinstance(d, dict):
            raise InputError("grid spec must be a mapping")
        known = set(cls.__dataclass_fields__)
        unknown = set(d) - known
        if unknown:
            raise InputError(f"unknown grid spec keys: {', '.join(sorted(unknown))}")
        for k, v in d.items():
            text = k in ("frame", "link", "rotation")
            if text != isinstance(v, str) or isinstance(v, bool):
                raise InputError(f"grid spec '{k}' must be {'a string' if text else 'a number'},"
                                 f" got {v!r}")
        try:
            return cls(**d)
        except TypeError as exc:
            raise InputError(f"bad grid spec: {exc}") from None


def _fetch(step: float, ang: float) -> GridSpec:
    return GridSpec(0.0, 1.2, step, -1.1, 1.1, step, 0.0, 2.0, step,
                    -np.pi, np.pi, np.pi, -np.pi, np.pi, ang, -np.pi, np.pi, ang)


#: Named grids: bounds and steps only (unbound), usable with any robot.
PRESETS: dict[str, GridSpec] = {
    # The paper's Fetch grid: 12 x 22 x 20 x 2 x 8 x 8 = 675,840 poses.
    "fetch-paper": _fetch(0.1, np.pi / 4),
    # The authors' dense Fetch grid: 24 x 44 x 40 x 2 x 16 x 16 = 21,626,880 poses.
    "fetch-dense": _fetch(0.05, np.pi / 8),
    # Staubli TX60 + Barrett: 20 x 20 x 16 x 4 x 8 x 8 = 1,638,400 poses.
    "staubli-barrett-paper": GridSpec(-1.0, 1.0, 0.1, -1.0, 1.0, 0.1, 0.0, 1.6, 0.1,
                                      -np.pi, np.pi, np.pi / 2, -np.pi, np.pi, np.pi / 4,
                                      -np.pi, np.pi, np.pi / 4),
    # Small grid for tests: 6 x 6 x 5 x 2 x 4 x 4 = 5,760 poses.
    "test-coarse": GridSpec(0.0, 1.2, 0.2, -0.6, 0.6, 0.2, 0.0, 1.0, 0.2,
                            -np.pi, np.pi, np.pi, -np.pi, np.pi, np.pi / 2,
                            -np.pi, np.pi, np.pi / 2),
}


def preset(name: str) -> GridSpec:
    """A named grid: fetch-paper, fetch-dense, staubli-barrett-paper or test-coarse."""
    if name not in PRESETS:
        raise InputError(f"unknown grid preset '{name}' (known: {', '.join(PRESETS)})")
    return PRESETS[name]
