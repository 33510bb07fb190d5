"""Reading triangle meshes (any format trimesh reads) and checking their size, in metres.

One reader for every mesh the package loads (grasped objects, mesh obstacles, URDF link
geometry): a file that is not a mesh (random or zero bytes, an empty file), a mesh without
triangles or with NaN vertices raises :class:`~reachgrasp.errors.MeshError` with one line.
:func:`check_size` refuses a mesh whose size is implausible before any grid is allocated for
it, and names the likely cause: a mesh in millimetres read as metres is 1000x too large.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from reachgrasp.errors import MeshError

__all__ = ["read_mesh", "check_size", "describe_size"]


def _first_line(exc: BaseException) -> str:
    text = str(exc).splitlines()
    return text[0] if text and text[0] else type(exc).__name__


def read_mesh(path: str | Path, scale=1.0, what: str = "mesh"):
    """A :class:`trimesh.Trimesh` of the file at ``path`` with ``scale`` (a number or 3
    numbers, non-zero) applied; :class:`MeshError` if it is no usable mesh."""
    import trimesh

    p = Path(path)
    if not p.is_file():
        raise MeshError(f"{what} file not found: {p}")
    s = np.asarray(scale, dtype=float)
    if s.shape not in ((), (3,)) or not np.all(np.isfinite(s)) or np.any(s == 0):
        raise MeshError(f"{what} {p}: scale must be one or three finite non-zero numbers")
    try:
        mesh = trimesh.load(p, force="mesh")
    except Exception as exc:  # trimesh raises many exception types
        raise MeshError(f"cannot read {what} {p}: {_first_line(exc)}") from None
    if not isinstance(mesh, trimesh.Trimesh) or len(mesh.vertices) < 4 or len(mesh.faces) < 4:
        raise MeshError(f"{what} {p} has no usable triangles (not a mesh file?)")
    if not np.all(np.isfinite(mesh.vertices)):
        raise MeshError(f"{what} {p} has non-finite vertices")
    if np.any(s != 1.0):
        mesh.apply_scale(np.broadcast_to(s, (3,)) if s.shape == (3,) else float(s))
    return mesh


def describe_size(extent) -> str:
    """``'0.2 x 0.2 x 0.2 m'`` for an extent ``(3,)`` in metres."""
    return " x ".join(f"{float(v):.3g}" for v in extent) + " m"


def check_size(extent, what: str, largest: float, smallest: float = 0.0,
               fix: str = "scale it by 0.001") -> None:
    """Refuse an extent ``(3,)`` (m) above ``largest`` or with an axis below ``smallest``,
    naming the likely unit mistake."""
    e = np.asarray(extent, dtype=float)
    if not np.all(np.isfinite(e)):
        raise MeshError(f"{what} has a non-finite size")
    if e.max() > largest:
        hint = (f"; is it in millimetres? ({fix})" if e.max() / 1000.0 <= largest
                else "; sizes are metres")
        raise MeshError(f"{what} is {describe_size(e)}, larger than the {largest:g} m limit"
                        f"{hint}")
    if e.min() < smallest:
        raise MeshError(f"{what} is {describe_size(e)}: thinner than {smallest * 1000:g} mm "
                        "(flat, or not in metres?)")
