"""Command-line interface: ``reachgrasp <command> ...``.

Each command group lives in its own module exposing ``register(subparsers)``; the
module adds its sub-parser and sets ``func`` (called with the parsed namespace, returning
an exit code). Project errors, argument errors and the operating system's refusals (a full
disk, a file vanished) are printed as one line on stderr with exit code 2.
"""

from __future__ import annotations

import argparse
import atexit
import contextlib
import importlib
import os
import re
import sys

from reachgrasp.errors import ReachgraspError

#: Values that are numbers, not options: -1, -1.5, -.5, -1e-2, -1E+19, -inf, -nan. argparse's
#: own pattern knows no exponent, so ``--xyz -1e-2 0 0`` was read as an unknown option.
_NEGATIVE_NUMBER = re.compile(r"^-(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?$|^-(inf|infinity|nan)$",
                              re.IGNORECASE)


class Parser(argparse.ArgumentParser):
    """argparse with the project's conventions: any negative number is a value (no option
    of ours looks like one), and an error is one line on stderr with exit code 2."""

    def __init__(self, *args, **kwargs) -> None:
        super().__init__(*args, **kwargs)
        self._negative_number_matcher = _NEGATIVE_NUMBER

    def error(self, message: str):  # type: ignore[override]
        text = " ".join(str(message).split())
        self.exit(2, f"{self.prog}: error: {text} (see '{self.prog} --help')\n")


#: Modules (under reachgrasp.cli) that contribute commands, in help order.
COMMAND_MODULES = ["demo_cmd", "robots_cmd", "reach_cmd", "plan_cmd", "scene_cmd", "view_cmd",
                   "serve_cmd", "execute_cmd", "evaluate_cmd", "base_cmd"]


def build_parser() -> argparse.ArgumentParser:
    parser = Parser(prog="reachgrasp", description="Workspace-aware online grasp planning.")
    sub = parser.add_subparsers(dest="command", required=True)
    for name in COMMAND_MODULES:
        importlib.import_module(f"reachgrasp.cli.{name}").register(sub)
    for p in sub.choices.values():  # every command writes its outputs by one rule
        p.add_argument("--follow-symlinks", action="store_true",
                       help="an output that is a symbolic link writes the file it points to "
                            "(default: refused)")
    return parser


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
    except SystemExit as exc:  # --help (0) or a bad argument (2, one line already printed)
        return exc.code if isinstance(exc.code, int) else 2
    from reachgrasp.fileio import follow_symlinks

    try:
        with follow_symlinks(args.follow_symlinks), _compile_progress(args.command):
            return int(args.func(args) or 0)
    except ReachgraspError as exc:
        print(f"reachgrasp: error: {_one_line(str(exc))}", file=sys.stderr)
        return 2
    except OSError as exc:  # the system refused (disk full, permissions changed meanwhile)
        where = f": {exc.filename}" if getattr(exc, "filename", None) else ""
        print(f"reachgrasp: error: {exc.strerror or type(exc).__name__}{where}",
              file=sys.stderr)
        return 2
    except MemoryError:
        print("reachgrasp: error: out of memory", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("reachgrasp: interrupted", file=sys.stderr)
        return 130


def entry() -> None:
    """The ``reachgrasp`` console script: :func:`main`, then a prompt exit.

    Once a compiled kernel has run, the interpreter's own teardown of numba's and LLVM's
    objects is a slow, pure-CPU part of a short command (README, measured section). Every
    output is written (and fsynced) by then, so after flushing stdout and stderr and
    running the ``atexit`` handlers (logging, multiprocessing pools) the process ends with
    ``os._exit``.
    """
    code = main()
    for stream in (sys.stdout, sys.stderr):
        with contextlib.suppress(Exception):
            stream.flush()
    atexit._run_exitfuncs()  # noqa: SLF001 (CPython's own shutdown hook runner)
    os._exit(code)


def _compile_progress(command: str):
    """On a terminal, a progress bar of the kernels compiled (a first run after installing
    compiles for a while); elsewhere, and for ``warmup`` (its own bar), nothing."""
    if command == "warmup" or not sys.stderr.isatty():
        return contextlib.nullcontext()
    from reachgrasp.jit_events import CompileProgress

    return CompileProgress("compiling numba kernels (once; 'reachgrasp warmup' does all)")


def _one_line(text: str) -> str:
    return " ".join(text.split()) or "unknown error"


if __name__ == "__main__":  # pragma: no cover
    entry()
