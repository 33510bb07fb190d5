"""One way in to a reachability map: a ``.reach`` file, or a robot's map on a grid.

:func:`load_map` is the public entry point (``reachgrasp.load_map``); it reads a file with
:func:`~reachgrasp.reachability.storage.load` or takes the robot's map from the map cache
(:func:`~reachgrasp.reachability.cache.cached_map`, built once on first use).
"""

from __future__ import annotations

from pathlib import Path

from reachgrasp.errors import InputError
from reachgrasp.reachability.cache import cached_map
from reachgrasp.reachability.grid import GridSpec
from reachgrasp.reachability.storage import ReachabilityMap, load
from reachgrasp.robots.registry import Robot

__all__ = ["load_map"]


def load_map(source: str | Path | Robot, grid: str | dict | GridSpec | None = None,
             progress: bool = True) -> ReachabilityMap:
    """A reachability map: ``source`` is a ``.reach`` file, or a robot (a bundled name, a
    robot file or a loaded :class:`~reachgrasp.robots.registry.Robot`) whose map on ``grid``
    (a grid preset, grid file, mapping or :class:`GridSpec`; default: the robot's own grid)
    comes from the cache in ``$REACHGRASP_CACHE`` (default ``~/.cache/reachgrasp``), built
    once on first use. The map is in the robot's base frame (metres, radians).

    Example::

        import reachgrasp as rg
        from reachgrasp.reachability.storage import save

        rmap = rg.load_map("fetch", grid="test-coarse")   # a small grid: seconds to build
        rmap.n_reachable, rmap.spec.shape                 # reachable cells; cells per axis
        save(rmap, "fetch.reach")                         # as `reachgrasp reach build` writes
        rg.load_map("fetch.reach").n_reachable            # read back

    A bad file raises :class:`~reachgrasp.errors.FileFormatError`, an unknown robot or grid
    a :class:`~reachgrasp.errors.ReachgraspError`, each with a one-line message.
    """
    if isinstance(source, (str, Path)) and str(source).endswith(".reach"):
        if grid is not None:
            raise InputError("a grid is given with a robot, not with a .reach file")
        return load(source)
    return cached_map(source if isinstance(source, Robot) else str(source), grid,
                      progress=progress)
