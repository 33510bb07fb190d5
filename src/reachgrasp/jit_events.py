"""Watching numba compile: which kernel, for which argument types, for how long.

numba announces every real compilation (not a load from its cache) as a ``numba:compile``
event; a kernel's event encloses those of the callees first compiled from it.
:class:`CompileRecorder` turns the events into :class:`Compilation` rows (wall seconds with
and without the callees); :class:`CompileProgress` shows them as a progress bar on stderr.
"""

from __future__ import annotations

import sys
import threading
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

from numba.core import event as ev

__all__ = ["Compilation", "CompileRecorder", "CompileProgress", "kernel_name",
           "report_compilations"]

_KIND = "numba:compile"


def kernel_name(dispatcher: Any) -> str:
    """``module.qualname`` of a dispatcher's Python function."""
    fn = getattr(dispatcher, "py_func", None)
    if fn is None:
        return repr(dispatcher)
    return f"{fn.__module__}.{fn.__qualname__}"


@dataclass
class Compilation:
    """One compiled specialisation: ``seconds`` is the wall time of its compilation
    including the callees first compiled from it, ``self_seconds`` without them;
    ``cpu_seconds`` and ``self_cpu_seconds`` the same in CPU time of the compiling thread."""

    name: str
    signature: str
    seconds: float
    self_seconds: float
    cpu_seconds: float = 0.0
    self_cpu_seconds: float = 0.0
    callees: list[str] = field(default_factory=list)
    depth: int = 0


class _Listener(ev.Listener):
    """Calls ``start(name, signature, depth)`` and ``end(...)`` around each compilation."""

    def __init__(self, start: Callable[[str, str, int], None] | None = None,
                 end: Callable[[str, str, int], None] | None = None) -> None:
        self._start, self._end = start, end
        self._depth = 0

    def on_start(self, event: ev.Event) -> None:
        if self._start is not None:
            self._start(*_describe(event), self._depth)
        self._depth += 1

    def on_end(self, event: ev.Event) -> None:
        self._depth -= 1
        if self._end is not None:
            self._end(*_describe(event), self._depth)


def _describe(event: ev.Event) -> tuple[str, str]:
    data = event.data or {}
    args = data.get("args") or ()
    return kernel_name(data.get("dispatcher")), "(" + ", ".join(str(a) for a in args) + ")"


class _Registered:
    """Register a listener for numba's compile events while the context is open."""

    _listener: _Listener

    def __enter__(self):
        ev.register(_KIND, self._listener)
        return self

    def __exit__(self, *exc) -> None:
        ev.unregister(_KIND, self._listener)


class CompileRecorder(_Registered):
    """Context manager collecting every compilation in this process into :attr:`rows`
    (in the order they finished)."""

    def __init__(self) -> None:
        self.rows: list[Compilation] = []
        #: per open compilation: [t0, cpu t0, child seconds, child cpu seconds, callees]
        self._stack: list[list[Any]] = []
        self._listener = _Listener(self._on_start, self._on_end)

    def _on_start(self, name: str, sig: str, depth: int) -> None:
        self._stack.append([time.perf_counter(), time.thread_time(), 0.0, 0.0, []])

    def _on_end(self, name: str, sig: str, depth: int) -> None:
        t0, c0, child, child_cpu, callees = self._stack.pop()
        seconds = time.perf_counter() - t0
        cpu = time.thread_time() - c0
        self.rows.append(Compilation(name, sig, seconds, seconds - child, cpu, cpu - child_cpu,
                                     callees, depth))
        if self._stack:
            parent = self._stack[-1]
            parent[2] += seconds
            parent[3] += cpu
            parent[4].append(name)


class CompileProgress(_Registered):
    """Context manager showing each kernel compiled meanwhile on a tqdm bar (stderr),
    opened at the first compilation only, so a run that loads every kernel from the cache
    prints nothing. ``total`` is the expected number of compilations, if known."""

    def __init__(self, desc: str = "compiling numba kernels", total: int | None = None,
                 file=None) -> None:
        self.desc, self.total, self.file = desc, total, file
        self.count = 0
        #: the kernels shown, in order
        self.names: list[str] = []
        self._bar: Any = None
        self._lock = threading.Lock()
        self._listener = _Listener(self._on_start, None)

    def _on_start(self, name: str, sig: str, depth: int) -> None:
        self.show(name)

    def show(self, name: str) -> None:
        """Count one compilation of ``name`` (also called for those reported by workers)."""
        with self._lock:
            if self._bar is None:
                from tqdm import tqdm

                total = self.total if self.total and self.total > self.count else None
                self._bar = tqdm(total=total, desc=self.desc, unit="kernel",
                                 file=self.file or sys.stderr, dynamic_ncols=True,
                                 mininterval=0.5, leave=True)
            self.count += 1
            self.names.append(name)
            if self._bar.total is not None and self.count > self._bar.total:
                self._bar.total = self.count
            self._bar.set_postfix_str(name.removeprefix("reachgrasp."), refresh=False)
            self._bar.update(1)

    def note(self, text: str) -> None:
        """A line above the bar (nothing while no kernel was compiled)."""
        with self._lock:
            if self._bar is not None:
                self._bar.write(text, file=self.file or sys.stderr)

    def __exit__(self, *exc) -> None:
        super().__exit__(*exc)
        with self._lock:
            if self._bar is not None:
                if self._bar.total is not None:
                    self._bar.total = self.count
                self._bar.set_postfix_str("done", refresh=False)
                self._bar.close()
                self._bar = None


def report_compilations(callback: Callable[[str], None]) -> None:
    """Call ``callback(kernel name)`` at the start of every compilation in this process
    from now on (a worker process reports to its parent this way)."""
    ev.register(_KIND, _Listener(lambda name, sig, depth: callback(name), None))
