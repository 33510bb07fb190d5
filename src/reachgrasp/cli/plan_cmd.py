"""``reachgrasp plan``: plan grasps of an object with a hand, or in a scene.

Examples::

    reachgrasp plan --hand barrett --object ycb:006_mustard_bottle --steps 10000 --seed 0 \\
        -o grasps.json --plot-energy energy.png
    reachgrasp plan --scene fetch/crowded -o grasps.json

With ``--scene`` the planner uses the scene's robot, map, hand, object pose and obstacles,
the reachability energy (SA-Ours) unless ``--energy`` says otherwise, and every grasp in the
output carries ``pose_robot``, ``sdf``, ``ik_reachable``, ``q`` and ``joint_names``.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

from reachgrasp.cli.options import (
    add_planner_arguments,
    add_robust_arguments,
    planner_config,
    robust_config,
)
from reachgrasp.cli.outputs import check_outputs, check_picture
from reachgrasp.errors import InputError

__all__ = ["register", "run"]


def _add_arguments(p: argparse.ArgumentParser) -> None:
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
    p.add_argument("--material", default=None, help="object material (default plastic)")
    p.add_argument("--energy", default=None,
                   help="registered energy name or alias: contact_potential (SA-C&P, sa-cp; "
                        "the default without a scene) or reachability (SA-Ours, sa-ours; the "
                        "default with one)")
    add_planner_arguments(p)
    p.add_argument("--select", choices=["useful", "verified", "energy"], default="useful",
                   help="with --scene: 'useful' (default) checks each force-closure "
                        "candidate by collision-aware IK while planning and returns the "
                        "useful ones (reachable and in force closure) first, by robust "
                        "quality; 'verified' "
                        "checks twice --best grasps by IK after planning and returns the "
                        "reachable ones first; 'energy' returns the planner's order (the "
                        "paper's method)")
    add_robust_arguments(p)
    p.add_argument("--table", action="store_true",
                   help="add a table top at the object's lowest point")
    p.add_argument("-o", "--output", default="grasps.json",
                   help="output JSON (default grasps.json)")
    p.add_argument("--plot-energy", metavar="PNG", default=None,
                   help="write a plot of the annealing energy over steps")
    p.add_argument("--quiet", action="store_true", help="print nothing on success")
    p.add_argument("--server", metavar="URL", default=None,
                   help="with --scene: ask a running 'reachgrasp serve' at URL (e.g. "
                        "http://127.0.0.1:8642) instead of planning here; same grasps.json")
    p.add_argument("--token-file", metavar="FILE", default=None,
                   help="with --server: the service token in FILE's first line (default: "
                        "$REACHGRASP_TOKEN_FILE, else $REACHGRASP_TOKEN)")
    p.add_argument("--execute", action="store_true",
                   help="with --scene: then try the grasps in order with the motion planner "
                        "and lift the first valid one (as 'reachgrasp execute'); the output "
                        "gains 'execution'. With the useful selection, a grasp then also needs "
                        "a clear pre-grasp and straight approach to count as useful, and each "
                        "grasp is proven by a hand-level lift before it is tried (--no-prove "
                        "to skip)")
    from reachgrasp.cli.execute_cmd import add_execution_arguments

    add_execution_arguments(p, prove_default=True)


def register(subparsers) -> None:
    p = subparsers.add_parser("plan", help="plan grasps of an object with a hand",
                              description=__doc__.split("\n\n")[0])
    _add_arguments(p)
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    check_outputs(args.output, args.plot_energy)
    check_picture(args.plot_energy, "--plot-energy")
    if args.server is not None:
        return _run_server(args)
    if args.token_file is not None:
        raise InputError("--token-file only applies with --server")
    if args.scene is not None:
        if args.object is not None:
            raise InputError("give either --scene or --object, not both")
        return _run_scene(args)
    if args.object is None:
        raise InputError("plan needs --object (or --scene)")
    if args.no_embed or args.no_arm_rule or args.execute:
        raise InputError("--no-embed, --no-arm-rule and --execute only apply with --scene")
    return _run_object(args)


def _plot(args, label: str, res) -> None:
    if args.plot_energy:
        from reachgrasp.viewers.plots import plot_energy_trace

        plot_energy_trace({label: (res.energy_trace, res.best_trace)}, args.plot_energy)


def _run_object(args: argparse.Namespace) -> int:
    from reachgrasp.grasping.hands import load_hand
    from reachgrasp.grasping.objects import load_object
    from reachgrasp.grasping.planner import GraspPlanner

    t0 = time.perf_counter()
    hand = load_hand("barrett" if args.hand is None else args.hand)
    obj = load_object(args.object, material="plastic" if args.material is None else args.material)
    energy = "contact_potential" if args.energy is None else args.energy
    planner = GraspPlanner(hand, obj, energy, table=args.table,
                           config=planner_config(args))
    result = planner.plan()
    result.write_json(args.output)
    _plot(args, f"{result.hand} / {result.object['name']}", result)
    if not args.quiet:
        fc = result.force_closure_fraction
        print(f"{result.hand} on {result.object['name']}: {len(result.grasps)} grasps, "
              f"{100 * fc:.0f}% force closure, {result.steps} steps in "
              f"{result.anneal_seconds:.2f} s annealing ({time.perf_counter() - t0:.2f} s total)"
              f" -> {args.output}", file=sys.stdout)
    return 0


def _run_scene(args: argparse.Namespace) -> int:
    from reachgrasp.grasping.energies import canonical_name
    from reachgrasp.workspace.planning import plan_scene, selection_defaults
    from reachgrasp.workspace.prepare import prepare
    from reachgrasp.workspace.scene import load_scene

    t0 = time.perf_counter()
    if args.table or args.material is not None:
        raise InputError("--table and --material do not apply with --scene (the scene file "
                         "gives the table and the object)")
    scene = load_scene(args.scene)
    if args.hand is not None and args.hand != scene.hand:
        raise InputError(f"scene '{scene.name}' uses hand '{scene.hand}', not '{args.hand}'")
    if scene.base is not None:  # a free base: chosen with the grasps
        from reachgrasp.cli.base_cmd import run_mobile_plan

        return run_mobile_plan(args, scene)
    energy = canonical_name("reachability" if args.energy is None else args.energy)
    ps = prepare(scene, arm_rule=not args.no_arm_rule)
    cfg = planner_config(args, selection_defaults(args.select))
    picker = accept = None
    if args.execute:
        from reachgrasp.cli.execute_cmd import execution_config
        from reachgrasp.motion.precheck import ApproachCheck
        from reachgrasp.picking.execution import Picker

        picker = Picker(ps, execution_config(args))
        accept = ApproachCheck(picker.motion) if args.select == "useful" else None
    res = plan_scene(ps, energy=energy, embed=not args.no_embed, config=cfg,
                     select=args.select, accept=accept, robust=robust_config(args, cfg.seed))
    # where the view finds the scene and how it tells the robot again
    res.scene_file = str(Path(args.scene).resolve()) if Path(args.scene).is_file() else None
    res.robot_model = ps.robot.model.model_hash
    executed = _execute(args, res, picker)
    _plot(args, f"{scene.name} ({energy})", res.plan)
    if not args.quiet:
        robust_s = f", robust {res.robust_seconds:.2f} s" if res.robust else ""
        n = len(res.grasps)
        reach = sum(c.ik_reachable for c in res.checks)
        print(f"{scene.name}: {n} grasps ({energy}{', plain field' if args.no_embed else ''}),"
              f" {reach}/{n} reachable by IK, {100 * res.plan.force_closure_fraction:.0f}% "
              f"force closure, {sum(res.useful)}/{n} useful{_robust_summary(res)}; planning "
              f"{res.plan.seconds:.2f} s, verify "
              f"{res.verify_seconds:.2f} s{robust_s} ({time.perf_counter() - t0:.1f} s total)"
              f" -> {args.output}", file=sys.stdout)
        if executed is not None:
            from reachgrasp.cli.execute_cmd import summary_line

            print(summary_line(executed), file=sys.stdout)
    if executed is not None:
        from reachgrasp.cli.execute_cmd import no_path_status

        return no_path_status(executed)
    return 0


def _robust_summary(res) -> str:
    """``, robust quality of the first ...`` for the summary line ('' when not computed)."""
    if not res.robust:
        return ""
    r = res.robust[0]
    return (f", first grasp robust quality {r.score:.4f} (P(force closure) "
            f"{r.force_closure_probability:.2f})")


def _execute(args: argparse.Namespace, res, picker):
    """Write the grasps (with ``execution`` when ``--execute``, run by ``picker``); the
    execution result."""
    if picker is None:
        res.write_json(args.output)
        return None
    from reachgrasp.grasping.results import write_json_atomic

    ex = picker.run(res)
    write_json_atomic(args.output, {**res.to_dict(), "execution": ex.to_dict()})
    return ex


def _run_server(args: argparse.Namespace) -> int:
    """The scene plan of a running service (see :mod:`reachgrasp.service.schema`)."""
    from reachgrasp.grasping.results import write_json_atomic
    from reachgrasp.service.client import client_token, request
    from reachgrasp.service.schema import plan_body
    from reachgrasp.workspace.planning import selection_defaults

    if args.scene is None or args.object is not None:
        raise InputError("--server plans a --scene (not an --object)")
    local_only = {"--no-arm-rule": args.no_arm_rule, "--plot-energy": args.plot_energy,
                  "--table": args.table, "--material": args.material is not None,
                  "--chains": args.chains != 1, "--processes": args.processes is not None,
                  "--schedule": args.schedule != "default", "--execute": args.execute}
    bad = [k for k, v in local_only.items() if v]
    if bad:
        raise InputError(f"{', '.join(bad)} cannot be used with --server")
    t0 = time.perf_counter()
    scene = args.scene
    if Path(scene).is_file():  # a local scene file travels as its contents
        from reachgrasp.fileio import read_yaml

        scene = read_yaml(scene, "scene file")
    body = plan_body(scene, planner_config(args, selection_defaults(args.select)),
                     args.select, args.energy, embed=not args.no_embed)
    res = request(args.server, "/plan", body, token=client_token(args.token_file))
    write_json_atomic(args.output, res)
    if not args.quiet:
        g = res.get("grasps", [])
        reach = sum(bool(x.get("ik_reachable")) for x in g)
        print(f"{res.get('scene')}: {len(g)} grasps from {args.server}, {reach}/{len(g)} "
              f"reachable by IK ({time.perf_counter() - t0:.2f} s) -> {args.output}")
    return 0
