"""``reachgrasp scenes`` (the bundled scenes) and ``reachgrasp rank`` (rank a grasp list by
reachability and quality in a scene)."""

from __future__ import annotations

import json

from reachgrasp.cli.options import add_robust_arguments, coordinate, robust_config
from reachgrasp.cli.outputs import check_outputs
from reachgrasp.errors import InputError


def register(sub) -> None:
    p = sub.add_parser("scenes", help="list the bundled scenes")
    p.add_argument("--robot", default=None, help="only this robot's scenes")
    p.add_argument("--json", action="store_true")
    p.set_defaults(func=cmd_scenes)

    p = sub.add_parser("rank", help="rank a grasp list by reachability and quality")
    p.add_argument("grasps", help="grasps.json (ours) or a JSON list of hand poses")
    p.add_argument("--scene", required=True, help="scene file or bundled scene name")
    p.add_argument("--verify", action="store_true", help="run IK on every kept grasp")
    p.add_argument("--threshold", type=coordinate, default=0.0, help="SDF threshold (grid cells)")
    p.add_argument("--no-embed", action="store_true", help="use the plain field")
    p.add_argument("--no-arm-rule", action="store_true",
                   help="embed obstacles by position only (the paper's rule)")
    p.add_argument("--force", action="store_true",
                   help="rank grasps the file says were planned for another scene, robot, "
                        "hand or object (refused by default)")
    p.add_argument("--order", choices=["score", "robust"], default="score",
                   help="'score' (default): epsilon plus a reachability bonus; 'robust': by "
                        "robust quality (the useful selection's order), ties by SDF")
    add_robust_arguments(p)
    p.add_argument("-o", "--output", default="ranked.json")
    p.add_argument("--quiet", action="store_true")
    p.set_defaults(func=cmd_rank)


def cmd_scenes(args) -> int:
    from reachgrasp.robots.registry import BUNDLED
    from reachgrasp.workspace.scene import bundled_scenes, load_scene

    if args.robot is not None and args.robot not in BUNDLED:
        raise InputError(f"unknown robot '{args.robot}' (bundled: {', '.join(BUNDLED)})")
    rows = []
    for name in bundled_scenes():
        if args.robot and not name.startswith(args.robot + "/"):
            continue
        sc = load_scene(name)
        rows.append({"name": name, "robot": sc.robot, "hand": sc.hand,
                     "object": sc.object_spec, "xyz": sc.object_pose[:3, 3].round(3).tolist(),
                     "obstacles": len(sc.obstacles), "table": sc.table is not None})
    if args.json:
        print(json.dumps(rows, indent=1))
    else:
        for r in rows:
            print(f"{r['name']:30} {r['object']:24} at {r['xyz']}  obstacles={r['obstacles']}")
    return 0


def cmd_rank(args) -> int:
    from reachgrasp.grasp_file import read_grasp_file
    from reachgrasp.grasping.results import write_json_atomic
    from reachgrasp.workspace.prepare import prepare
    from reachgrasp.workspace.ranking import grasps_from_json, rank_grasps
    from reachgrasp.workspace.scene import load_scene

    check_outputs(args.output)
    gf = read_grasp_file(args.grasps, "grasp file")
    grasps = grasps_from_json(gf)
    scene = load_scene(args.scene)
    hint = " (give --force to rank them anyway)"
    if not args.force:
        gf.check_planned_for(hint, scene=scene.name, robot=scene.robot, hand=scene.hand)
    ps = prepare(scene, arm_rule=not args.no_arm_rule)
    if not args.force:
        gf.check_planned_for(hint, object=ps.obj.name)
    robust = robust_config(args) if args.order == "robust" else None
    if robust is False:
        raise InputError("--order robust needs --robust-samples of at least 1")
    ranking = rank_grasps(ps, grasps, verify=args.verify, embed=not args.no_embed,
                          threshold=args.threshold, robust=robust or None)
    out = {"scene": ps.scene.name, "mode": "verified" if args.verify else "fast",
           "order": args.order,
           "threshold": args.threshold, "joint_names": ps.robot.model.joint_names,
           "fast_seconds": ranking.fast_seconds, "verify_seconds": ranking.verify_seconds,
           "n": ranking.n, "kept": ranking.kept, "grasps": []}
    for r in ranking.grasps:
        g = {k: v for k, v in (r.source or {}).items() if k != "pose_object"}
        g.update(rank_input_index=r.index, pose_object=r.pose_object.tolist(),
                 pose_robot=r.pose_robot.tolist(), sdf=r.sdf, epsilon=r.epsilon,
                 score=r.score, kept=r.kept)
        if args.order == "robust":
            g["robust_quality"] = r.robust.to_dict() if r.robust is not None else None
        if args.verify:
            g.update(ik_reachable=r.ik_reachable, q=r.q)
        out["grasps"].append(g)
    write_json_atomic(args.output, out)
    if not args.quiet:
        extra = (f", {sum(bool(r.ik_reachable) for r in ranking.grasps)} reachable by IK "
                 f"({ranking.verify_seconds:.2f} s)") if args.verify else ""
        print(f"{ranking.n} grasps ranked in {ranking.fast_seconds * 1000:.1f} ms: "
              f"{ranking.kept} above SDF {args.threshold}{extra} -> {args.output}")
    return 0
