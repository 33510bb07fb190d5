"""``reachgrasp serve``: the planning service; ``reachgrasp warmup``: compile the kernels.

Examples::

    reachgrasp serve --robot fetch --port 8642 --token-file token.txt
    reachgrasp plan --server http://127.0.0.1:8642 --token-file token.txt \
        --scene fetch/crowded -o grasps.json
    reachgrasp warmup                                    # once after installing
"""

from __future__ import annotations

import argparse
import sys
import time

from reachgrasp.cli.options import int_in, non_negative_int, positive_int, positive_real

__all__ = ["register"]


def register(subparsers) -> None:
    p = subparsers.add_parser("serve", help="serve plan, rank and scene-update requests over "
                                            "HTTP/JSON", description=__doc__.split("\n\n")[0])
    p.add_argument("--robot", default="fetch", help="bundled robot (default fetch)")
    p.add_argument("--host", default="127.0.0.1", help="address to bind (default 127.0.0.1)")
    p.add_argument("--port", type=int_in(1, 65535), default=8642,
                   help="port, 1 .. 65535 (default 8642)")
    p.add_argument("--workers", type=positive_int, default=None,
                   help="planning workers (default: one per core)")
    p.add_argument("--queue", type=non_negative_int, default=None,
                   help="requests that may wait for a worker before the server answers 503 "
                        "(default: twice the workers)")
    from reachgrasp.service.limits import ServiceLimits as L

    d = L()
    a = p.add_argument_group("access (see docs/service.md)")
    a.add_argument("--token-file", metavar="FILE", default=None,
                   help="the token clients must send (Authorization: Bearer TOKEN) is FILE's "
                        "first line (default: a new token, printed once at start)")
    a.add_argument("--no-auth", action="store_true",
                   help="accept requests without a token (a trusted network only: anyone "
                        "who reaches the port can drive the planner)")
    a.add_argument("--data-dir", metavar="DIR", action="append", default=[],
                   help="a folder whose files requests may name (repeatable; default only "
                        "the bundled data and the cache)")
    a.add_argument("--allow-host", metavar="NAME", action="append", default=[],
                   help="a Host name accepted besides localhost and the bind address "
                        "(repeatable)")
    a.add_argument("--allow-origin", metavar="URL", action="append", default=[],
                   help="a browser Origin accepted besides the server's own (repeatable)")
    a.add_argument("--allow-builds", action="store_true",
                   help="let a request build a missing reachability map (else 409)")
    g = p.add_argument_group("limits")
    g.add_argument("--max-body", type=positive_int, default=d.max_body_bytes,
                   metavar="BYTES", help=f"largest request body (default {d.max_body_bytes:,})")
    g.add_argument("--max-depth", type=int_in(1, 1000), default=d.max_json_depth,
                   help=f"deepest JSON nesting (default {d.max_json_depth})")
    g.add_argument("--max-rank", type=positive_int, default=d.max_rank_grasps,
                   help=f"most grasps in one /rank (default {d.max_rank_grasps:,})")
    g.add_argument("--max-steps", type=positive_int, default=d.max_step_budget,
                   help="most annealing steps per plan, steps x (restarts + 1) (default "
                        f"{d.max_step_budget:,})")
    g.add_argument("--deadline", type=positive_real, default=d.deadline_s, metavar="S",
                   help=f"seconds a request may take (default {d.deadline_s:g})")
    g.add_argument("--scene-memory", type=positive_int, default=d.scene_bytes // 10**6,
                   metavar="MB", help="memory for kept scenes, least recently used dropped "
                                      f"(default {d.scene_bytes // 10**6:,} MB)")
    g.add_argument("--max-connections", type=positive_int, default=d.max_connections,
                   help=f"open connections at most (default {d.max_connections:,})")
    g.add_argument("--request-timeout", type=positive_real, default=d.request_timeout_s,
                   metavar="S", help="seconds a client has to send a whole request "
                                     f"(default {d.request_timeout_s:g})")
    p.set_defaults(func=_serve)
    w = subparsers.add_parser("warmup", help="compile (or load) every kernel once, so that "
                                             "the first plan starts at once")
    w.add_argument("--jobs", type=positive_int, default=None,
                   help="worker processes that compile at once (default: one per core, at "
                        "most 2)")
    w.set_defaults(func=_warmup)


def _serve(args: argparse.Namespace) -> int:
    from reachgrasp.errors import InputError
    from reachgrasp.optional import require

    for module in ("starlette", "uvicorn"):
        require(module, "reachgrasp serve")
    from reachgrasp.service.limits import ServiceLimits
    from reachgrasp.service.server import new_token, read_token, serve

    if args.no_auth and args.token_file:
        raise InputError("give --token-file or --no-auth, not both")
    limits = ServiceLimits(max_body_bytes=args.max_body, max_json_depth=args.max_depth,
                           max_rank_grasps=args.max_rank, max_step_budget=args.max_steps,
                           deadline_s=args.deadline, allow_builds=args.allow_builds,
                           scene_bytes=args.scene_memory * 10**6,
                           max_connections=args.max_connections,
                           request_timeout_s=args.request_timeout)
    token = None if args.no_auth else (read_token(args.token_file) if args.token_file
                                       else new_token())
    print(f"reachgrasp serve: robot {args.robot} on http://{args.host}:{args.port} "
          "(Ctrl-C stops)", file=sys.stderr, flush=True)
    if args.no_auth:
        print("reachgrasp serve: WARNING: --no-auth: any program that reaches this port can "
              "plan and read the data folders; use it on a trusted network only",
              file=sys.stderr, flush=True)
    elif not args.token_file:
        print(f"reachgrasp serve: token (send 'Authorization: Bearer TOKEN'): {token}",
              file=sys.stderr, flush=True)
    serve(args.robot, host=args.host, port=args.port, workers=args.workers, queue=args.queue,
          token=token, auth=not args.no_auth, data_dirs=args.data_dir, limits=limits,
          allowed_hosts=args.allow_host, allowed_origins=args.allow_origin)
    return 0


def _warmup(args: argparse.Namespace) -> int:
    from reachgrasp.workspace.warmup import warm_up

    t = time.perf_counter()
    stages = warm_up(jobs=args.jobs)
    each = ", ".join(f"{name} {sec:.1f} s" for name, sec in stages.items())
    print(f"kernels ready ({time.perf_counter() - t:.1f} s; {each})")
    return 0
