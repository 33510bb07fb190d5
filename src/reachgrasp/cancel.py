"""Cooperative cancellation of long work (a plan), e.g. when a service client goes away.

A :class:`CancelToken` is a one-element int64 array that another thread sets; long loops
read it at their cancel points (the compiled annealing chain every 1024 attempts, the planner
between rounds and candidate chunks) and stop. :func:`cancel_scope` makes a token the
current one of the calling thread, so code below it finds it with :func:`current_token`
without an extra argument through every layer.
"""

from __future__ import annotations

import contextlib
import threading
from collections.abc import Iterator

import numpy as np

from reachgrasp.errors import ReachgraspError

__all__ = ["Cancelled", "CancelToken", "cancel_scope", "current_token", "check_cancelled"]


class Cancelled(ReachgraspError):
    """The work was cancelled (its client disconnected, or its deadline passed)."""


class CancelToken:
    """A stop flag shared between threads: :meth:`cancel` sets it, :meth:`check` raises."""

    def __init__(self) -> None:
        #: ``flag[0] != 0`` once cancelled; compiled loops read it directly
        self.flag = np.zeros(1, dtype=np.int64)
        self.reason = ""

    def cancel(self, reason: str = "cancelled") -> None:
        if not self.flag[0]:
            self.reason = reason
            self.flag[0] = 1

    @property
    def cancelled(self) -> bool:
        return bool(self.flag[0])

    def check(self) -> None:
        """Raise :class:`Cancelled` if the token was cancelled."""
        if self.flag[0]:
            raise Cancelled(self.reason or "cancelled")


_local = threading.local()


def current_token() -> CancelToken | None:
    """The token of the innermost :func:`cancel_scope` of this thread (None outside one)."""
    return getattr(_local, "token", None)


@contextlib.contextmanager
def cancel_scope(token: CancelToken) -> Iterator[CancelToken]:
    """Make ``token`` this thread's current token for the block."""
    prev = current_token()
    _local.token = token
    try:
        yield token
    finally:
        _local.token = prev


def check_cancelled() -> None:
    """Raise :class:`Cancelled` if this thread's current token was cancelled."""
    tok = current_token()
    if tok is not None:
        tok.check()
