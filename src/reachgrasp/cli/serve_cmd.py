"""``reachgrasp serve``: the planning service; ``reachgrasp warmup``: compile the kernels.

Examples::

    reachgrasp serve --robot fetch --port 8642          # http://127.0.0.1:8642
    reachgrasp plan --server http://127.0.0.1:8642 --scene fetch/crowded -o grasps.json
    reachgrasp warmup                                    # once after installing
"""

from __future__ import annotations

import argparse
import sys
import time

from reachgrasp.cli.options import positive_int

__all__ = ["register"]


def register(subparsers) -> None:
    p = subparsers.add_parser("serve", help="serve plan, rank and scene-update requests over "
                                            "HTTP/JSON", description=__doc__.split("\n\n")[0])
    p.add_argument("--robot", default="fetch", help="bundled robot (default fetch)")
    p.add_argument("--host", default="127.0.0.1", help="address to bind (default 127.0.0.1)")
    p.add_argument("--port", type=positive_int, default=8642, help="port (default 8642)")
    p.add_argument("--workers", type=positive_int, default=None,
                   help="planning workers (default: one per core)")
    p.add_argument("--queue", type=int, default=None,
                   help="requests that may wait for a worker before the server answers 503 "
                        "(default: twice the workers)")
    p.set_defaults(func=_serve)
    w = subparsers.add_parser("warmup", help="compile (or load) every kernel once, so that "
                                             "the first plan starts at once")
    w.add_argument("--jobs", type=positive_int, default=None,
                   help="worker processes that compile at once (default: one per core, at "
                        "most 2)")
    w.set_defaults(func=_warmup)


def _serve(args: argparse.Namespace) -> int:
    from reachgrasp.service.server import serve

    print(f"reachgrasp serve: robot {args.robot} on http://{args.host}:{args.port} "
          "(Ctrl-C stops)", file=sys.stderr, flush=True)
    serve(args.robot, host=args.host, port=args.port, workers=args.workers, queue=args.queue)
    return 0


def _warmup(args: argparse.Namespace) -> int:
    from reachgrasp.workspace.warmup import warm_up

    t = time.perf_counter()
    stages = warm_up(jobs=args.jobs)
    each = ", ".join(f"{name} {sec:.1f} s" for name, sec in stages.items())
    print(f"kernels ready ({time.perf_counter() - t:.1f} s; {each})")
    return 0
