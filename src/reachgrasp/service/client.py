"""A minimal client of the planning service (standard library only, so it starts fast).

The token travels as ``Authorization: Bearer TOKEN``: given, else the first line of the file
``$REACHGRASP_TOKEN_FILE``, else ``$REACHGRASP_TOKEN`` (:func:`client_token`).
"""

from __future__ import annotations

import json
import os
import urllib.error
import urllib.request

from reachgrasp.errors import InputError, ReachgraspError

__all__ = ["ServiceError", "request", "client_token", "TOKEN_ENV", "TOKEN_FILE_ENV"]

#: environment variables a client reads its token from (the file first)
TOKEN_FILE_ENV = "REACHGRASP_TOKEN_FILE"
TOKEN_ENV = "REACHGRASP_TOKEN"


class ServiceError(ReachgraspError):
    """The service answered with an error status (the message is its one-line reason)."""

    def __init__(self, status: int, message: str) -> None:
        super().__init__(f"server answered {status}: {message}")
        self.status = status


def client_token(token_file: str | None = None) -> str | None:
    """The token from ``token_file`` (its first line), else from the environment (see the
    module docstring), else None."""
    path = token_file or os.environ.get(TOKEN_FILE_ENV)
    if path:
        try:
            with open(path, encoding="utf-8") as fh:
                tok = fh.readline(4096).strip()
        except (OSError, UnicodeDecodeError) as exc:
            raise InputError(f"cannot read the token file {path}: "
                             f"{getattr(exc, 'strerror', None) or type(exc).__name__}"
                             ) from None
        if not tok:
            raise InputError(f"the token file {path} is empty")
        return tok
    return os.environ.get(TOKEN_ENV) or None


def request(url: str, path: str, body: dict | None = None, method: str | None = None,
            timeout: float = 600.0, token: str | None = None) -> dict:
    """Send one JSON request to ``url`` + ``path`` (with ``token``, default
    :func:`client_token`); returns the decoded JSON answer."""
    if not url.startswith(("http://", "https://")):
        raise InputError(f"server URL must start with http:// or https://, got '{url}'")
    data = None if body is None else json.dumps(body).encode()
    headers = {"Content-Type": "application/json"}
    tok = token if token is not None else client_token()
    if tok:
        headers["Authorization"] = f"Bearer {tok}"
    req = urllib.request.Request(url.rstrip("/") + path, data=data, method=method or (
        "GET" if body is None else "POST"), headers=headers)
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
