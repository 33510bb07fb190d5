"""Running the service: load once, warm up, serve with uvicorn on 127.0.0.1 by default.

:func:`make_service` puts the :class:`~reachgrasp.service.guard.Guard` (token, Host,
Origin, content type, body size) in front of the app; :func:`uvicorn_config` gives uvicorn
the connection limits of :class:`~reachgrasp.service.limits.ServiceLimits` (request and
keep-alive timeouts, header size, connection cap: :mod:`reachgrasp.service.protocol`).

:func:`make_service` loads the robot's scene resources and plans one short warm-up request
with the requests' default selection (``useful``), so that its kernels are compiled (or
loaded from the cache) before the first client arrives.
numba's parallel kernels are called from several worker threads at once, which needs a
thread-safe threading layer (OpenMP or TBB); with numba's own ``workqueue`` layer the pool
falls back to one worker.
"""

from __future__ import annotations

import logging
import secrets
from collections.abc import Iterable
from pathlib import Path

from reachgrasp.errors import InputError
from reachgrasp.service.app import create_app
from reachgrasp.service.files import FileAccess
from reachgrasp.service.guard import Guard
from reachgrasp.service.limits import Access, ServiceLimits
from reachgrasp.service.pool import PlanningPool
from reachgrasp.service.state import ServiceState

__all__ = ["make_service", "serve", "Background", "read_token", "uvicorn_config",
           "raise_fd_limit", "new_token"]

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


def new_token() -> str:
    """A fresh random token (256 bits, URL-safe text)."""
    return secrets.token_urlsafe(32)


def read_token(path: str | Path) -> str:
    """The token in the first line of ``path`` (surrounding blanks dropped)."""
    try:
        with open(path, encoding="utf-8") as fh:
            line = fh.readline(4096).strip()
    except (OSError, UnicodeDecodeError) as exc:
        raise InputError(f"cannot read the token file {path}: "
                         f"{getattr(exc, 'strerror', None) or type(exc).__name__}") from None
    if len(line) < 16:
        raise InputError(f"the token file {path} must hold a token of at least 16 "
                         "characters on its first line")
    return line


def make_service(robot: str, workers: int | None = None, queue: int | None = None,
                 warm: bool = True, *, token: str | None = None, auth: bool = True,
                 data_dirs: Iterable[str | Path] = (), limits: ServiceLimits | None = None,
                 allowed_hosts: Iterable[str] = (), allowed_origins: Iterable[str] = (),
                 bind_host: str | None = None):
    """The guarded ASGI app for ``robot`` and its pool, warmed up (see module docstring).

    ``auth``: requests need ``Authorization: Bearer TOKEN`` (``token``, default a fresh one:
    the app's ``token`` attribute); ``data_dirs`` are the folders besides the bundled data
    and the cache that requests may name files in; ``allowed_hosts`` the ``Host`` names
    accepted besides the loopback names and ``bind_host``."""
    from reachgrasp.robots.registry import BUNDLED

    if robot not in BUNDLED:
        raise InputError(f"unknown robot '{robot}' (bundled: {', '.join(BUNDLED)})")
    if workers is not None and workers < 1:
        raise InputError("workers must be at least 1")
    if queue is not None and queue < 0:
        raise InputError("queue must not be negative")
    limits = limits or ServiceLimits()
    access = Access(token=(token or new_token()) if auth else None,
                    allowed_hosts=("127.0.0.1", "localhost", "::1", *allowed_hosts),
                    allowed_origins=tuple(allowed_origins))
    files = FileAccess(data_dirs)
    if not _thread_safe_numba(robot) and (workers is None or workers > 1):
        log.warning("numba has no thread-safe threading layer: one planning worker")
        workers = 1
    state = ServiceState(robot, files, limits)
    pool = PlanningPool(workers, queue)
    if warm and robot in WARM_SCENES:
        from reachgrasp.workspace.planning import plan_scene

        _, ps = state.get(WARM_SCENES[robot])
        plan_scene(ps, steps=200)  # the default selection of a request
    app = Guard(create_app(state, pool, limits), access, limits, bind_host)
    app.token = access.token  # type: ignore[attr-defined]
    app.state = state  # type: ignore[attr-defined]
    return app, pool


def raise_fd_limit(want: int) -> int:
    """Raise this process's soft limit of open files towards ``want`` (at most the hard
    limit); returns the soft limit now in force."""
    try:
        import resource
    except ImportError:  # pragma: no cover - not POSIX
        return want
    soft, hard = resource.getrlimit(resource.RLIMIT_NOFILE)
    target = want if hard == resource.RLIM_INFINITY else min(want, hard)
    if soft != resource.RLIM_INFINITY and soft < target:
        resource.setrlimit(resource.RLIMIT_NOFILE, (target, hard))
        soft = target
    return soft


def uvicorn_config(app, host: str, port: int, limits: ServiceLimits | None = None):
    """uvicorn's configuration of the service: the limits' timeouts, header size and
    connection cap, no access log."""
    import uvicorn

    from reachgrasp.service.protocol import guarded_protocol

    limits = limits or ServiceLimits()
    raise_fd_limit(limits.max_connections + 256)
    return uvicorn.Config(app, host=host, port=port, log_level="warning", access_log=False,
                          lifespan="on", timeout_keep_alive=int(max(1, limits.keep_alive_s)),
                          h11_max_incomplete_event_size=limits.max_header_bytes,
                          http=guarded_protocol(limits.request_timeout_s,
                                                limits.max_connections),
                          backlog=4096, server_header=False)


def serve(robot: str, host: str = "127.0.0.1", port: int = 8642, workers: int | None = None,
          queue: int | None = None, **options) -> None:
    """Serve until interrupted (``options``: those of :func:`make_service`)."""
    from reachgrasp.optional import require

    uvicorn = require("uvicorn", "the planning service")
    app, pool = make_service(robot, workers, queue, bind_host=host, **options)
    log.info("reachgrasp serve: %s on http://%s:%d (%d workers, queue %d)", robot, host, port,
             pool.workers, pool.queue)
    uvicorn.Server(uvicorn_config(app, host, port, app.limits)).run()


class Background:
    """A service running in a background thread (tests, benchmarks): ``url``, ``token``;
    ``stop()``."""

    def __init__(self, app, host: str = "127.0.0.1", port: int = 0,
                 limits: ServiceLimits | None = None) -> None:
        import threading
        import time

        import uvicorn

        self.token = getattr(app, "token", None)
        self._server = uvicorn.Server(uvicorn_config(app, host, port,
                                                     limits or getattr(app, "limits", None)))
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
