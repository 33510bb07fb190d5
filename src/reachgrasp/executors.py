"""Task pools for independent jobs: in this process, or as Ray tasks on a local or remote cluster.

A pool maps ``fn`` over ``items`` and yields ``(index, result)`` as each task finishes. ``fn`` is
a module-level function or a picklable callable object (e.g. one that carries a robot model);
:class:`RayPool` ships it to the cluster once per map and unpickles it once per worker process,
so whatever it loads lazily (an IK solver, a prepared scene, compiled numba kernels) stays loaded
in that worker for all its tasks. Items and results must be picklable; arrays in the results
may be read-only views of Ray's object store. Ray is imported only
when a :class:`RayPool` maps something, so the package works without it.

Ray tasks ask for ``cpus_per_task`` CPUs each and run numba with that many threads; a task
whose worker process dies (killed, out of memory, node lost) is retried up to ``max_retries``
times. An exception raised by ``fn`` itself is not retried; it is raised in the driver
(a :class:`~reachgrasp.errors.ReachgraspError` as itself, anything else as a
:class:`~reachgrasp.errors.ClusterError`).
"""

from __future__ import annotations

import os
import shutil
import socket
import tempfile
import time
import uuid
from collections import OrderedDict
from collections.abc import Callable, Iterator, Sequence
from contextlib import contextmanager
from dataclasses import dataclass
from typing import Any, Protocol

from reachgrasp.errors import ClusterError, ReachgraspError

__all__ = ["Pool", "LocalPool", "RayPool", "TaskInfo", "ray_available"]


@dataclass
class TaskInfo:
    """Where and how long one task ran (wall seconds inside the worker process).

    ``fetch_seconds``: of ``seconds``, the time to fetch and unpickle the mapped function
    (imports included), on the first task of the map in each worker process; 0 later.
    """

    index: int
    pid: int
    node: str
    seconds: float
    fetch_seconds: float
    first_in_worker: bool


class Pool(Protocol):
    """Maps ``fn`` over ``items``; yields ``(index, fn(items[index]))`` in completion order."""

    def imap_unordered(self, fn: Callable[[Any], Any], items: Sequence[Any]
                       ) -> Iterator[tuple[int, Any]]: ...


class LocalPool:
    """Every task in this process, one after another, in order. With ``threads``, numba runs
    that many threads during the map (clamped to 1 .. ``NUMBA_NUM_THREADS``, the previous
    count restored after); None leaves numba's thread count as it is."""

    def __init__(self, threads: int | None = None) -> None:
        self.threads = threads

    def imap_unordered(self, fn, items):
        if self.threads is None:
            for i, x in enumerate(items):
                yield i, fn(x)
            return
        import numba

        n = getattr(numba.config, "NUMBA_NUM_THREADS")  # noqa: B009 (untyped config)
        prev = numba.get_num_threads()
        numba.set_num_threads(max(1, min(int(self.threads), n)))
        try:
            for i, x in enumerate(items):
                yield i, fn(x)
        finally:
            numba.set_num_threads(prev)


def ray_available() -> bool:
    try:
        import ray  # noqa: F401
    except ImportError:
        return False
    return True


def _import_ray():
    try:
        import ray
    except ImportError:
        raise ClusterError("the Ray executor needs Ray: pip install 'reachgrasp[ray]'") from None
    return ray


def _probe(address: str, timeout: float = 5.0) -> None:
    """Fail fast when ``HOST:PORT`` / ``ray://HOST:PORT`` accepts no connection (``ray.init``
    itself keeps retrying for minutes); other forms (``auto``) are left to Ray."""
    host, _, port = address.split("://", 1)[-1].rpartition(":")
    if not host or not port.isdigit():
        return
    try:
        with socket.create_connection((host.strip("[]"), int(port)), timeout=timeout):
            pass
    except OSError as exc:
        raise ClusterError(f"cannot connect to Ray at '{address}': "
                           f"{exc.strerror or type(exc).__name__}") from None


# ---- worker side: one unpickled fn per map and worker process ------------------------------

_FNS: OrderedDict[str, Callable] = OrderedDict()
_KEEP = 4


def _run_task(key: str, holder: list, version: str, threads: int, index: int, item):
    """Ray task body: look up (or fetch and unpickle) the map's fn, run it on ``item``."""
    import reachgrasp

    t0 = time.perf_counter()
    cached = _FNS.get(key)
    first = cached is None
    if cached is None:
        if version != reachgrasp.__version__:
            raise ClusterError(f"a Ray worker runs reachgrasp {reachgrasp.__version__}, the "
                               f"driver {version}: install the same version on every node")
        import ray
        from ray import cloudpickle

        # unpickled here from bytes, so its arrays are this process's own, writable ones (a
        # zero-copy, read-only object-store array is another numba type: kernels cached by
        # the driver would not match and would compile again in every worker)
        cached = _FNS[key] = cloudpickle.loads(ray.get(holder[0]))
        while len(_FNS) > _KEEP:
            _FNS.popitem(last=False)
    fetch = time.perf_counter() - t0 if first else 0.0
    try:
        import numba

        n_max = getattr(numba.config, "NUMBA_NUM_THREADS")  # noqa: B009 (untyped config)
        numba.set_num_threads(max(1, min(threads, n_max)))
    except ImportError:
        pass
    out = cached(item)
    info = TaskInfo(index, os.getpid(), os.uname().nodename, time.perf_counter() - t0, fetch,
                    first)
    return out, info


