"""``POST /base`` of the planning service: base placement for a scene with a free base.

Request (JSON; metres, radians)::

    {"scene": "room.yaml" or a scene mapping with frame: world and base: {region, yaw},
     "steps": 10000, "seed": 0, "best": 20, "restarts": 3,   # optional, as for POST /plan
     "grid_step": 0.05, "poses": 5}    # optional: base grid step (m), base poses kept

Response: the grasps.json of ``reachgrasp plan --scene`` on that scene: the grasps at the
chosen base (each with ``base_pose_world``, ``pose_world``, ``pose_base``, ``pose_robot``,
``q``, ``joint_names``), ``base_pose_world`` and ``base_poses`` (ranked, each with the
grasps it reaches), plus ``"service": {"queue_seconds", "seconds"}``. Bad input: 400 with
``{"error": "one line"}``, as every route.
"""

from __future__ import annotations

from collections.abc import Awaitable, Callable

from starlette.requests import Request
from starlette.responses import Response

from reachgrasp.errors import InputError
from reachgrasp.service.schema import parse_plan
from reachgrasp.service.state import ServiceState

__all__ = ["base_route"]

_OWN = {"grid_step", "poses"}


def _number(body: dict, key: str, default: float, lo: float, hi: float,
            integer: bool = False) -> float:
    v = body.get(key, default)
    kind, types = ("an integer", int) if integer else ("a number", (int, float))
    if isinstance(v, bool) or not isinstance(v, types) or not lo <= v <= hi:
        raise InputError(f"'{key}' must be {kind} in [{lo:g}, {hi:g}], got {repr(v)[:40]}")
    return float(v)


def base_work(state: ServiceState, body) -> dict:
    """Answer one ``POST /base`` body (see the module docstring)."""
    from reachgrasp.workspace.base_placement import PlacementConfig, place_base

    if not isinstance(body, dict):
        raise InputError("the request body must be a JSON object")
    req = parse_plan({k: v for k, v in body.items() if k not in _OWN}, state.limits)
    if req.select != "useful" or not req.embed or req.energy != "reachability":
        raise InputError("POST /base plans with the useful selection, the reachability "
                         "energy and the embedded map ('select', 'energy', 'embed' left out)")
    scene = state.load(req.scene)  # the allow-list, the robot and the map checked there
    if scene.base is None:
        raise InputError(f"scene '{scene.name}' has a fixed base: POST /base needs "
                         "'frame: world' and 'base: {region, yaw}' (use POST /plan)")
    cfg = PlacementConfig(step=_number(body, "grid_step", 0.05, 0.01, 1.0),
                          poses=int(_number(body, "poses", 5, 1, 50, integer=True)))
    return place_base(scene, cfg, planner=req.config).to_dict()


def base_route(state: ServiceState, run: Callable[[Request, Callable], Awaitable[Response]]
               ) -> Callable[[Request], Awaitable[Response]]:
    """The ``POST /base`` handler, answered through the app's ``run`` (its pool and error
    handling)."""
    async def route(request: Request) -> Response:
        return await run(request, lambda body: base_work(state, body))
    return route
