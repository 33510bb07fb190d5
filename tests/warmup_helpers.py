"""Warm-up stages for the stage runner's tests: each compiles one tiny cached kernel and
writes when it ran to the shared directory (imported by name in worker processes)."""

import time
from pathlib import Path

import numba


@numba.njit(cache=True)
def warmup_probe_a(x):
    return x + 1.0


@numba.njit(cache=True)
def warmup_probe_b(x):
    return x * 2.0


@numba.njit(cache=True)
def warmup_probe_c(x):
    return warmup_probe_a(x) - warmup_probe_b(x)


def _stamp(d: Path, name: str, fn) -> None:
    t0 = time.time()
    assert fn(1.5) in (2.5, 3.0, -0.5)
    time.sleep(0.2)
    (d / f"{name}.txt").write_text(f"{t0} {time.time()}")


def stage_a(d: Path) -> None:
    _stamp(d, "a", warmup_probe_a)


def stage_b(d: Path) -> None:
    _stamp(d, "b", warmup_probe_b)


def stage_c(d: Path) -> None:
    """Runs after a and b: reads their stamps from the shared directory."""
    for n in "ab":
        assert (d / f"{n}.txt").is_file()
    _stamp(d, "c", warmup_probe_c)
    (d / "order.txt").write_text(" ".join((d / f"{n}.txt").read_text() for n in "abc"))


def _meet(d: Path, me: str, other: str) -> None:
    """Start, then wait (up to a minute) for ``other`` to have started too."""
    (d / f"{me}.started").write_text("")
    deadline = time.time() + 60
    while not (d / f"{other}.started").exists():
        if time.time() > deadline:
            raise TimeoutError(f"stage {other} never ran beside {me}")
        time.sleep(0.05)


def stage_meet_a(d: Path) -> None:
    _meet(d, "a", "b")
    stage_a(d)


def stage_meet_b(d: Path) -> None:
    _meet(d, "b", "a")
    stage_b(d)


def stage_fail(d: Path) -> None:
    raise RuntimeError("stage failed on purpose")
