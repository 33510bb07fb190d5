"""Custom grids: grid files (YAML), the same on the command line, and grid names for caches.

A grid file gives, per axis, its bounds and steps (metres for x, y, z; radians for roll,
pitch, yaw), and which angle axes are periodic (one full turn, ``[-pi, pi)`` unless ``min``
says otherwise)::

    format: reachgrasp-grid           # optional; version 1
    version: 1
    x: {min: -0.9, max: 0.9, step: 0.1}    # step (m) or steps (cell count); max excluded
    y: {min: -0.9, max: 0.9, steps: 18}
    z: {min: 0.0, max: 1.3, step: 0.1}
    roll: {periodic: true, steps: 2}       # angle axes: periodic with a cell count, or
    pitch: {periodic: true, steps: 8}      # min / max / step (rad) like the positions;
    yaw: {min: -1.5708, max: 1.5708, step: 0.7854}   # omitted: 2, 8 and 8 cells per turn

The grid is unbound (bounds and steps only); a map build binds it to the robot's base and
reachability link. :func:`resolve_grid` reads a preset name, a grid file or a mapping;
:func:`grid_key` names a grid in cache file names (a preset's own name, else a digest).
"""

from __future__ import annotations

import hashlib
import json
from pathlib import Path
from typing import Any

import numpy as np

from reachgrasp.errors import InputError
from reachgrasp.fileio import read_yaml
from reachgrasp.reachability.grid import AXIS_NAMES, PRESETS, TWO_PI, GridSpec, preset

__all__ = ["grid_from_mapping", "grid_to_mapping", "load_grid", "save_grid", "resolve_grid",
           "grid_key", "grid_with", "FORMAT", "VERSION"]

FORMAT = "reachgrasp-grid"
VERSION = 1
_AXIS_KEYS = {"min", "max", "step", "steps", "periodic"}
_DEFAULT_CELLS = {"roll": 2, "pitch": 8, "yaw": 8}


def _num(where: str, v: Any) -> float:
    if not isinstance(v, (int, float)) or isinstance(v, bool) or not np.isfinite(v):
        raise InputError(f"{where} must be a finite number, got {v!r}")
    return float(v)


def _axis(where: str, name: str, d: Any) -> tuple[float, float, float]:
    """(min, max, step) of one axis mapping."""
    angle = name in AXIS_NAMES[3:]
    if d is None and angle:
        d = {"periodic": True, "steps": _DEFAULT_CELLS[name]}
    if not isinstance(d, dict):
        raise InputError(f"{where}: axis '{name}' must be a mapping {{min, max, step|steps}}"
                         f", got {d!r}")
    unknown = set(d) - _AXIS_KEYS
    if unknown:
        raise InputError(f"{where}: unknown keys of axis '{name}': "
                         f"{', '.join(sorted(map(str, unknown)))}")
    if ("step" in d) == ("steps" in d):
        raise InputError(f"{where}: axis '{name}' needs exactly one of 'step' and 'steps'")
    periodic = d.get("periodic", False)
    if not isinstance(periodic, bool):
        raise InputError(f"{where}: axis '{name}' periodic must be true or false")
    if periodic and not angle:
        raise InputError(f"{where}: only angle axes can be periodic, not '{name}'")
    if periodic:
        lo = _num(f"{where}: {name} min", d.get("min", -np.pi))
        hi = lo + TWO_PI
        if "max" in d and abs(_num(f"{where}: {name} max", d["max"]) - hi) > 1e-6:
            raise InputError(f"{where}: periodic axis '{name}' must span one turn "
                             "(max = min + 2 pi)")
    else:
        for k in ("min", "max"):
            if k not in d:
                raise InputError(f"{where}: axis '{name}' needs '{k}'")
        lo, hi = _num(f"{where}: {name} min", d["min"]), _num(f"{where}: {name} max", d["max"])
        if hi <= lo:
            raise InputError(f"{where}: axis '{name}' needs max > min")
    if "steps" in d:
        n = d["steps"]
        if not isinstance(n, int) or isinstance(n, bool) or n < 1:
            raise InputError(f"{where}: axis '{name}' steps must be an integer >= 1, got {n!r}")
        step = (hi - lo) / n
    else:
        step = _num(f"{where}: {name} step", d["step"])
        if step <= 0:
            raise InputError(f"{where}: axis '{name}' step must be positive")
        if periodic and abs(TWO_PI / step - round(TWO_PI / step)) > 1e-6:
            raise InputError(f"{where}: periodic axis '{name}' step must divide 2 pi")
    return lo, hi, step


