"""Checks of a ``.reach`` file's header and arrays beyond their format (see
:mod:`reachgrasp.reachability.storage`): every failure is a one-line
:class:`~reachgrasp.errors.FileFormatError`, never a wrong map.

* The header carries ``header_sha256``, the SHA-256 of its canonical JSON (sorted keys, no
  spaces) without that key. The arrays' own checksums live in the header, so with it every
  byte that matters is covered: a hand edit or a flipped bit is refused, not read as a
  shifted grid. Files written before it existed have none; their metadata is still checked
  for types.
* Metadata types: array entries (member, dtype, shape, sha256), ``robot`` and ``model_hash``
  strings, ``joint_names`` a list of strings,
  ``fixtures`` a list of shape mappings, ``build``, ``timings`` and ``sdf_info`` mappings
  (``build.embedded_obstacles`` a list of mappings, timings numbers or null).
* Arrays: the SDF and the joint values are finite; joint solutions are stored for
  reachable cells only; the SDF is positive exactly on the reachable cells.
"""

from __future__ import annotations

import hashlib
import json
import math
import numbers
from pathlib import Path

import numpy as np

from reachgrasp.errors import FileFormatError, ReachgraspError

__all__ = ["DIGEST_KEY", "header_digest", "check_digest", "check_metadata", "check_arrays"]

DIGEST_KEY = "header_sha256"


def header_digest(h: dict) -> str:
    """SHA-256 (hex) of the canonical JSON of ``h`` without :data:`DIGEST_KEY`."""
    body = {k: v for k, v in h.items() if k != DIGEST_KEY}
    text = json.dumps(body, sort_keys=True, separators=(",", ":"), allow_nan=False)
    return hashlib.sha256(text.encode()).hexdigest()


def check_digest(h: dict, path: Path) -> None:
    """Raise unless the header's digest (when it has one) matches its contents."""
    if DIGEST_KEY not in h:
        return
    try:
        ok = h[DIGEST_KEY] == header_digest(h)
    except (TypeError, ValueError):  # NaN or other non-JSON values after an edit
        ok = False
    if not ok:
        raise FileFormatError(f"{path}: header checksum mismatch (the header was edited or "
                              "is corrupt)")


def _number(v) -> bool:
    return isinstance(v, numbers.Real) and not isinstance(v, bool) and math.isfinite(float(v))


def check_metadata(h: dict, path: Path) -> None:
    """Raise unless the header's metadata entries have their documented types."""
    def bad(key: str, want: str):
        return FileFormatError(f"{path}: header '{key}' must be {want}, got "
                               f"{type(h[key]).__name__}")

    for key in ("robot", "model_hash"):
        if key in h and not isinstance(h[key], str):
            raise bad(key, "a string")
    if "joint_names" in h and not (isinstance(h["joint_names"], list)
                                   and all(isinstance(n, str) for n in h["joint_names"])):
        raise bad("joint_names", "a list of strings")
    for key in ("build", "timings", "sdf_info"):
        if key in h and h[key] is not None and not isinstance(h[key], dict):
            raise bad(key, "a mapping")
    emb = (h.get("build") or {}).get("embedded_obstacles", [])
    if not (isinstance(emb, list) and all(isinstance(e, dict) for e in emb)):
        raise FileFormatError(f"{path}: header 'build.embedded_obstacles' must be a list of "
                              "mappings")
    for k, v in (h.get("timings") or {}).items():
        if v is not None and not _number(v):
            raise FileFormatError(f"{path}: header timing '{k}' must be a number, got {v!r}")
    info = h.get("sdf_info") or {}
    for k in ("ratio", "seconds", "offset", "saturation"):
        if info.get(k) is not None and not _number(info[k]):
            raise FileFormatError(f"{path}: header 'sdf_info.{k}' must be a number, got "
                                  f"{info[k]!r}")
    if "method" in info and not isinstance(info["method"], str):
        raise FileFormatError(f"{path}: header 'sdf_info.method' must be a string")
    for name, meta in (h.get("arrays") or {}).items():
        shape = meta.get("shape") if isinstance(meta, dict) else None
        if not (isinstance(meta, dict) and isinstance(meta.get("member"), str)
                and isinstance(meta.get("dtype"), str) and isinstance(meta.get("sha256"), str)
                and isinstance(shape, list)
                and all(isinstance(n, int) and not isinstance(n, bool) and n >= 0
                        for n in shape)):
            raise FileFormatError(f"{path}: header entry for array '{name}' is malformed")
    fixtures = h.get("fixtures", [])
    if fixtures is None:
        fixtures = []
    if not isinstance(fixtures, list):
        raise bad("fixtures", "a list of shapes")
    from reachgrasp.geometry.shapes import shape_from_dict

    for i, f in enumerate(fixtures):
        if not isinstance(f, dict):
            raise FileFormatError(f"{path}: header fixture {i} is not a shape mapping")
        try:
            shape_from_dict(f)
        except ReachgraspError as exc:
            raise FileFormatError(f"{path}: header fixture {i}: {exc}") from None


def check_arrays(path: Path, reachable: np.ndarray, joint_indices: np.ndarray,
                 joint_values: np.ndarray, sdf: np.ndarray | None) -> None:
    """Raise unless the arrays agree with each other (see module docstring)."""
    if not np.all(np.isfinite(joint_values)):
        raise FileFormatError(f"{path}: joint values contain NaN or infinite values")
    flat = reachable.ravel()
    ji = np.asarray(joint_indices)
    if len(ji) and (ji.min() < 0 or ji.max() >= flat.size):
        raise FileFormatError(f"{path}: joint_indices out of the grid's flat index range")
    if len(ji) and not flat[ji].all():
        raise FileFormatError(f"{path}: joint solutions stored for unreachable cells")
    if sdf is None:
        return
    if not np.all(np.isfinite(sdf)):
        raise FileFormatError(f"{path}: the SDF contains NaN or infinite values")
    if not np.array_equal(sdf.ravel() > 0, flat):
        raise FileFormatError(f"{path}: the SDF's sign disagrees with the reachable cells")
