"""Running the service: load once, warm up, serve with uvicorn on 127.0.0.1 by default.

:func:`make_service` loads the robot's scene resources and plans one short warm-up request
with the requests' default selection (``useful``), so that its kernels are compiled (or
loaded from the cache) before the first client arrives.
numba's parallel kernels are called from several worker threads at once, which needs a
thread-safe threading layer (OpenMP or TBB); with numba's own ``workqueue`` layer the pool
falls back to one worker.
"""

from __future__ import annotations

import logging

from reachgrasp.errors import InputError
from reachgrasp.service.app import create_app
from reachgrasp.service.pool import PlanningPool
from reachgrasp.service.state import ServiceState

__all__ = ["make_service", "serve", "Background"]

log = logging.getLogger("reachgrasp.service")

#: a bundled scene per robot for the warm-up plan
WARM_SCENES = {"fetch": "fetch/crowded", "staubli_barrett": "staubli_barrett/crowded"}


def _thread_safe_numba(robot: str) -> bool:
    """Ask for a thread-safe numba threading layer (before any parallel kernel runs) and
    report whether one is in use."""
    import numba
    import numpy as np

    try:
        layer = numba.threading_layer()  # already chosen by an earlier parallel kernel
    except ValueError:
        setattr(numba.config, "THREADING_LAYER", "threadsafe")  # noqa: B010
        from reachgrasp.robots.kinematics import frame_poses
        from reachgrasp.robots.registry import load_robot

        m = load_robot(robot).model
        try:
            frame_poses(m, m.random_configurations(4, np.random.default_rng(0)))
        except ValueError:  # no thread-safe layer installed: fall back to the default
            setattr(numba.config, "THREADING_LAYER", "default")  # noqa: B010
            frame_poses(m, m.random_configurations(4, np.random.default_rng(0)))
        layer = numba.threading_layer()
    return layer in ("omp", "tbb")


def make_service(robot: str, workers: int | None = None, queue: int | None = None,
                 warm: bool = True):
    """The ASGI app for ``robot`` and its pool, warmed up (see module docstring)."""
    from reachgrasp.robots.registry import BUNDLED

    if robot not in BUNDLED:
        raise InputError(f"unknown robot '{robot}' (bundled: {', '.join(BUNDLED)})")
    if workers is not None and workers < 1:
        raise InputError("workers must be at least 1")
    if not _thread_safe_numba(robot) and (workers is None or workers > 1):
        log.warning("numba has no thread-safe threading layer: one planning worker")
        workers = 1
    state = ServiceState(robot)
    pool = PlanningPool(workers, queue)
    if warm and robot in WARM_SCENES:
        from reachgrasp.workspace.planning import plan_scene

        _, ps = state.get(WARM_SCENES[robot])
        plan_scene(ps, steps=200)  # the default selection of a request
    return create_app(state, pool), pool


def serve(robot: str, host: str = "127.0.0.1", port: int = 8642, workers: int | None = None,
          queue: int | None = None) -> None:
    """Serve until interrupted."""
    from reachgrasp.optional import require

    uvicorn = require("uvicorn", "the planning service")
    app, pool = make_service(robot, workers, queue)
    log.info("reachgrasp serve: %s on http://%s:%d (%d workers, queue %d)", robot, host, port,
             pool.workers, pool.queue)
    uvicorn.run(app, host=host, port=port, log_level="warning", access_log=False)


class Background:
    """A service running in a background thread (tests, benchmarks): ``url``; ``stop()``."""

    def __init__(self, app, host: str = "127.0.0.1", port: int = 0) -> None:
        import threading
        import time

        import uvicorn

        cfg = uvicorn.Config(app, host=host, port=port, log_level="warning", access_log=False,
                             lifespan="on")
        self._server = uvicorn.Server(cfg)
        self._thread = threading.Thread(target=self._server.run, daemon=True)
        self._thread.start()
        t0 = time.monotonic()
        while not self._server.started:
            if not self._thread.is_alive() or time.monotonic() - t0 > 60:
                raise RuntimeError("the service did not start")
            time.sleep(0.02)
        sock = self._server.servers[0].sockets[0]
        h, p = sock.getsockname()[:2]
        self.url = f"http://{h}:{p}"

    def stop(self) -> None:
        self._server.should_exit = True
        self._thread.join(timeout=30)
