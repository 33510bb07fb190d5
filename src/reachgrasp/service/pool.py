"""A bounded pool of planning workers: one per core, a fixed number of requests waiting.

:meth:`PlanningPool.submit` runs a blocking function on a worker thread (the planner's kernels
release the GIL) and returns an awaitable. When ``workers + queue`` requests are already in
flight it raises :class:`Saturated` at once instead of queueing without bound; the service
answers that with 503.
"""

from __future__ import annotations

import asyncio
import os
import threading
import time
from collections.abc import Callable
from concurrent.futures import ThreadPoolExecutor
from typing import Any

from reachgrasp.cancel import CancelToken, cancel_scope

__all__ = ["PlanningPool", "Saturated"]


class Saturated(Exception):
    """Every worker is busy and the queue is full."""


class PlanningPool:
    """``workers`` threads (default: one per core) and room for ``queue`` waiting requests."""

    def __init__(self, workers: int | None = None, queue: int | None = None) -> None:
        self.workers = max(1, int(workers or os.cpu_count() or 1))
        self.queue = max(0, int(2 * self.workers if queue is None else queue))
        self._ex = ThreadPoolExecutor(self.workers, thread_name_prefix="reachgrasp-plan")
        self._lock = threading.Lock()
        self._in_flight = 0

    @property
    def capacity(self) -> int:
        return self.workers + self.queue

    @property
    def in_flight(self) -> int:
        return self._in_flight

    async def submit(self, fn: Callable[[], Any], token: CancelToken | None = None
                     ) -> tuple[Any, float]:
        """Run ``fn`` on a worker (inside ``token``'s :func:`~reachgrasp.cancel.cancel_scope`
        if given: a cancelled token stops it at its next cancel point, and one cancelled
        while it waits in the queue never starts it); returns ``(result, seconds waited in
        the queue)``."""
        with self._lock:
            if self._in_flight >= self.capacity:
                raise Saturated(f"busy: {self._in_flight} requests in flight "
                                f"(limit {self.capacity})")
            self._in_flight += 1
        t0 = time.perf_counter()
        waited = [0.0]

        def run() -> Any:
            waited[0] = time.perf_counter() - t0
            if token is None:
                return fn()
            token.check()
            with cancel_scope(token):
                return fn()

        try:
            res = await asyncio.get_running_loop().run_in_executor(self._ex, run)
        finally:
            with self._lock:
                self._in_flight -= 1
        return res, waited[0]

    def shutdown(self) -> None:
        self._ex.shutdown(wait=True, cancel_futures=True)
