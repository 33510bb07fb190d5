"""Request and response schema of the planning service (JSON over HTTP; metres, radians).

``POST /plan`` -- plan grasps in a scene. Request::

    {"scene": "fetch/crowded",        # a scene id (POST /scenes), a bundled name or a path
     "steps": 10000, "seed": 0, "best": 20, "restarts": 3,      # optional planner settings
     "select": "useful",              # or "verified", "energy" (the paper's order)
     "volume": false,                 # also the wrench-hull volume (else null)
     "energy": "reachability",        # any registered energy name or alias
     "embed": true}                   # plan on the embedded (default) or the plain field

Response: exactly the grasps.json of ``reachgrasp plan --scene`` (run fields ``hand``,
``object``, ``seed``, ``steps``, ``seconds``, ..., ``scene``, ``robot``, ``selection``,
``arm_rule``; per grasp ``pose_object``, ``pose_world``, ``dofs``, ``joints``, ``energy``,
``epsilon``, ``volume``, ``contacts``, ``terms``, ``pose_robot``, ``sdf``, ``ik_reachable``,
``q``, ``joint_names``) plus ``"service": {"scene_id", "queue_seconds", "seconds"}``.

``POST /rank`` -- rank an existing grasp list: ``{"scene": ..., "grasps": [...] (grasps.json
entries or 4x4 hand poses in the object frame), "verify": false, "threshold": 0.0}``;
response ``{"grasps": [{"index", "sdf", "score", "kept", "ik_reachable", "q"}],
"fast_seconds", "verify_seconds"}`` (best first).

``POST /scenes`` -- prepare a scene and keep it: ``{"scene": NAME_OR_PATH or a scene
mapping as in a scene file, "id": optional}``; response ``{"id", "embed_seconds",
"obstacles"}``. ``GET /scenes`` lists them. Obstacles of a kept scene:
``POST /scenes/{id}/obstacles`` with a shape mapping (``{"type": "box", "name": "b",
"size": [...], "xyz": [...], "rpy": [...]}``) adds one, ``PUT /scenes/{id}/obstacles/{name}``
with ``{"xyz": [...], "rpy": [...]}`` or ``{"pose": 4x4}`` moves it, ``DELETE`` removes it;
each answers ``{"id", "cells_changed", "columns_recomputed", "seconds", "obstacles"}``.

``GET /health`` -- ``{"status": "ok", "robot", "workers", "queue", "in_flight"}``.

Errors: a bad request gets 400 (404 for an unknown scene id or obstacle) with
``{"error": "one line"}``; a saturated server 503 with ``Retry-After``; a planner failure
500 with ``{"error": ...}``, and the server goes on serving.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from reachgrasp.errors import InputError
from reachgrasp.grasping.planner import PlannerConfig
from reachgrasp.transforms import check_finite, pose_from_xyz_rpy
from reachgrasp.workspace.planning import SELECTIONS, selection_defaults

__all__ = ["PlanRequest", "RankRequest", "SceneRequest", "parse_plan", "parse_rank",
           "parse_scene", "parse_pose"]

_PLAN_KEYS = {"scene", "steps", "seed", "best", "restarts", "select", "energy", "embed",
              "candidates", "approach_retry", "volume"}
_MAX_STEPS = 1_000_000


@dataclass(frozen=True)
class PlanRequest:
    """A parsed ``POST /plan`` body."""

    scene: str | dict
    config: PlannerConfig
    select: str
    energy: str
    embed: bool


@dataclass(frozen=True)
class RankRequest:
    """A parsed ``POST /rank`` body."""

    scene: str | dict
    grasps: list
    verify: bool
    threshold: float


@dataclass(frozen=True)
class SceneRequest:
    """A parsed ``POST /scenes`` body."""

    scene: str | dict
    id: str | None


def _mapping(body) -> dict:
    if not isinstance(body, dict):
        raise InputError("the request body must be a JSON object")
    return body


def _scene(body: dict) -> str | dict:
    s = body.get("scene")
    if not isinstance(s, (str, dict)) or not s:
        raise InputError("'scene' is required: a scene id, a bundled scene name, a path or a "
                         "scene mapping")
    return s


def _int(body: dict, key: str, default: int, lo: int, hi: int) -> int:
    v = body.get(key, default)
    if isinstance(v, bool) or not isinstance(v, int) or not lo <= v <= hi:
        raise InputError(f"'{key}' must be an integer in [{lo}, {hi}], got {v!r}")
    return v


def _bool(body: dict, key: str, default: bool) -> bool:
    v = body.get(key, default)
    if not isinstance(v, bool):
        raise InputError(f"'{key}' must be true or false, got {v!r}")
    return v


def parse_plan(body) -> PlanRequest:
    """Validate a ``POST /plan`` body (see the module docstring)."""
    b = _mapping(body)
    unknown = set(b) - _PLAN_KEYS
    if unknown:
        raise InputError(f"unknown plan field(s): {', '.join(sorted(unknown))}")
    best = _int(b, "best", 20, 1, 1000)
    select = b.get("select", "useful")
    if select not in SELECTIONS:
        raise InputError(f"'select' must be one of {', '.join(SELECTIONS)}, got {select!r}")
    # restarts / approach_retry left out (or null) take the selection's defaults
    base = PlannerConfig(**selection_defaults(select))
    restarts = base.restarts if b.get("restarts") is None else _int(b, "restarts", 1, 0, 20)
    retry = (base.approach_retry if b.get("approach_retry") is None
             else _bool(b, "approach_retry", False))
    cfg = PlannerConfig(steps=_int(b, "steps", 10000, 1, _MAX_STEPS),
                        seed=_int(b, "seed", 0, 0, 2**31 - 1), best_size=best,
                        candidates=max(best, _int(b, "candidates", 80, 1, 4000)),
                        restarts=restarts, approach_retry=retry,
                        clear_fingers=base.clear_fingers, min_epsilon=base.min_epsilon,
                        volume=_bool(b, "volume", False))
    energy = b.get("energy", "reachability")
    if not isinstance(energy, str):
        raise InputError("'energy' must be an energy name")
    return PlanRequest(_scene(b), cfg, select, energy, _bool(b, "embed", True))


def parse_rank(body) -> RankRequest:
    """Validate a ``POST /rank`` body."""
    b = _mapping(body)
    g = b.get("grasps")
    if not isinstance(g, list):
        raise InputError("'grasps' must be a list of grasps or 4x4 hand poses")
    t = b.get("threshold", 0.0)
    if isinstance(t, bool) or not isinstance(t, (int, float)) or not np.isfinite(t):
        raise InputError("'threshold' must be a number")
    return RankRequest(_scene(b), g, _bool(b, "verify", False), float(t))


def parse_scene(body) -> SceneRequest:
    """Validate a ``POST /scenes`` body."""
    b = _mapping(body)
    sid = b.get("id")
    if sid is not None and (not isinstance(sid, str) or not sid or "/" in sid):
        raise InputError("'id' must be a non-empty string without '/'")
    return SceneRequest(_scene(b), sid)


def parse_pose(body) -> np.ndarray:
    """A pose from ``{"pose": 4x4}`` or ``{"xyz": [3], "rpy": [3]}`` (robot base frame)."""
    b = _mapping(body)
    if "pose" in b:
        T = check_finite("pose", b["pose"])
        if T.shape != (4, 4):
            raise InputError("'pose' must be a 4x4 matrix")
        return T
    xyz = check_finite("xyz", b.get("xyz", [0, 0, 0]))
    rpy = check_finite("rpy", b.get("rpy", [0, 0, 0]))
    if xyz.shape != (3,) or rpy.shape != (3,):
        raise InputError("'xyz' and 'rpy' need 3 numbers each")
    return pose_from_xyz_rpy(xyz, rpy)
