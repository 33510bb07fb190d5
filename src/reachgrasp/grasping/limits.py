"""Accepted ranges of the planner's integer settings (light: no numba, so the CLI can check
arguments before it imports the planner)."""

from __future__ import annotations

import numpy as np

from reachgrasp.errors import InputError

__all__ = ["LIMITS", "ROBUST_SAMPLES", "check_int", "check_min_epsilon"]

#: Accepted range of each integer :class:`PlannerConfig` field (inclusive): the one
#: validator of planner settings; the CLI options and the service's request parser take
#: their ranges from here. The upper ends keep a mistyped value from allocating without
#: bound (the energy trace holds ``steps`` floats; the best lists ``candidates`` states) or
#: from running for days. The service adds its own per-request budget on top
#: (:class:`reachgrasp.service.limits.ServiceLimits`).
LIMITS: dict[str, tuple[int, int]] = {
    "steps": (1, 10_000_000), "seed": (0, 2**32 - 1), "max_tries": (1, 1000),
    "best_size": (1, 1000), "candidates": (1, 10_000), "restarts": (0, 100),
    "chains": (1, 256), "processes": (1, 1024), "n_edges": (3, 64),
    "contact_points": (1, 64), "finalize_threads": (1, 1024)}

#: Accepted range of the robust quality's sample count (``RobustConfig.samples``); the
#: CLI's ``--robust-samples`` adds 0 (no robust quality).
ROBUST_SAMPLES: tuple[int, int] = (1, 10_000)


def check_int(name: str, value, what: str | None = None) -> int:
    """``value`` as an int within :data:`LIMITS` ``[name]``, else :class:`InputError`."""
    lo, hi = LIMITS[name]
    label = what or name
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, np.integer)):
        raise InputError(f"{label} must be an integer, got {value!r}")
    v = int(value)
    if v < lo:
        raise InputError(f"{label} must be at least {lo:,}, got {v:,}")
    if v > hi:
        raise InputError(f"{label} {v:,} is above the limit {hi:,}")
    return v


def check_min_epsilon(value, none_ok: bool = False) -> float:
    """``value`` as a float in [0, 1) (an epsilon floor), else :class:`InputError`
    (``none_ok``: the message says None is accepted too; the caller handles None)."""
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, float, np.floating)) \
            or not 0.0 <= float(value) < 1.0:
        raise InputError(f"min_epsilon must be a number in [0, 1){' or None' if none_ok else ''}"
                         f", got {value!r}")
    return float(value)
