"""Raw HTTP requests to a running service (tests of the service and its security)."""

from __future__ import annotations

import http.client
import json
from urllib.parse import urlsplit


class Client:
    """Raw requests to one server: ``call`` returns ``(status, decoded JSON or bytes)``."""

    def __init__(self, url: str, token: str | None) -> None:
        u = urlsplit(url)
        self.url, self.host, self.port, self.token = url, u.hostname, u.port, token

    def call(self, method: str, path: str, body=None, headers: dict | None = None,
             token: bool = True, timeout: float = 120.0):
        h = {}
        data = None
        if body is not None:
            data = body if isinstance(body, bytes) else json.dumps(body).encode()
            h["Content-Type"] = "application/json"
        if token and self.token:
            h["Authorization"] = f"Bearer {self.token}"
        h.update(headers or {})
        c = http.client.HTTPConnection(self.host, self.port, timeout=timeout)
        try:
            c.request(method, path, body=data, headers=h)
            r = c.getresponse()
            raw = r.read()
        finally:
            c.close()
        try:
            return r.status, json.loads(raw)
        except ValueError:
            return r.status, raw
