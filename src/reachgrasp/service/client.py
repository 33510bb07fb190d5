"""A minimal client of the planning service (standard library only, so it starts fast)."""

from __future__ import annotations

import json
import urllib.error
import urllib.request

from reachgrasp.errors import InputError, ReachgraspError

__all__ = ["ServiceError", "request"]


class ServiceError(ReachgraspError):
    """The service answered with an error status (the message is its one-line reason)."""

    def __init__(self, status: int, message: str) -> None:
        super().__init__(f"server answered {status}: {message}")
        self.status = status


def request(url: str, path: str, body: dict | None = None, method: str | None = None,
            timeout: float = 600.0) -> dict:
    """Send one JSON request to ``url`` + ``path``; returns the decoded JSON answer."""
    if not url.startswith(("http://", "https://")):
        raise InputError(f"server URL must start with http:// or https://, got '{url}'")
    data = None if body is None else json.dumps(body).encode()
    req = urllib.request.Request(url.rstrip("/") + path, data=data, method=method or (
        "GET" if body is None else "POST"), headers={"Content-Type": "application/json"})
    try:
        with urllib.request.urlopen(req, timeout=timeout) as r:
            return json.loads(r.read())
    except urllib.error.HTTPError as exc:
        try:
            msg = json.loads(exc.read()).get("error", exc.reason)
        except (json.JSONDecodeError, AttributeError):
            msg = str(exc.reason)
        raise ServiceError(exc.code, str(msg)) from None
    except (urllib.error.URLError, OSError) as exc:
        reason = getattr(exc, "reason", exc)
        raise ReachgraspError(f"cannot reach the server at {url}: {reason}") from None
