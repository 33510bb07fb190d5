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

``DELETE /scenes/{id}`` forgets a kept scene.

Planner settings take their ranges from :data:`reachgrasp.grasping.limits.LIMITS` (the
CLI's); the server's own budget (:class:`~reachgrasp.service.limits.ServiceLimits`) caps
``steps x (restarts + 1)`` and the ``/rank`` length. Every 4x4 pose is checked by
:func:`reachgrasp.transforms.check_rigid`.

Errors: a bad request gets 400 (401 without the token, 403 for a refused host, origin or
file, 404 for an unknown scene id or obstacle, 409 for a map that is not built, 413 for a
body too large, 415 for a body that is not JSON) with ``{"error": "one line"}``; a saturated
server 503 with ``Retry-After``; a request past its deadline 504; a planner failure 500 with
``{"error": ...}``, and the server goes on serving.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from reachgrasp.errors import InputError
from reachgrasp.grasping.limits import check_int
from reachgrasp.grasping.planner import PlannerConfig
from reachgrasp.service.limits import ServiceLimits
from reachgrasp.transforms import MAX_TRANSLATION, check_finite, check_rigid, pose_from_xyz_rpy
from reachgrasp.workspace.planning import SELECTIONS, selection_defaults

__all__ = ["PlanRequest", "RankRequest", "SceneRequest", "parse_plan", "parse_rank",
           "parse_scene", "parse_pose", "plan_body", "CONFIG_FIELDS"]

#: request field -> :class:`PlannerConfig` field, for the planner settings a request may set
CONFIG_FIELDS = {"steps": "steps", "seed": "seed", "best": "best_size",
                 "candidates": "candidates", "restarts": "restarts",
                 "approach_retry": "approach_retry", "volume": "volume"}
_PLAN_KEYS = set(CONFIG_FIELDS) | {"scene", "select", "energy", "embed"}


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


def _bool(body: dict, key: str, default: bool) -> bool:
    v = body.get(key, default)
    if not isinstance(v, bool):
        raise InputError(f"'{key}' must be true or false, got {v!r}"[:120])
    return v


def parse_plan(body, limits: ServiceLimits | None = None) -> PlanRequest:
    """Validate a ``POST /plan`` body (see the module docstring) within ``limits``."""
    limits = limits or ServiceLimits()
    b = _mapping(body)
    unknown = set(b) - _PLAN_KEYS
    if unknown:
        raise InputError(f"unknown plan field(s): {', '.join(sorted(unknown))[:200]}")
    select = b.get("select", "useful")
    if select not in SELECTIONS:
        raise InputError(f"'select' must be one of {', '.join(SELECTIONS)}")
    kw = dict(selection_defaults(select))  # restarts / approach_retry left out take these
    for key, name in CONFIG_FIELDS.items():
        v = b.get(key)
        if v is None:
            continue
        kw[name] = (_bool(b, key, False) if name in ("approach_retry", "volume")
                    else check_int(name, v, f"'{key}'"))
    if "candidates" in kw or "best_size" in kw:
        kw["candidates"] = max(kw.get("candidates", 80), kw.get("best_size", 20))
    cfg = PlannerConfig(**kw)
    budget = cfg.steps * (cfg.restarts + 1) * cfg.chains
    if budget > limits.max_step_budget:
        raise InputError(f"'steps' x ('restarts' + 1) = {budget:,} is above this server's "
                         f"budget of {limits.max_step_budget:,} annealing steps per request")
    energy = b.get("energy", "reachability")
    if not isinstance(energy, str):
        raise InputError("'energy' must be an energy name")
    return PlanRequest(_scene(b), cfg, select, energy, _bool(b, "embed", True))


def plan_body(scene: str | dict, config: PlannerConfig, select: str = "useful",
              energy: str | None = None, embed: bool = True) -> dict:
    """The ``POST /plan`` body that :func:`parse_plan` reads back as ``config`` (the fields
    of :data:`CONFIG_FIELDS`)."""
    body: dict = {"scene": scene, "select": select, "embed": embed}
    for key, name in CONFIG_FIELDS.items():
        body[key] = getattr(config, name)
    if energy:
        body["energy"] = energy
    return body


def parse_rank(body, limits: ServiceLimits | None = None) -> RankRequest:
    """Validate a ``POST /rank`` body within ``limits`` (its length)."""
    limits = limits or ServiceLimits()
    b = _mapping(body)
    g = b.get("grasps")
    if not isinstance(g, list):
        raise InputError("'grasps' must be a list of grasps or 4x4 hand poses")
    if len(g) > limits.max_rank_grasps:
        raise InputError(f"'grasps' has {len(g):,} entries, above this server's limit of "
                         f"{limits.max_rank_grasps:,}")
    for i, x in enumerate(g):
        pose = x.get("pose_object") if isinstance(x, dict) else x
        if pose is not None:
            check_rigid(f"'grasps'[{i}] pose", pose, tol=1e-4)
    t = b.get("threshold", 0.0)
    if isinstance(t, bool) or not isinstance(t, (int, float)) or not np.isfinite(t):
        raise InputError("'threshold' must be a number")
    return RankRequest(_scene(b), g, _bool(b, "verify", False), float(t))


def parse_scene(body) -> SceneRequest:
    """Validate a ``POST /scenes`` body."""
    b = _mapping(body)
    sid = b.get("id")
    if sid is not None and (not isinstance(sid, str) or not sid or "/" in sid
                            or len(sid) > 128):
        raise InputError("'id' must be a non-empty string of at most 128 characters "
                         "without '/'")
    return SceneRequest(_scene(b), sid)


def parse_pose(body) -> np.ndarray:
    """A rigid pose from ``{"pose": 4x4}`` or ``{"xyz": [3], "rpy": [3]}`` (robot base
    frame, metres and radians), checked by :func:`check_rigid`."""
    b = _mapping(body)
    if "pose" in b:
        return check_rigid("'pose'", b["pose"])
    xyz = check_finite("'xyz'", b.get("xyz", [0, 0, 0]))
    rpy = check_finite("'rpy'", b.get("rpy", [0, 0, 0]))
    if xyz.shape != (3,) or rpy.shape != (3,):
        raise InputError("'xyz' and 'rpy' need 3 numbers each")
    if np.max(np.abs(xyz)) > MAX_TRANSLATION or np.max(np.abs(rpy)) > 1e3:
        raise InputError(f"'xyz' must be within +-{MAX_TRANSLATION:g} m and 'rpy' within "
                         "+-1000 rad")
    return pose_from_xyz_rpy(xyz, rpy)
