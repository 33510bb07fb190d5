"""The HTTP application (Starlette, ASGI): routes, status codes, error bodies.

Schema: :mod:`reachgrasp.service.schema`. Every planning, ranking and scene request runs on
the :class:`~reachgrasp.service.pool.PlanningPool`; the event loop only parses and answers,
and watches the client: a request whose client disconnects, or whose deadline passes, is
cancelled (:mod:`reachgrasp.cancel`) and its worker is free again within about a second.
The front door (token, Host, Origin, content type, body size) is
:class:`~reachgrasp.service.guard.Guard`, put around this app by
:func:`~reachgrasp.service.server.make_service`.
"""

from __future__ import annotations

import asyncio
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

from reachgrasp.cancel import Cancelled, CancelToken
from reachgrasp.errors import InputError, ReachgraspError
from reachgrasp.fileio import jsonable
from reachgrasp.geometry.shapes import Mesh, shape_from_dict
from reachgrasp.service.base_route import base_route
from reachgrasp.service.files import Forbidden, NeedsBuild, redact
from reachgrasp.service.limits import ServiceLimits
from reachgrasp.service.pool import PlanningPool, Saturated
from reachgrasp.service.schema import parse_plan, parse_pose, parse_rank, parse_scene
from reachgrasp.service.state import ServiceState, UnknownScene
from reachgrasp.transforms import check_rigid

__all__ = ["create_app", "parse_body"]

log = logging.getLogger("reachgrasp.service")

#: how often a running request checks whether its client is still there (seconds)
POLL_S = 0.1


class _TooDeep(InputError):
    pass


def _error(status: int, msg: str, **headers: str) -> JSONResponse:
    return JSONResponse({"error": msg.splitlines()[0][:500] if msg else "error"},
                        status_code=status, headers=headers or None)


def _depth(obj: Any, limit: int) -> None:
    """Raise :class:`_TooDeep` if ``obj`` nests lists and mappings deeper than ``limit``."""
    stack = [(obj, 1)]
    while stack:
        o, d = stack.pop()
        if isinstance(o, (dict, list)):
            if d > limit:
                raise _TooDeep(f"the request body nests deeper than {limit} levels")
            stack.extend((v, d + 1) for v in (o.values() if isinstance(o, dict) else o))


def parse_body(raw: bytes, limits: ServiceLimits) -> Any:
    """The JSON of a request body (empty: ``{}``), within ``limits``' depth; InputError
    with one line otherwise (deep nesting included: never a RecursionError)."""
    try:
        body = json.loads(raw or b"{}")
    except (json.JSONDecodeError, UnicodeDecodeError) as exc:
        raise InputError(f"the request body is not JSON ({getattr(exc, 'msg', exc)})"
                         ) from None
    except RecursionError:
        raise _TooDeep(f"the request body nests deeper than {limits.max_json_depth} levels"
                       ) from None
    _depth(body, limits.max_json_depth)
    return body


