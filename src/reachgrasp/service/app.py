"""The HTTP application (Starlette, ASGI): routes, status codes, error bodies.

Schema: :mod:`reachgrasp.service.schema`. Every planning, ranking and scene request runs on
the :class:`~reachgrasp.service.pool.PlanningPool`; the event loop only parses and answers.
"""

from __future__ import annotations

import contextlib
import json
import logging
import time
import traceback
from typing import Any

from starlette.applications import Starlette
from starlette.requests import Request
from starlette.responses import JSONResponse, Response
from starlette.routing import Route

from reachgrasp.errors import InputError, ReachgraspError
from reachgrasp.fileio import jsonable
from reachgrasp.geometry.shapes import shape_from_dict
from reachgrasp.service.base_route import base_route
from reachgrasp.service.pool import PlanningPool, Saturated
from reachgrasp.service.schema import parse_plan, parse_pose, parse_rank, parse_scene
from reachgrasp.service.state import ServiceState, UnknownScene

__all__ = ["create_app"]

log = logging.getLogger("reachgrasp.service")


def _error(status: int, msg: str, **headers: str) -> JSONResponse:
    return JSONResponse({"error": msg.splitlines()[0] if msg else "error"}, status_code=status,
                        headers=headers or None)


async def _body(request: Request) -> Any:
    raw = await request.body()
    try:
        return json.loads(raw or b"{}")
    except (json.JSONDecodeError, UnicodeDecodeError) as exc:
        raise InputError(f"the request body is not JSON ({exc.msg if hasattr(exc, 'msg') else exc})"
                         ) from None


def create_app(state: ServiceState, pool: PlanningPool) -> Starlette:
    """The service for ``state`` (prepared scenes of one robot) running work on ``pool``."""

    async def run(request: Request, work) -> Response:
        """Parse, run ``work(body)`` on the pool, answer; errors become 4xx / 5xx."""
        t0 = time.perf_counter()
        try:
            body = await _body(request)
            result, waited = await pool.submit(lambda: work(body))
        except Saturated as exc:
            return _error(503, str(exc), **{"Retry-After": "1"})
        except UnknownScene as exc:
            return _error(404, str(exc))
        except ReachgraspError as exc:
            return _error(400, str(exc))
        except (ValueError, TypeError, KeyError) as exc:  # malformed values inside the body
            return _error(400, f"bad request: {exc}")
        except Exception as exc:  # a planner failure: report it, keep serving
            log.error("request failed:\n%s", traceback.format_exc())
            return _error(500, f"planner failed: {type(exc).__name__}: {exc}")
        if isinstance(result, dict):
            result = dict(result)
            result.setdefault("service", {}).update(
                queue_seconds=waited, seconds=time.perf_counter() - t0)
        return JSONResponse(jsonable(result))

    def plan(body) -> dict:
        from reachgrasp.workspace.planning import plan_scene

        req = parse_plan(body)
        sid, ps = state.get(req.scene)
        res = plan_scene(ps, energy=req.energy, embed=req.embed, config=req.config,
                         select=req.select)
        d = res.to_dict()
        d["service"] = {"scene_id": sid}
        return d

    def rank(body) -> dict:
        from reachgrasp.workspace.ranking import grasps_from_json, rank_grasps

        req = parse_rank(body)
        _, ps = state.get(req.scene)
        r = rank_grasps(ps, grasps_from_json(req.grasps), verify=req.verify,
                        threshold=req.threshold)
        return {"grasps": [{"index": g.index, "sdf": g.sdf, "score": g.score, "kept": g.kept,
                            "ik_reachable": g.ik_reachable, "q": g.q} for g in r.grasps],
                "verified": r.verified, "fast_seconds": r.fast_seconds,
                "verify_seconds": r.verify_seconds}

    def add_scene(body) -> dict:
        req = parse_scene(body)
        sid, ps = state.add(req.scene, req.id)
        return {"id": sid, "embed_seconds": ps.embed_seconds,
                "obstacles": [o.name for o in ps.scene.obstacles]}

    def _update(sid: str, fn) -> dict:
        ps, up = state.update(sid, fn)
        return {"id": sid, "cells_changed": up.cells_changed,
                "columns_recomputed": up.columns_recomputed, "seconds": up.seconds,
                "obstacles": [o.name for o in ps.scene.obstacles]}

    def _known(ps, name: str) -> None:
        if name not in [o.name for o in ps.scene.obstacles]:
            raise UnknownScene(f"no obstacle named '{name}' in the scene")

    async def plan_route(request: Request) -> Response:
        return await run(request, plan)

    async def rank_route(request: Request) -> Response:
        return await run(request, rank)

    async def scenes_route(request: Request) -> Response:
        if request.method == "GET":
            return JSONResponse({"scenes": state.ids()})
        return await run(request, add_scene)

    async def obstacles_route(request: Request) -> Response:
        sid = request.path_params["sid"]

        def work(body):
            if not isinstance(body, dict):
                raise InputError("the request body must be a JSON object")
            return _update(sid, lambda ps: ps.add_obstacle(shape_from_dict(body)))
        return await run(request, work)

    async def obstacle_route(request: Request) -> Response:
        sid, name = request.path_params["sid"], request.path_params["name"]

        def work(body):
            if request.method == "DELETE":
                return _update(sid, lambda ps: (_known(ps, name), ps.remove_obstacle(name))[1])
            T = parse_pose(body)
            return _update(sid, lambda ps: (_known(ps, name), ps.move_obstacle(name, T))[1])
        return await run(request, work)

    async def health(request: Request) -> Response:
        return JSONResponse({"status": "ok", "robot": state.robot, "workers": pool.workers,
                             "queue": pool.queue, "in_flight": pool.in_flight})

    routes = [Route("/health", health, methods=["GET"]),
              Route("/plan", plan_route, methods=["POST"]),
              Route("/rank", rank_route, methods=["POST"]),
              Route("/scenes", scenes_route, methods=["GET", "POST"]),
              Route("/scenes/{sid}/obstacles", obstacles_route, methods=["POST"]),
              Route("/scenes/{sid}/obstacles/{name}", obstacle_route,
                    methods=["PUT", "DELETE"]),
              Route("/base", base_route(state, run), methods=["POST"])]
    @contextlib.asynccontextmanager
    async def lifespan(app):
        yield
        pool.shutdown()

    return Starlette(routes=routes, lifespan=lifespan)
