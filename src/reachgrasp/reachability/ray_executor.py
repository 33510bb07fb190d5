"""Map build chunks as Ray tasks (a :class:`~reachgrasp.reachability.build.ChunkExecutor`).

Each chunk is one Ray task of one CPU. The build's :class:`~reachgrasp.reachability.build.ChunkTask`
(robot model, grid, seed, IK settings) goes to the object store once; every worker process
unpickles it once and builds its IK solver and numba kernels on its first chunk. Results come
back to the driver as tasks finish; the driver writes them to the chunk store
(``<output>.chunks/``), so an interrupted driver resumes from there. Chunk ``c`` uses the same
IK seed wherever it runs, so the map equals the local build's array for array, retries of
tasks whose worker died included.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Iterator

import numpy as np

from reachgrasp.executors import RayPool
from reachgrasp.reachability.build import ChunkResult

__all__ = ["RayExecutor"]


class RayExecutor:
    """Chunks on a Ray cluster; ``address`` and ``num_cpus`` as in
    :class:`~reachgrasp.executors.RayPool` (None: a local instance for the build)."""

    def __init__(self, address: str | None = None, num_cpus: int | None = None,
                 max_retries: int = 3) -> None:
        self.pool = RayPool(address=address, num_cpus=num_cpus, max_retries=max_retries)

    def run(self, fn: Callable[[int], ChunkResult], chunks: Iterable[int]
            ) -> Iterator[ChunkResult]:
        for _, r in self.pool.imap_unordered(fn, list(chunks)):
            # own copies: the object store's read-only buffers are released at once
            yield ChunkResult(r.chunk, np.array(r.reachable), np.array(r.q), r.seconds)