def create_app(state: ServiceState, pool: PlanningPool,
               limits: ServiceLimits | None = None) -> Starlette:
    """The service for ``state`` (prepared scenes of one robot) running work on ``pool``."""
    limits = limits or state.limits

    async def run(request: Request, work) -> Response:
        """Parse, run ``work(body)`` on the pool while watching the client and the deadline,
        answer; errors become 4xx / 5xx."""
        t0 = time.perf_counter()
        token = CancelToken()
        try:
            body = parse_body(await request.body(), limits)
            task = asyncio.ensure_future(pool.submit(lambda: work(body), token))
            while True:
                done, _ = await asyncio.wait({task}, timeout=POLL_S)
                if done:
                    break
                if not token.cancelled:
                    if await request.is_disconnected():
                        token.cancel("the client disconnected")
                    elif time.perf_counter() - t0 > limits.deadline_s:
                        token.cancel(f"the request ran past its deadline of "
                                     f"{limits.deadline_s:g} s")
            result, waited = task.result()
        except Saturated as exc:
            return _error(503, str(exc), **{"Retry-After": "1"})
        except Cancelled as exc:
            return _error(504 if "deadline" in str(exc) else 499, str(exc))
        except Forbidden as exc:
            return _error(403, str(exc))
        except NeedsBuild as exc:
            return _error(409, str(exc))
        except UnknownScene as exc:
            return _error(404, str(exc))
        except ReachgraspError as exc:
            return _error(400, str(exc))
        except (ValueError, TypeError, KeyError) as exc:  # malformed values inside the body
            return _error(400, f"bad request: {type(exc).__name__}")
        except RecursionError:
            return _error(400, "the request nests too deeply")
        except Exception as exc:  # a planner failure: report it, keep serving
            log.error("request failed:\n%s", traceback.format_exc(limit=-8))
            return _error(500, f"planner failed: {type(exc).__name__}: {exc}")
        if isinstance(result, dict):
            result = dict(result)
            result.setdefault("service", {}).update(
                queue_seconds=waited, seconds=time.perf_counter() - t0)
        return JSONResponse(jsonable(result))

    def plan(body) -> dict:
        from reachgrasp.workspace.planning import plan_scene

        req = parse_plan(body, limits)
        sid, ps = state.get(req.scene)
        res = plan_scene(ps, energy=req.energy, embed=req.embed, config=req.config,
                         select=req.select)
        d = res.to_dict()
        d["service"] = {"scene_id": sid}
        return d

    def rank(body) -> dict:
        from reachgrasp.workspace.ranking import grasps_from_json, rank_grasps

        req = parse_rank(body, limits)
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
            raise UnknownScene(f"no obstacle named '{name[:80]}' in the scene")

    def _shape(body):
        if not isinstance(body, dict):
            raise InputError("the request body must be a JSON object")
        if body.get("path") is None:
            shape = shape_from_dict(body)
        else:  # a mesh obstacle: its file must be allowed, its errors are not echoed
            state.access.check("path", str(body["path"]))
            shape = shape_from_dict(body)
            if isinstance(shape, Mesh):
                shape.path = str(state.access.check("path", shape.path))
                try:
                    shape.mesh  # noqa: B018 (read it here, inside the allow-list check)
                except ReachgraspError as exc:
                    raise type(exc)(f"'path': {redact(str(exc))}") from None
        check_rigid("obstacle pose", shape.pose)
        return shape

    async def plan_route(request: Request) -> Response:
        return await run(request, plan)

    async def rank_route(request: Request) -> Response:
        return await run(request, rank)

    async def scenes_route(request: Request) -> Response:
        if request.method == "GET":
            return JSONResponse({"scenes": state.ids()})
        return await run(request, add_scene)

    async def scene_route(request: Request) -> Response:
        sid = request.path_params["sid"]

        def work(body):
            state.delete(sid)
            return {"id": sid, "deleted": True}
        return await run(request, work)

    async def obstacles_route(request: Request) -> Response:
        sid = request.path_params["sid"]

        def work(body):
            shape = _shape(body)
            return _update(sid, lambda ps: ps.add_obstacle(shape))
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
                             "queue": pool.queue, "in_flight": pool.in_flight,
                             "scenes": len(state.ids()), "scene_bytes": state.kept_bytes()})

    routes = [Route("/health", health, methods=["GET"]),
              Route("/plan", plan_route, methods=["POST"]),
              Route("/rank", rank_route, methods=["POST"]),
              Route("/scenes", scenes_route, methods=["GET", "POST"]),
              Route("/scenes/{sid}", scene_route, methods=["DELETE"]),
              Route("/scenes/{sid}/obstacles", obstacles_route, methods=["POST"]),
              Route("/scenes/{sid}/obstacles/{name}", obstacle_route,
                    methods=["PUT", "DELETE"]),
              Route("/base", base_route(state, run), methods=["POST"])]

    @contextlib.asynccontextmanager
    async def lifespan(app):
        yield
        pool.shutdown()

    return Starlette(routes=routes, lifespan=lifespan)
