"""Output paths of the commands, checked before any work (a wrong ``-o`` fails in the first
second, not after a build or a whole plan)."""

from __future__ import annotations

from pathlib import Path

from reachgrasp.errors import InputError
from reachgrasp.fileio import check_output

__all__ = ["check_outputs", "check_picture"]


def check_outputs(*paths: str | Path | None, what: str = "output") -> None:
    """:func:`reachgrasp.fileio.check_output` for every path that is not None; two equal
    paths are refused (one would overwrite the other)."""
    given = [check_output(p, what) for p in paths if p is not None]
    resolved = [p.resolve() for p in given]
    if len(set(resolved)) < len(resolved):
        raise InputError("two outputs name the same file")


def check_picture(path: str | Path | None, what: str = "picture") -> None:
    """Refuse a picture path whose suffix matplotlib cannot write (then check it as an
    output)."""
    if path is None:
        return
    p = Path(path)
    from matplotlib.backend_bases import FigureCanvasBase

    formats = FigureCanvasBase.get_supported_filetypes()
    ext = p.suffix.lower().lstrip(".")
    if ext not in formats:
        raise InputError(f"{what} {p}: unknown picture format '{p.suffix}' (use one of "
                         f"{', '.join('.' + f for f in sorted(formats))})")
    check_output(path, what)
