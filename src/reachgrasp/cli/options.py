"""Command-line option types and the planner options, and the planner configuration built
from them (the one place that turns arguments into a :class:`PlannerConfig`).

The types refuse a bad value while the arguments are parsed (one line, exit code 2), before
any work: integers within a stated range, finite real numbers, positive ones.
"""

from __future__ import annotations

import argparse
import math
from collections.abc import Callable
from typing import TYPE_CHECKING

from reachgrasp.grasping.limits import LIMITS, ROBUST_SAMPLES
from reachgrasp.grasping.schedule import SCHEDULES

if TYPE_CHECKING:  # the planner (and numba) is imported only when a command plans
    from reachgrasp.grasping.planner import PlannerConfig

__all__ = ["positive_int", "non_negative_int", "int_in", "limited", "real", "coordinate",
           "positive_real", "non_negative_real", "add_planner_arguments", "planner_config",
           "add_robust_arguments", "robust_config"]


def _int(text: str) -> int:
    try:
        return int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not an integer: {text}") from None


def int_in(lo: int, hi: int | None = None, unit: str = "") -> Callable[[str], int]:
    """argparse type: an integer in ``[lo, hi]`` (``hi`` None: no upper limit)."""
    def parse(text: str) -> int:
        v = _int(text)
        if v < lo:
            raise argparse.ArgumentTypeError(f"must not be negative: {text}" if lo == 0
                                             else f"must be at least {lo:,}: {text}")
        if hi is not None and v > hi:
            raise argparse.ArgumentTypeError(f"{v:,} is above the limit {hi:,}{unit}")
        return v
    parse.__name__ = "integer"
    return parse


def limited(name: str) -> Callable[[str], int]:
    """argparse type for the :class:`PlannerConfig` field ``name`` (its :data:`LIMITS`)."""
    return int_in(*LIMITS[name])


positive_int = int_in(1)
non_negative_int = int_in(0)


def real(text: str) -> float:
    """argparse type: a finite real number (``1e-2``, ``-3``; not ``nan`` or ``inf``)."""
    try:
        v = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a number: {text}") from None
    if not math.isfinite(v):
        raise argparse.ArgumentTypeError(f"must be a finite number: {text}")
    return v


def coordinate(text: str) -> float:
    """argparse type: a finite number within +-1e6 (a pose coordinate, metres or radians;
    :data:`reachgrasp.reachability.grid.COORD_LIMIT`)."""
    v = real(text)
    if abs(v) > 1e6:
        raise argparse.ArgumentTypeError(f"{text} is beyond +-1e6 (metres or radians)")
    return v


def positive_real(text: str) -> float:
    """argparse type: a finite number > 0."""
    v = real(text)
    if v <= 0:
        raise argparse.ArgumentTypeError(f"must be positive: {text}")
    return v


def non_negative_real(text: str) -> float:
    """argparse type: a finite number >= 0."""
    v = real(text)
    if v < 0:
        raise argparse.ArgumentTypeError(f"must not be negative: {text}")
    return v


def add_planner_arguments(p: argparse.ArgumentParser) -> None:
    """The annealing planner's options (steps, seed, chains, schedule, selection sizes)."""
    p.add_argument("--steps", type=limited("steps"), default=10000,
                   help="annealing steps per chain (default 10000; at most "
                        f"{LIMITS['steps'][1]:,})")
    p.add_argument("--seed", type=limited("seed"), default=0,
                   help=f"random seed, 0 .. {LIMITS['seed'][1]} (default 0)")
    p.add_argument("--chains", type=limited("chains"), default=1,
                   help="independent chains, seeds seed..seed+n-1 (default 1; at most "
                        f"{LIMITS['chains'][1]})")
    p.add_argument("--processes", type=limited("processes"), default=None,
                   help="worker processes for the chains (default: min(chains, cpus))")
    p.add_argument("--schedule", choices=sorted(SCHEDULES), default="default",
                   help="GraspIt annealing parameter set (default ANNEAL_DEFAULT)")
    p.add_argument("--best", type=limited("best_size"), default=20,
                   help=f"grasps returned (default 20; at most {LIMITS['best_size'][1]:,})")
    p.add_argument("--candidates", type=limited("candidates"), default=80,
                   help="annealed states kept and autograsped (in energy order, until --best "
                        "are in force closure) before picking --best (default 80, at most "
                        f"{LIMITS['candidates'][1]:,}; equal to --best for GraspIt's plain "
                        "rule)")
    p.add_argument("--restarts", type=limited("restarts"), default=None,
                   help="extra annealing rounds run while fewer than --best grasps are good "
                        "(in force closure and, with a scene, reachable); default 3 with "
                        f"--select useful, else 1; at most {LIMITS['restarts'][1]}; 0 = one "
                        "chain like GraspIt")
    p.add_argument("--approach-retry", action=argparse.BooleanOptionalAction, default=None,
                   help="close a candidate that is not in force closure again after moving "
                        "it in along the approach direction, posture held and then with the "
                        "hand open (default: on with --select useful, else off: GraspIt's "
                        "rule)")
    p.add_argument("--volume", action="store_true",
                   help="also compute each grasp's wrench-hull volume (the whole 6-D hull, "
                        "qhull; costs far more than epsilon); otherwise volume is null")


def planner_config(args: argparse.Namespace, defaults: dict | None = None) -> PlannerConfig:
    """The :class:`PlannerConfig` of parsed :func:`add_planner_arguments` options; options
    left unset take ``defaults`` (e.g. a selection's settings), else PlannerConfig's."""
    from reachgrasp.grasping.planner import PlannerConfig

    base = PlannerConfig(**(defaults or {}))
    restarts = base.restarts if args.restarts is None else args.restarts
    retry = base.approach_retry if args.approach_retry is None else args.approach_retry
    return PlannerConfig(steps=args.steps, seed=args.seed, schedule=SCHEDULES[args.schedule],
                         chains=args.chains, processes=args.processes, best_size=args.best,
                         candidates=max(args.candidates, args.best), restarts=restarts,
                         approach_retry=retry, clear_fingers=base.clear_fingers,
                         min_epsilon=base.min_epsilon, volume=args.volume)


# --- robust grasp quality (reachgrasp.grasping.robust_quality) ---------------------------

def add_robust_arguments(p: argparse.ArgumentParser) -> None:
    """Options of the robust grasp quality (the useful selection's and ``rank``'s order)."""
    p.add_argument("--robust-samples", type=int_in(0, ROBUST_SAMPLES[1]), default=8,
                   help="perturbed closings per grasp for its robust quality (object pose "
                        "sigma 3 mm / 3 deg, friction 0.5 +- 0.1; default 8; 0: none, the "
                        "planner's order)")
    p.add_argument("--robust-contact", choices=["soft", "point"], default="soft",
                   help="contact model of the robust quality's wrench space: soft finger "
                        "(torsional friction, default) or point contact with friction")
    p.add_argument("--robust-friction", type=positive_real, default=0.5,
                   help="mean friction of the robust quality's samples (default 0.5)")


def robust_config(args: argparse.Namespace, seed: int = 0):
    """The :class:`~reachgrasp.grasping.robust_quality.RobustConfig` of parsed
    :func:`add_robust_arguments` options (False with ``--robust-samples 0``: none)."""
    from reachgrasp.grasping.robust_quality import RobustConfig

    if args.robust_samples == 0:
        return False
    return RobustConfig(samples=args.robust_samples, contact=args.robust_contact,
                        friction=args.robust_friction, seed=seed)
