"""Command-line options shared by the planning commands, and the planner configuration built
from them (the one place that turns arguments into a :class:`PlannerConfig`)."""

from __future__ import annotations

import argparse
from typing import TYPE_CHECKING

from reachgrasp.grasping.schedule import SCHEDULES

if TYPE_CHECKING:  # the planner (and numba) is imported only when a command plans
    from reachgrasp.grasping.planner import PlannerConfig

__all__ = ["positive_int", "non_negative_int", "add_planner_arguments", "planner_config"]


def positive_int(text: str) -> int:
    """argparse type: an integer >= 1."""
    try:
        v = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not an integer: {text}") from None
    if v < 1:
        raise argparse.ArgumentTypeError(f"must be at least 1: {text}")
    return v


def non_negative_int(text: str) -> int:
    """argparse type: an integer >= 0."""
    try:
        v = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not an integer: {text}") from None
    if v < 0:
        raise argparse.ArgumentTypeError(f"must not be negative: {text}")
    return v


def add_planner_arguments(p: argparse.ArgumentParser) -> None:
    """The annealing planner's options (steps, seed, chains, schedule, selection sizes)."""
    p.add_argument("--steps", type=positive_int, default=10000,
                   help="annealing steps per chain (default 10000)")
    p.add_argument("--seed", type=int, default=0, help="random seed (default 0)")
    p.add_argument("--chains", type=positive_int, default=1,
                   help="independent chains, seeds seed..seed+n-1 (default 1)")
    p.add_argument("--processes", type=positive_int, default=None,
                   help="worker processes for the chains (default: min(chains, cpus))")
    p.add_argument("--schedule", choices=sorted(SCHEDULES), default="default",
                   help="GraspIt annealing parameter set (default ANNEAL_DEFAULT)")
    p.add_argument("--best", type=positive_int, default=20, help="grasps returned (default 20)")
    p.add_argument("--candidates", type=positive_int, default=80,
                   help="annealed states kept and autograsped (in energy order, until --best "
                        "are in force closure) before picking --best (default 80; equal to "
                        "--best for GraspIt's plain rule)")
    p.add_argument("--restarts", type=non_negative_int, default=1,
                   help="extra annealing rounds run while fewer than --best grasps are in "
                        "force closure (and, with a scene, inside the reachable region); "
                        "default 1; 0 = one chain like GraspIt")
    p.add_argument("--approach-retry", action="store_true",
                   help="move an admissible candidate that is not in force closure along the "
                        "approach direction until just before contact and close the hand "
                        "again (off by default: GraspIt's rule)")


def planner_config(args: argparse.Namespace) -> PlannerConfig:
    """The :class:`PlannerConfig` of parsed :func:`add_planner_arguments` options."""
    from reachgrasp.grasping.planner import PlannerConfig

    return PlannerConfig(steps=args.steps, seed=args.seed, schedule=SCHEDULES[args.schedule],
                         chains=args.chains, processes=args.processes, best_size=args.best,
                         candidates=max(args.candidates, args.best), restarts=args.restarts,
                         approach_retry=args.approach_retry)
