"""The former name of the Ray pool of map builds, kept for old imports.

Map builds take any :class:`reachgrasp.executors.Pool`; on Ray that is
:class:`reachgrasp.executors.RayPool`, which ``RayExecutor`` now names::

    build_map(robot, spec, executor=RayPool(address="auto"))
"""

from __future__ import annotations

from reachgrasp.executors import RayPool

__all__ = ["RayExecutor"]

#: The old name of :class:`reachgrasp.executors.RayPool` (same arguments).
RayExecutor = RayPool
