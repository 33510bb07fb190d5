"""The service's own limits and access settings, all configurable, with safe defaults.

Planner settings are checked by :class:`reachgrasp.grasping.planner.PlannerConfig` (one
validator for the CLI, the library and the service); these are the per-request budgets of a
server that stays up for hours next to a robot: body size, JSON depth, ``/rank`` length, the
annealing budget (``steps x (restarts + 1)``), deadlines, kept scenes, connections.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from reachgrasp.errors import InputError

__all__ = ["ServiceLimits", "Access"]


@dataclass(frozen=True)
class ServiceLimits:
    """Per-request and per-server budgets (bytes, seconds, counts)."""

    #: largest request body (bytes); larger gets 413 before it is read
    max_body_bytes: int = 1_000_000
    #: deepest JSON nesting of a body (arrays and objects); deeper gets 400
    max_json_depth: int = 32
    #: most grasps in one ``POST /rank``
    max_rank_grasps: int = 4000
    #: most annealing steps one ``POST /plan`` may ask for: ``steps x (restarts + 1)``
    max_step_budget: int = 2_000_000
    #: wall-clock deadline of one planning request (seconds, queue wait included)
    deadline_s: float = 120.0
    #: a plan, rank or scene request may build a missing reachability map (minutes of CPU,
    #: a write to the cache); off: it gets 409 naming ``reach build``
    allow_builds: bool = False
    #: kept scenes (``POST /scenes`` and scenes loaded by path): at most this many bytes of
    #: their own arrays, least recently used dropped first
    scene_bytes: int = 1_000_000_000
    #: and at most this many kept scenes
    max_scenes: int = 64
    #: largest scene file read from disk (bytes)
    max_scene_file_bytes: int = 1_000_000
    #: a connection must send a whole request (headers and body) within this (seconds)
    request_timeout_s: float = 10.0
    #: an idle keep-alive connection is closed after this (seconds)
    keep_alive_s: float = 5.0
    #: open connections at most; a new one beyond it closes the oldest idle one
    max_connections: int = 1000
    #: largest request head (request line and headers, bytes)
    max_header_bytes: int = 16_384

    def __post_init__(self) -> None:
        for name in ("max_body_bytes", "max_json_depth", "max_rank_grasps", "max_step_budget",
                     "scene_bytes", "max_scenes", "max_scene_file_bytes", "max_connections",
                     "max_header_bytes"):
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, int) or v < 1:
                raise InputError(f"service limit {name} must be a positive integer")
        for name in ("deadline_s", "request_timeout_s", "keep_alive_s"):
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not 0 < v < 1e7:
                raise InputError(f"service limit {name} must be a positive number of seconds")


@dataclass(frozen=True)
class Access:
    """Who may talk to the service: the bearer ``token`` (None: no authentication), the
    ``Host`` names accepted (DNS rebinding; the bind address is added), and the ``Origin``
    values accepted besides none (a browser page's origin)."""

    token: str | None
    allowed_hosts: tuple[str, ...] = ("127.0.0.1", "localhost", "::1")
    allowed_origins: tuple[str, ...] = field(default_factory=tuple)

    def __post_init__(self) -> None:
        if self.token is not None and len(self.token) < 16:
            raise InputError("the service token must be at least 16 characters")
