"""``reachgrasp execute``: try planned grasps in order with the motion planner, lift the first
valid one in MuJoCo.

Examples::

    reachgrasp plan --scene fetch/crowded -o grasps.json
    reachgrasp execute --scene fetch/crowded --grasps grasps.json -o run.json
    reachgrasp execute --scene fetch/crowded --grasps grasps.json --lift arm --json

``run.json`` (written atomically, ``format`` ``reachgrasp-execution``): the summary
(``attempts``, ``first_valid``, ``lift_success``, ``success``, times) and ``tried``, one entry
per grasp tried in order: ``attempt``, ``grasp_index``, ``planned``, ``outcome``, ``reason``,
``plan_seconds``, ``path`` (ready pose to grasp, ``joint_names`` order), ``joint_names``,
``lift_success`` and ``object_drop_m`` (null for grasps not lifted), ``lift`` (the full lift
result).
"""

from __future__ import annotations

import argparse
import json
import sys

from reachgrasp.cli.options import positive_int
from reachgrasp.cli.outputs import check_outputs
from reachgrasp.errors import InputError
from reachgrasp.grasp_file import check_scene, read_grasp_file

__all__ = ["register", "run", "add_execution_arguments", "execution_config", "execute"]


def _positive_float(text: str) -> float:
    try:
        v = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a number: {text}") from None
    if not (v > 0 and v < float("inf")):
        raise argparse.ArgumentTypeError(f"must be positive and finite: {text}")
    return v


def add_execution_arguments(p: argparse.ArgumentParser, lift_default: str = "hand",
                            prove_default: bool = False) -> None:
    """Options of the execution (shared with ``plan --execute``)."""
    p.add_argument("--lift", choices=["hand", "arm", "none"], default=lift_default,
                   help="lift test of the first valid grasp: 'hand' (the hand alone at the "
                        "grasp pose, the paper's test), 'arm' (the arm follows the planned "
                        "path, closes and lifts) or 'none' (motion planning only); default "
                        f"{lift_default}")
    p.add_argument("--contact", choices=["soft", "rigid"], default=None,
                   help="hand-object contact model (default: the physics parameter file's, "
                        "soft finger)")
    p.add_argument("--friction", type=_positive_float, default=None,
                   help="hand-object friction mu (default: the parameter file's, 1.0)")
    p.add_argument("--time-limit", type=_positive_float, default=1.0,
                   help="seconds per motion planning attempt (default 1.0); an attempt "
                        "that runs out of time is a failed attempt")
    p.add_argument("--prove", action=argparse.BooleanOptionalAction, default=prove_default,
                   help="prove each grasp by a hand-level lift before its plan attempt (the "
                        "physics parameters' proof: soft finger at friction 0.5, object moved "
                        "under 1 cm); a grasp that fails is tried only after every proven one "
                        "(default: "
                        f"{'on' if prove_default else 'off'})")
    p.add_argument("--max-attempts", type=positive_int, default=None,
                   help="grasps tried at most (default: all)")
    p.add_argument("--motion-seed", type=int, default=0,
                   help="seed of the motion planner (default 0)")


def execution_config(args: argparse.Namespace):
    """The :class:`~reachgrasp.picking.execution.ExecutionConfig` of the options."""
    from reachgrasp.motion import MotionConfig
    from reachgrasp.physics.params import ContactModel, load_params
    from reachgrasp.picking.execution import ExecutionConfig

    contact = None
    if args.contact is not None or args.friction is not None:
        d = load_params().default_contact()
        contact = ContactModel(args.contact or d.name,
                               d.friction if args.friction is None else args.friction)
    return ExecutionConfig(lift=args.lift, contact=contact, max_attempts=args.max_attempts,
                           motion=MotionConfig(time_limit=args.time_limit,
                                               seed=args.motion_seed),
                           prove=bool(args.prove))


def execute(ps, grasps, args: argparse.Namespace):
    """Run the execution of ``grasps`` in the prepared scene ``ps`` with the options."""
    from reachgrasp.picking.execution import execute_grasps

    return execute_grasps(ps, grasps, execution_config(args))


def summary_line(res) -> str:
    """One line: attempts, first valid grasp, lift outcome, times."""
    if res.first_valid is None:
        what = "no grasp has an arm path"
    else:
        v = res.valid
        lift = ("" if res.lift_success is None else
                f", {res.lift_level} lift {'succeeded' if res.lift_success else 'failed'}"
                f" (object drop {1000 * (v.object_drop_m or 0.0):.1f} mm)")
        what = f"grasp {res.first_valid} planned{lift}"
    if res.proofs:
        failed = sum(not p.success for p in res.proofs)
        what += f"; {len(res.proofs)} proof lift{'s' if len(res.proofs) != 1 else ''}, " \
                f"{failed} failed ({res.proof_seconds:.2f} s)"
    return (f"{res.scene}: {res.attempts} attempt{'s' if res.attempts != 1 else ''} of "
            f"{res.grasps} grasps, {what}; motion {res.plan_seconds:.2f} s, lift "
            f"{res.lift_seconds:.2f} s ({res.seconds:.1f} s total)")


def no_path_status(res) -> int:
    """1, with one line on stderr saying why, when no grasp of the execution ``res`` got an
    arm path (the most frequent reason of its attempts); else 0."""
    if res.first_valid is not None:
        return 0
    from collections import Counter

    reasons = Counter(t.plan.reason or str(t.plan.outcome) for t in res.tried)
    if not reasons:
        why = "there was no grasp to try"
    else:
        text, n = reasons.most_common(1)[0]
        why = f"{text} ({n} of {len(res.tried)} attempts)"
    print(f"reachgrasp: {res.scene}: no grasp has an arm path: {why}", file=sys.stderr)
    return 1


def register(subparsers) -> None:
    p = subparsers.add_parser("execute", help="try planned grasps with the motion planner and "
                                              "lift the first valid one in physics",
                              description=__doc__.split("\n\n")[0])
    p.add_argument("--scene", default=None,
                   help="scene file or bundled scene (default: the one named in the grasps "
                        "file)")
    p.add_argument("--grasps", required=True,
                   help="grasps.json of 'reachgrasp plan --scene' (grasps in the order to try)")
    add_execution_arguments(p)
    p.add_argument("--json", action="store_true", help="print the result as JSON on stdout")
    p.add_argument("-o", "--output", default="run.json", help="output JSON (default run.json)")
    p.add_argument("--quiet", action="store_true", help="print nothing on success")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from reachgrasp.workspace.prepare import prepare
    from reachgrasp.workspace.scene import load_scene

    check_outputs(args.output)  # before the work: a wrong -o fails in the first second
    grasps = read_grasp_file(args.grasps)  # every field checked
    name = args.scene or grasps.scene
    if not name:
        raise InputError("give --scene: the grasps file names no scene")
    scene = load_scene(str(name))
    check_scene(grasps, scene.name, scene.robot, scene.hand, scene.object_pose)
    ps = prepare(scene, arm_rule=False)  # the map is not used: motion and physics only
    grasps.check_planned_for(object=ps.obj.name)
    res = execute(ps, grasps, args)
    res.write_json(args.output)
    if args.json:
        json.dump(res.to_dict(), sys.stdout, indent=1)
        print()
    elif not args.quiet:
        print(f"{summary_line(res)} -> {args.output}")
    return no_path_status(res)