def grid_from_mapping(d: Any, where: str = "grid") -> GridSpec:
    """An unbound :class:`GridSpec` from a grid mapping (see module docstring)."""
    if not isinstance(d, dict):
        raise InputError(f"{where} must be a mapping of axes (x, y, z, roll, pitch, yaw)")
    unknown = set(d) - set(AXIS_NAMES) - {"format", "version"}
    if unknown:
        raise InputError(f"{where}: unknown keys {', '.join(sorted(map(str, unknown)))} "
                         f"(axes: {', '.join(AXIS_NAMES)})")
    if d.get("format", FORMAT) != FORMAT or d.get("version", VERSION) != VERSION:
        raise InputError(f"{where}: not a {FORMAT} version {VERSION} file")
    for a in AXIS_NAMES[:3]:
        if a not in d:
            raise InputError(f"{where}: needs axis '{a}' {{min, max, step}}")
    kw: dict[str, float] = {}
    for a in AXIS_NAMES:
        kw[f"{a}_min"], kw[f"{a}_max"], kw[f"{a}_step"] = _axis(where, a, d.get(a))
    return GridSpec(**kw)  # type: ignore[arg-type]


def grid_to_mapping(spec: GridSpec) -> dict:
    """The grid-file mapping of ``spec`` (bounds and steps; periodic angle axes as such)."""
    out: dict[str, Any] = {"format": FORMAT, "version": VERSION}
    per = spec.periodic
    for k, a in enumerate(AXIS_NAMES):
        lo, hi, st = (float(getattr(spec, f"{a}_{x}")) for x in ("min", "max", "step"))
        if per[k] and abs(hi - lo - TWO_PI) < 1e-9:
            out[a] = {"periodic": True, "min": lo, "steps": spec.shape[k]}
        else:
            out[a] = {"min": lo, "max": hi, "step": st}
    return out


def load_grid(path: str | Path) -> GridSpec:
    """Read a grid file (YAML); raises :class:`InputError` with the file named."""
    p = Path(path)
    return grid_from_mapping(read_yaml(p, "grid file"), where=f"grid file {p}")


def save_grid(spec: GridSpec, path: str | Path) -> None:
    """Write ``spec`` as a grid file, atomically (temporary file, then rename)."""
    import yaml

    from reachgrasp.fileio import atomic_write

    p = Path(path)
    text = yaml.safe_dump(grid_to_mapping(spec), sort_keys=False, default_flow_style=None)
    with atomic_write(p, "w", what="grid file") as fh:
        fh.write(text)


def resolve_grid(grid: str | dict | GridSpec, base_dir: Path | None = None) -> GridSpec:
    """A preset name, a grid file path (``.yaml``; relative to ``base_dir``), a grid mapping
    or a spec, as an unbound :class:`GridSpec`."""
    if isinstance(grid, GridSpec):
        return grid.unbound()
    if isinstance(grid, dict):
        return grid_from_mapping(grid)
    if str(grid).lower().endswith((".yaml", ".yml")):
        p = Path(grid).expanduser()
        return load_grid(base_dir / p if base_dir is not None and not p.is_absolute() else p)
    if grid not in PRESETS:
        raise InputError(f"unknown grid '{grid}' (presets: {', '.join(PRESETS)}; or a grid "
                         "file .yaml)")
    return preset(grid)


def grid_key(spec: GridSpec) -> str:
    """Name of a grid in cache file names: the preset's name when ``spec`` has a preset's
    bounds and steps, else ``grid-`` and a digest of them."""
    u = spec.unbound()
    for name, p in PRESETS.items():
        if p == u:
            return name
    blob = json.dumps(u.to_dict(), sort_keys=True)
    return "grid-" + hashlib.sha256(blob.encode()).hexdigest()[:10]


def grid_with(spec: GridSpec, *, bounds: list[float] | None = None,
              step: float | None = None, angles: list[int] | None = None) -> GridSpec:
    """``spec`` with command-line overrides: position ``bounds`` (xmin xmax ymin ymax zmin
    zmax, m), one position ``step`` (m) for x, y and z, and ``angles`` (cells per full turn
    for roll, pitch and yaw, each axis then periodic over ``[-pi, pi)``)."""
    d = spec.unbound().to_dict()
    if bounds is not None:
        if len(bounds) != 6:
            raise InputError("--bounds needs 6 numbers: xmin xmax ymin ymax zmin zmax (m)")
        for k, a in enumerate(AXIS_NAMES[:3]):
            d[f"{a}_min"] = _num(f"--bounds {a} min", bounds[2 * k])
            d[f"{a}_max"] = _num(f"--bounds {a} max", bounds[2 * k + 1])
    if step is not None:
        if not (_num("--step", step) > 0):
            raise InputError("--step must be positive (m)")
        for a in AXIS_NAMES[:3]:
            d[f"{a}_step"] = float(step)
    if angles is not None:
        if len(angles) != 3 or any(int(n) < 1 for n in angles):
            raise InputError("--angles needs 3 cell counts >= 1 (roll pitch yaw)")
        for a, n in zip(AXIS_NAMES[3:], angles, strict=True):
            d[f"{a}_min"], d[f"{a}_max"], d[f"{a}_step"] = -np.pi, np.pi, TWO_PI / int(n)
    return GridSpec.from_dict(d)