class RayPool:
    """Tasks as Ray tasks.

    ``address`` None: start a local Ray instance (``num_cpus`` CPUs, default all cores, bound
    to 127.0.0.1, no dashboard, temporary directory removed afterwards) for each map and stop
    it when the map ends; but if this process is already connected to Ray (``ray.init`` was
    called), that connection is used and left open. ``"auto"`` (the cluster this node belongs
    to), ``"HOST:PORT"`` (a head node's GCS address) or ``"ray://HOST:PORT"`` (Ray Client):
    connect to an existing cluster and disconnect after the map.

    After a map, :attr:`tasks` holds one :class:`TaskInfo` per finished task,
    :attr:`init_seconds` the time ``ray.init`` took (0 when already connected) and
    :attr:`temp_dir` the local instance's temporary directory (None when connecting).
    When the consumer stops early (an exception, Ctrl-C), the tasks not yet finished are
    cancelled.
    """

    def __init__(self, address: str | None = None, num_cpus: int | None = None,
                 cpus_per_task: int = 1, max_retries: int = 3) -> None:
        self.address = address
        self.num_cpus = num_cpus
        self.cpus_per_task = int(cpus_per_task)
        self.max_retries = int(max_retries)
        self.tasks: list[TaskInfo] = []
        self.init_seconds = 0.0
        self.temp_dir: str | None = None

    @contextmanager
    def session(self):
        """Connected to Ray for the duration (see the class docstring for what it starts)."""
        ray = _import_ray()
        if ray.is_initialized():
            yield ray
            return
        tmp = None
        self.init_seconds, self.temp_dir = 0.0, None
        t0 = time.perf_counter()
        opts = dict(include_dashboard=False, log_to_driver=False, logging_level="WARNING")
        try:
            if self.address is None:
                tmp = self.temp_dir = tempfile.mkdtemp(prefix="rg-ray-", dir="/tmp")
                ray.init(address="local", num_cpus=self.num_cpus or os.cpu_count(),
                         _node_ip_address="127.0.0.1", _temp_dir=tmp, **opts)
            else:
                _probe(self.address)
                ray.init(address=self.address, **opts)
        except (ConnectionError, ValueError, RuntimeError) as exc:
            if tmp is not None:
                shutil.rmtree(tmp, ignore_errors=True)
            where = "start a local Ray instance" if self.address is None else \
                f"connect to Ray at '{self.address}'"
            msg = str(exc).strip().splitlines()[0] if str(exc).strip() else type(exc).__name__
            raise ClusterError(f"cannot {where}: {msg}") from None
        self.init_seconds = time.perf_counter() - t0
        try:
            yield ray
        finally:
            ray.shutdown()
            if tmp is not None:
                shutil.rmtree(tmp, ignore_errors=True)

    def imap_unordered(self, fn, items):
        import reachgrasp

        items = list(items)
        self.tasks = []
        if not items:
            return
        with self.session() as ray:
            remote = ray.remote(_run_task).options(num_cpus=self.cpus_per_task,
                                                    max_retries=self.max_retries)
            # pickled bytes, nested in a list: a worker fetches it only on a cache miss
            holder = [ray.put(ray.cloudpickle.dumps(fn))]
            key = uuid.uuid4().hex
            pending = {remote.remote(key, holder, reachgrasp.__version__, self.cpus_per_task,
                                     i, x): i for i, x in enumerate(items)}
            try:
                while pending:
                    ready, _ = ray.wait(list(pending), num_returns=1)
                    for ref in ready:
                        pending.pop(ref)
                        out, info = _get(ray, ref)
                        self.tasks.append(info)
                        yield info.index, out
            finally:
                for ref in pending:
                    try:
                        ray.cancel(ref)  # not force: a running task's worker survives
                    except Exception:  # already finished or its worker gone
                        pass


def _get(ray, ref):
    """``ray.get`` with task failures turned into one-line project errors."""
    try:
        return ray.get(ref)
    except ray.exceptions.RayTaskError as exc:
        cause = exc.cause if isinstance(getattr(exc, "cause", None), BaseException) else exc
        if isinstance(cause, ReachgraspError):
            raise cause from None
        first = str(cause).strip().splitlines()[-1] if str(cause).strip() else ""
        raise ClusterError(f"a Ray task failed: {type(cause).__name__}: {first}") from None
    except ray.exceptions.RayError as exc:
        first = str(exc).strip().splitlines()[0] if str(exc).strip() else ""
        raise ClusterError(f"a Ray task failed: {type(exc).__name__}: {first}") from None
