"""``reachgrasp base-map``, and ``plan --scene`` on a scene whose base is free.

Examples::

    reachgrasp base-map room.yaml -o base.png          # where the robot can stand
    reachgrasp plan --scene room.yaml -o grasps.json   # base pose and grasps together
    reachgrasp plan --scene room.yaml --execute -o run.json

A scene with ``frame: world`` and ``base: {region, yaw}`` (a mobile robot) is planned by
:mod:`reachgrasp.workspace.base_placement`: grasps.json gains ``base_pose_world`` (the chosen
base, 4x4 in the world) and ``base_poses`` (ranked, each with the grasps it reaches), and
every grasp carries ``base_pose_world``, ``pose_world`` (hand root in the world),
``pose_base`` (hand root in the base frame), ``pose_robot``, ``q`` and ``joint_names``.
"""

from __future__ import annotations

import argparse
import sys
import time

from reachgrasp.cli.options import positive_real
from reachgrasp.cli.outputs import check_picture
from reachgrasp.errors import InputError

__all__ = ["register", "run_base_map", "run_mobile_plan", "view_at_base"]


def register(subparsers) -> None:
    p = subparsers.add_parser("base-map", help="floor map of where a mobile robot can stand "
                              "to grasp the scene's object",
                              description=__doc__.split("\n\n")[0])
    p.add_argument("scene", help="scene file or bundled scene with frame: world and a free "
                                 "base")
    p.add_argument("-o", "--output", default="base.png", help="picture (default base.png)")
    p.add_argument("--step", type=positive_real, default=0.05,
                   help="base grid step (m, default 0.05)")
    p.add_argument("--quiet", action="store_true", help="print nothing on success")
    p.set_defaults(func=run_base_map)


def run_base_map(args: argparse.Namespace) -> int:
    from reachgrasp.viewers.base_map_plot import plot_base_map
    from reachgrasp.workspace import resources
    from reachgrasp.workspace.base_placement import (
        PlacementConfig,
        base_map,
        footprint_of,
        region_error,
    )
    from reachgrasp.workspace.scene import load_scene

    check_picture(args.output)
    t0 = time.perf_counter()
    scene = load_scene(args.scene)
    if scene.base is None:
        raise InputError(f"scene '{scene.name}' has a fixed base: base-map needs "
                         "'frame: world' and 'base: {region, yaw}'")
    cfg = PlacementConfig(step=args.step)
    bm = base_map(scene, cfg)
    ranked = bm.ranked(cfg.poses, cfg.separation, cfg.yaw_separation)
    if not ranked:
        raise region_error(scene, bm)
    radius, _ = footprint_of(resources.robot(scene.robot))
    poses = [(x, y, a) for x, y, a, _ in ranked]
    plot_base_map(scene, bm, args.output, radius, poses=poses, chosen=poses[0])
    if not args.quiet:
        x, y, a = poses[0]
        print(f"{scene.name}: {int(bm.free.sum())}/{bm.free.size} cells with a clear "
              f"footprint, {bm.candidates} hand poses scored; best base x {x:.2f} m, "
              f"y {y:.2f} m, yaw {a:.2f} rad ({time.perf_counter() - t0:.2f} s) -> "
              f"{args.output}")
    return 0


def run_mobile_plan(args: argparse.Namespace, scene) -> int:
    """``plan --scene`` for a scene with a free base (see the module docstring)."""
    from reachgrasp.cli.options import planner_config
    from reachgrasp.grasping.energies import canonical_name
    from reachgrasp.workspace.base_placement import place_base
    from reachgrasp.workspace.planning import selection_defaults

    t0 = time.perf_counter()
    if args.select != "useful" or args.no_embed or (
            args.energy is not None and canonical_name(args.energy) != "reachability"):
        raise InputError("a scene with a free base is planned with the useful selection, "
                         "the reachability energy and the embedded map (no --select, "
                         "--energy or --no-embed)")
    if args.plot_energy:
        raise InputError("--plot-energy does not apply to a scene with a free base")
    cfg = planner_config(args, selection_defaults("useful"))
    pickers: dict[int, object] = {}
    factory = None
    if args.execute:
        from reachgrasp.cli.execute_cmd import execution_config
        from reachgrasp.motion.precheck import ApproachCheck
        from reachgrasp.picking.execution import Picker

        ecfg = execution_config(args)

        def factory(ps):
            pk = Picker(ps, ecfg)
            pickers[id(ps)] = pk
            return ApproachCheck(pk.motion)

    res = place_base(scene, planner=cfg, accept_factory=factory,
                     arm_rule=not args.no_arm_rule)
    ex = None
    if args.execute:
        from reachgrasp.grasping.results import write_json_atomic

        ex = pickers[id(res.prepared)].run(res.plan)  # type: ignore[attr-defined]
        write_json_atomic(args.output, {**res.to_dict(), "execution": ex.to_dict()})
    else:
        res.write_json(args.output)
    if not args.quiet:
        b = res.best
        print(f"{scene.name}: base x {b.x:.2f} m, y {b.y:.2f} m, yaw {b.yaw:.2f} rad "
              f"({res.tried} tried, {len(res.poses)} kept), {b.n_useful} useful grasps; "
              f"map {res.seconds['map']:.2f} s, planning {res.seconds['plan']:.2f} s "
              f"({time.perf_counter() - t0:.1f} s total) -> {args.output}", file=sys.stdout)
        if ex is not None:
            from reachgrasp.cli.execute_cmd import summary_line

            print(summary_line(ex), file=sys.stdout)
    return 0


def view_at_base(scene, grasps_path: str | None):
    """``reachgrasp view`` of a free-base scene: the scene seen from the chosen base of a
    grasps.json of ``plan --scene`` (``base_pose_world``), with the grasps in that base's
    frame; returns ``(scene, grasps mapping)``."""
    import json

    import numpy as np

    from reachgrasp.errors import FileFormatError
    from reachgrasp.workspace.base_placement import scene_at

    if grasps_path is None:
        raise InputError(f"scene '{scene.name}' has a free base: view it with --grasps from "
                         "'reachgrasp plan --scene' (the base pose it chose)")
    try:
        with open(grasps_path) as fh:
            d = json.load(fh)
    except (OSError, json.JSONDecodeError, UnicodeDecodeError) as exc:
        raise FileFormatError(f"cannot read grasps file {grasps_path}: {exc}") from None
    raw = d.get("base_pose_world") if isinstance(d, dict) else None
    try:
        B = np.asarray(raw, dtype=float)
    except (TypeError, ValueError):
        B = np.zeros(0)
    if raw is None or B.shape != (4, 4) or not np.all(np.isfinite(B)):
        raise InputError(f"grasps file {grasps_path} has no 'base_pose_world' (4x4): plan "
                         "the free-base scene with 'reachgrasp plan --scene' first")
    grasps = [dict(g, pose_world=g["pose_base"]) if isinstance(g, dict) and "pose_base" in g
              else g for g in d.get("grasps") or []]
    return scene_at(scene, B), {**d, "grasps": grasps}
