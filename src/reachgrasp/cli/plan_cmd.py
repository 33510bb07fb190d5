"""``reachgrasp plan``: plan grasps of one object with one hand (GraspIt-style annealing).

Example::

    reachgrasp plan --hand barrett --object ycb:006_mustard_bottle --steps 10000 --seed 0 \\
        -o grasps.json --plot-energy energy.png

Arguments are declared in :func:`add_plan_arguments` and turned into a planner by
:func:`build_planner`, so new options (a scene, other energies) extend those two functions.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

from reachgrasp.errors import InputError

__all__ = ["register", "add_plan_arguments", "build_planner", "run", "plot_energy_trace"]


def _positive_int(text: str) -> int:
    try:
        v = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not an integer: {text}") from None
    if v < 1:
        raise argparse.ArgumentTypeError(f"must be at least 1: {text}")
    return v


def add_plan_arguments(p: argparse.ArgumentParser) -> None:
    """All ``plan`` options (one place to extend)."""
    p.add_argument("--hand", default=None,
                   help="hand name (barrett, fetch_gripper, panda_gripper) or YAML path "
                        "(default barrett; with --scene, the scene's hand)")
    p.add_argument("--object", default=None,
                   help="mesh path, ycb:NAME, cylinder:R:H, box:X:Y:Z, sphere:R, bottle, mug")
    p.add_argument("--scene", default=None,
                   help="scene file or bundled scene (see 'reachgrasp scenes'): plan "
                        "reachable grasps for that robot, object pose and obstacles")
    p.add_argument("--no-embed", action="store_true",
                   help="with --scene: use the plain reachability field (obstacles not "
                        "embedded)")
    p.add_argument("--no-arm-rule", action="store_true",
                   help="with --scene: embed obstacles by position only (the paper's rule), "
                        "not also where the stored arm configurations hit them")
    p.add_argument("--material", default="plastic", help="object material (default plastic)")
    p.add_argument("--steps", type=_positive_int, default=10000,
                   help="annealing steps per chain (default 10000)")
    p.add_argument("--seed", type=int, default=0, help="random seed (default 0)")
    p.add_argument("--chains", type=_positive_int, default=1,
                   help="independent chains, seeds seed..seed+n-1 (default 1)")
    p.add_argument("--processes", type=_positive_int, default=None,
                   help="worker processes for the chains (default: min(chains, cpus))")
    p.add_argument("--schedule", choices=["default", "strict", "online"], default="default",
                   help="GraspIt annealing parameter set (default ANNEAL_DEFAULT)")
    p.add_argument("--energy", default=None,
                   help="registered energy name: contact_potential (SA-C&P, the default "
                        "without a scene) or reachability (SA-Ours, the default with one)")
    p.add_argument("--best", type=_positive_int, default=20, help="grasps returned (default 20)")
    p.add_argument("--candidates", type=_positive_int, default=80,
                   help="annealed states kept and autograsped (in energy order, until --best "
                        "are in force closure) before picking --best (default 80; equal to "
                        "--best for GraspIt's plain rule)")
    p.add_argument("--restarts", type=int, default=1,
                   help="extra annealing rounds run while fewer than --best grasps are in "
                        "force closure (and, with a scene, inside the reachable region); "
                        "default 1; 0 = one chain like GraspIt")
    p.add_argument("--approach-retry", action="store_true",
                   help="move an admissible candidate that is not in force closure along the "
                        "approach direction until just before contact and close the hand "
                        "again (off by default: GraspIt's rule)")
    p.add_argument("--select", choices=["verified", "energy"], default="verified",
                   help="with --scene: 'verified' (default) checks twice --best grasps by "
                        "collision-aware IK and returns the reachable ones first; 'energy' "
                        "returns the planner's order (the paper's method)")
    p.add_argument("--table", action="store_true",
                   help="add a table top at the object's lowest point")
    p.add_argument("-o", "--output", default="grasps.json",
                   help="output JSON (default grasps.json)")
    p.add_argument("--plot-energy", metavar="PNG", default=None,
                   help="write a plot of the annealing energy over steps")
    p.add_argument("--quiet", action="store_true", help="print nothing on success")


def register(subparsers) -> None:
    p = subparsers.add_parser("plan", help="plan grasps of an object with a hand",
                              description=__doc__.split("\n\n")[0])
    add_plan_arguments(p)
    p.set_defaults(func=run)


def build_planner(args: argparse.Namespace):
    """A :class:`~reachgrasp.grasping.planner.GraspPlanner` from parsed arguments."""
    from reachgrasp.grasping.annealing import SCHEDULES
    from reachgrasp.grasping.hands import load_hand
    from reachgrasp.grasping.objects import load_object
    from reachgrasp.grasping.planner import GraspPlanner, PlannerConfig

    hand = load_hand(args.hand)
    obj = load_object(args.object, material=args.material)
    cfg = PlannerConfig(steps=args.steps, seed=args.seed, schedule=SCHEDULES[args.schedule],
                        chains=args.chains, processes=args.processes, best_size=args.best,
                        candidates=max(args.candidates, args.best),
                        restarts=max(0, args.restarts), approach_retry=args.approach_retry)
    return GraspPlanner(hand, obj, args.energy, table=args.table, config=cfg)


def plot_energy_trace(traces: dict, path: str | Path, title: str = "") -> Path:
    """Plot energy over annealing steps: ``traces`` maps label -> (current, best) arrays."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np

    fig, ax = plt.subplots(figsize=(8, 4.5))
    for i, (label, (cur, best)) in enumerate(traces.items()):
        color = f"C{i % 10}"
        x = np.arange(1, len(cur) + 1)
        ax.plot(x, cur, color=color, lw=0.6, alpha=0.45)
        ax.plot(x, best, color=color, lw=1.8, label=f"{label} (best)")
    ax.set_xscale("log")
    ax.set_xlabel("annealing step (log scale)")
    ax.set_ylabel("energy (GraspIt units; < 0 = potential force closure)")
    ax.set_yscale("symlog", linthresh=1.0)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    ax.set_title(title or "simulated annealing energy (thin: current state, thick: best)")
    fig.tight_layout()
    p = Path(path)
    p.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(p, dpi=110)
    plt.close(fig)
    return p


def run(args: argparse.Namespace) -> int:
    args.hand_given = args.hand is not None
    args.energy_given = args.energy is not None
    args.hand = args.hand or "barrett"
    args.energy = args.energy or "contact_potential"
    if args.scene is not None:
        if args.object is not None:
            raise InputError("give either --scene or --object, not both")
        from reachgrasp.cli.scene_cmd import run_plan_scene

        return run_plan_scene(args)
    if args.object is None:
        raise InputError("plan needs --object (or --scene)")
    if args.no_embed or args.no_arm_rule:
        raise InputError("--no-embed and --no-arm-rule only apply with --scene")
    t0 = time.perf_counter()
    if args.output and Path(args.output).is_dir():
        raise InputError(f"output {args.output} is a directory")
    planner = build_planner(args)
    result = planner.plan()
    result.write_json(args.output)
    if args.plot_energy:
        plot_energy_trace({f"{result.hand} / {result.object['name']}":
                           (result.energy_trace, result.best_trace)}, args.plot_energy)
    if not args.quiet:
        fc = result.force_closure_fraction
        print(f"{result.hand} on {result.object['name']}: {len(result.grasps)} grasps, "
              f"{100 * fc:.0f}% force closure, {result.steps} steps in "
              f"{result.anneal_seconds:.2f} s annealing ({time.perf_counter() - t0:.2f} s total)"
              f" -> {args.output}", file=sys.stdout)
    return 0
