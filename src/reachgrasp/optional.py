"""Optional dependencies: imported where they are used, with a one-line error naming the extra.

The planning core (maps, grasp planning, scenes) installs with ``pip install reachgrasp``;
the rest comes with an extra (``pip install 'reachgrasp[all]'`` for everything):

* ``physics``: MuJoCo and V-HACD (lift tests, ``execute``);
* ``motion``: OMPL (arm paths, ``execute``, ``plan --execute``);
* ``viewer``: viser (``view``, pictures, the demo's scene picture);
* ``service``: Starlette and uvicorn (``serve``);
* ``ray``: Ray (``--executor ray``).
"""

from __future__ import annotations

import importlib
from types import ModuleType

from reachgrasp.errors import ReachgraspError

__all__ = ["MissingDependency", "EXTRAS", "require"]

#: the extra that installs each optional top-level module
EXTRAS = {"mujoco": "physics", "vhacdx": "physics", "ompl": "motion", "viser": "viewer",
          "starlette": "service", "uvicorn": "service", "ray": "ray"}


class MissingDependency(ReachgraspError):
    """An optional package is not installed (the message names the extra that has it)."""


def require(module: str, what: str) -> ModuleType:
    """Import ``module`` (e.g. ``"ompl.base"``) for ``what`` (e.g. ``"motion planning"``), or
    raise :class:`MissingDependency` with the install command of its extra."""
    top = module.split(".")[0]
    try:
        importlib.import_module(top)
        return importlib.import_module(module)
    except ImportError as exc:
        if exc.name is not None and exc.name.split(".")[0] != top:
            raise  # the package is there but one of its own imports failed
        extra = EXTRAS.get(top, "all")
        raise MissingDependency(f"{what} needs the Python package '{top}', which is not "
                                f"installed: pip install 'reachgrasp[{extra}]'") from None
