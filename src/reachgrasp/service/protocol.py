"""uvicorn's HTTP/1.1 protocol (h11) with a request timeout and a connection cap.

uvicorn drops a connection that stays idle after a response (``timeout_keep_alive``) but
waits forever for a new connection's first request, or for a request sent a byte at a time.
:func:`guarded_protocol` makes a protocol class that

* closes a connection that has not sent a whole request (line, headers and body) within
  ``request_timeout`` seconds of its first byte, or of connecting;
* keeps at most ``max_connections`` open: a new one beyond that closes the oldest
  connection with no request in progress (the new one itself when every one is busy), so
  that idle sockets can never use up the process's file descriptors.
"""

from __future__ import annotations

import asyncio
from collections import OrderedDict

from uvicorn.protocols.http.h11_impl import H11Protocol

__all__ = ["guarded_protocol"]


def guarded_protocol(request_timeout: float, max_connections: int) -> type[H11Protocol]:
    """A :class:`H11Protocol` subclass with these limits (one per server)."""
    class Guarded(H11Protocol):
        _read_timer: asyncio.TimerHandle | None = None

        def _busy(self) -> bool:
            c = self.cycle
            return c is not None and not c.response_complete

        def _arm(self) -> None:
            if self._read_timer is None:
                self._read_timer = self.loop.call_later(request_timeout, self._read_timeout)

        def _disarm(self) -> None:
            if self._read_timer is not None:
                self._read_timer.cancel()
                self._read_timer = None

        def _read_timeout(self) -> None:
            self._read_timer = None
            c = self.cycle
            if c is not None and not c.response_complete and not c.more_body:
                return  # the request is read; it is being answered
            self.transport.close()

        def connection_made(self, transport) -> None:  # type: ignore[override]
            super().connection_made(transport)
            order[self] = None
            if len(order) > max_connections:
                victim = next((p for p in order if p is not self and not p._busy()), self)
                order.pop(victim, None)
                victim.transport.close()
                if victim is self:
                    return
            self._arm()

        def data_received(self, data: bytes) -> None:
            if not self._busy():
                self._arm()  # a new request starts: it has request_timeout to arrive
            super().data_received(data)
            c = self.cycle
            if c is not None and not c.response_complete and not c.more_body:
                self._disarm()

        def connection_lost(self, exc: Exception | None) -> None:
            order.pop(self, None)
            self._disarm()
            super().connection_lost(exc)

    # open connections, oldest first (a linked list: removing the oldest is O(1), where a
    # plain dict's iteration would skip every slot removed before it)
    order: OrderedDict[Guarded, None] = OrderedDict()
    return Guarded
