"""Command-line interface: ``reachgrasp <command> ...``.

Each command group lives in its own module exposing ``register(subparsers)``; the
module adds its sub-parser and sets ``func`` (called with the parsed namespace, returning
an exit code). Project errors are printed as one line on stderr with exit code 2.
"""

from __future__ import annotations

import argparse
import importlib
import sys

from reachgrasp.errors import ReachgraspError

#: Modules (under reachgrasp.cli) that contribute commands, in help order.
COMMAND_MODULES = ["demo_cmd", "robots_cmd", "reach_cmd", "plan_cmd", "scene_cmd", "view_cmd",
                   "execute_cmd", "evaluate_cmd"]


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="reachgrasp", description="Workspace-aware online grasp planning."
    )
    sub = parser.add_subparsers(dest="command", required=True)
    for name in COMMAND_MODULES:
        importlib.import_module(f"reachgrasp.cli.{name}").register(sub)
    return parser


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return int(args.func(args) or 0)
    except ReachgraspError as exc:
        print(f"reachgrasp: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("reachgrasp: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
