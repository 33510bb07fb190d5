"""The service's front door, an ASGI middleware run before any route.

In order, for every HTTP request: the ``Host`` header must name an allowed host (a page
served from another name that resolves to this machine, DNS rebinding, is refused); an
``Origin`` header, which browsers send on cross-site requests, must be this server's own
origin or an allowed one; ``Authorization: Bearer TOKEN`` must carry the token (compared in
constant time); a request with a body must say ``Content-Type: application/json`` (a form or
``text/plain`` POST, which browsers send cross-site without asking, is refused); and the
body is read here, at most :attr:`ServiceLimits.max_body_bytes`, before the route sees it.
Every refusal is a JSON ``{"error": one line}`` that tells nothing about the server's files.
"""

from __future__ import annotations

import hmac
import json
from collections.abc import Awaitable, Callable, MutableMapping
from typing import Any

from reachgrasp.service.limits import Access, ServiceLimits

__all__ = ["Guard", "host_name"]

Scope = MutableMapping[str, Any]
Message = MutableMapping[str, Any]
Receive = Callable[[], Awaitable[Message]]
Send = Callable[[Message], Awaitable[None]]


def host_name(value: str) -> str:
    """The name of a ``Host`` header value, without its port, lower case (``[::1]:80`` ->
    ``::1``)."""
    v = value.strip().lower()
    if v.startswith("["):
        return v[1:v.find("]")] if "]" in v else v
    if v.count(":") == 1:
        return v.split(":", 1)[0]
    return v


async def _refuse(send: Send, status: int, msg: str, extra: list | None = None) -> None:
    body = json.dumps({"error": msg}).encode()
    headers = [(b"content-type", b"application/json"),
               (b"content-length", str(len(body)).encode()), *(extra or [])]
    await send({"type": "http.response.start", "status": status, "headers": headers})
    await send({"type": "http.response.body", "body": body})


class Guard:
    """Host, Origin, token, content-type and body-size checks in front of ``app``."""

    def __init__(self, app, access: Access, limits: ServiceLimits,
                 bind_host: str | None = None) -> None:
        self.app = app
        self.limits = limits
        self._token = None if access.token is None else access.token.encode()
        hosts = {h.lower() for h in access.allowed_hosts}
        if bind_host and bind_host not in ("0.0.0.0", "::", ""):  # noqa: S104
            hosts.add(bind_host.lower())
        self._hosts = frozenset(hosts)
        self._origins = frozenset(o.rstrip("/").lower() for o in access.allowed_origins)

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] != "http":
            return await self.app(scope, receive, send)
        host = origin = auth = ctype = length = chunked = None
        for k, v in scope["headers"]:
            if k == b"host":
                host = v
            elif k == b"origin":
                origin = v
            elif k == b"authorization":
                auth = v
            elif k == b"content-type":
                ctype = v
            elif k == b"content-length":
                length = v
            elif k == b"transfer-encoding":
                chunked = v
        try:
            hname = host_name(host.decode("latin-1")) if host else ""
        except UnicodeDecodeError:  # pragma: no cover - latin-1 decodes every byte
            hname = ""
        if hname not in self._hosts:
            return await _refuse(send, 403, "host not allowed (start the server with "
                                            "--allow-host NAME to accept it)")
        if origin is not None:
            o = origin.decode("latin-1").rstrip("/").lower()
            own = ("http://" + host.decode("latin-1").lower()) if host else ""
            if o != own and o not in self._origins:
                return await _refuse(send, 403, "cross-origin request refused")
        if self._token is not None:
            given = auth[7:].strip() if auth is not None and auth[:7].lower() == b"bearer " \
                else b""
            if not hmac.compare_digest(given, self._token):
                return await _refuse(send, 401, "authentication required: send "
                                                "'Authorization: Bearer TOKEN'",
                                     [(b"www-authenticate", b"Bearer")])
        n = 0
        if length is not None:
            try:
                n = int(length)
            except ValueError:
                return await _refuse(send, 400, "bad Content-Length")
            if n < 0:
                return await _refuse(send, 400, "bad Content-Length")
            if n > self.limits.max_body_bytes:
                return await _refuse(send, 413, f"request body of {n:,} bytes is above the "
                                                f"limit {self.limits.max_body_bytes:,}")
        has_body = n > 0 or chunked is not None
        if has_body:
            ct = (ctype or b"").split(b";", 1)[0].strip().lower()
            if ct != b"application/json":
                return await _refuse(send, 415, "the request body must be application/json")
            body = await self._read(receive)
            if body is None:
                return await _refuse(send, 413, "request body is above the limit "
                                                f"{self.limits.max_body_bytes:,} bytes")
            replay = [{"type": "http.request", "body": body, "more_body": False}]

            async def replayed() -> Message:
                return replay.pop() if replay else await receive()
            return await self.app(scope, replayed, send)
        return await self.app(scope, receive, send)

    async def _read(self, receive: Receive) -> bytes | None:
        """The whole body, or None once it passes the limit (nothing more is kept)."""
        parts: list[bytes] = []
        size = 0
        while True:
            msg = await receive()
            if msg["type"] != "http.request":
                return b"".join(parts)  # disconnected: the route sees a short body
            chunk = msg.get("body", b"")
            size += len(chunk)
            if size > self.limits.max_body_bytes:
                return None
            parts.append(chunk)
            if not msg.get("more_body", False):
                return b"".join(parts)
