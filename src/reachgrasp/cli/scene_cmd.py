"""``reachgrasp scenes``, ``reachgrasp rank`` and the scene mode of ``reachgrasp plan``.

``plan --scene S`` plans in a scene (robot, reachability map, hand, object pose, obstacles):
``--energy reachability`` (SA-Ours, default with a scene) or ``contact-potential`` (SA-C&P);
``--no-embed`` uses the plain field instead of the obstacle-embedded one. Every grasp in the
output carries ``pose_robot``, ``sdf``, ``ik_reachable``, ``q`` and ``joint_names``.
"""

from __future__ import annotations

import json
import sys
import time
from pathlib import Path

from reachgrasp.errors import InputError

ENERGY_ALIASES = {"contact-potential": "contact_potential", "sa-cp": "contact_potential",
                  "sa-ours": "reachability"}


def register(sub) -> None:
    p = sub.add_parser("scenes", help="list the bundled scenes")
    p.add_argument("--robot", default=None, help="only this robot's scenes")
    p.add_argument("--json", action="store_true")
    p.set_defaults(func=cmd_scenes)

    p = sub.add_parser("rank", help="rank a grasp list by reachability and quality")
    p.add_argument("grasps", help="grasps.json (ours) or a JSON list of hand poses")
    p.add_argument("--scene", required=True, help="scene file or bundled scene name")
    p.add_argument("--verify", action="store_true", help="run IK on every kept grasp")
    p.add_argument("--threshold", type=float, default=0.0, help="SDF threshold (grid cells)")
    p.add_argument("--no-embed", action="store_true", help="use the plain field")
    p.add_argument("--no-arm-rule", action="store_true",
                   help="embed obstacles by position only (the paper's rule)")
    p.add_argument("-o", "--output", default="ranked.json")
    p.add_argument("--quiet", action="store_true")
    p.set_defaults(func=cmd_rank)


def cmd_scenes(args) -> int:
    from reachgrasp.grasping.scene import bundled_scenes, load_scene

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


def run_plan_scene(args) -> int:
    """``plan --scene``: reachability-aware planning with the truth check."""
    from reachgrasp.grasping.annealing import SCHEDULES
    from reachgrasp.grasping.planner import PlannerConfig
    from reachgrasp.grasping.results import write_json_atomic
    from reachgrasp.grasping.scene import load_scene
    from reachgrasp.grasping.scene_planning import plan_scene, prepare, result_dict

    t0 = time.perf_counter()
    if args.table or args.material != "plastic":
        raise InputError("--table and --material do not apply with --scene (the scene file "
                         "gives the table and the object)")
    scene = load_scene(args.scene)
    if args.hand_given and args.hand != scene.hand:
        raise InputError(f"scene '{scene.name}' uses hand '{scene.hand}', not '{args.hand}'")
    energy = ENERGY_ALIASES.get(args.energy, args.energy)
    if energy == "contact_potential" and not args.energy_given:
        energy = "reachability"  # a scene means reachability-aware planning by default
    ps = prepare(scene, arm_rule=not args.no_arm_rule)
    cfg = PlannerConfig(steps=args.steps, seed=args.seed, schedule=SCHEDULES[args.schedule],
                        chains=args.chains, processes=args.processes, best_size=args.best,
                        candidates=max(args.candidates, args.best),
                        restarts=max(0, args.restarts), approach_retry=args.approach_retry)
    res = plan_scene(ps, energy=energy, embed=not args.no_embed, steps=args.steps,
                     seed=args.seed, config=cfg, select=args.select)
    d = result_dict(res, ps)
    write_json_atomic(args.output, d)
    if args.plot_energy:
        from reachgrasp.cli.plan_cmd import plot_energy_trace

        plot_energy_trace({f"{scene.name} ({energy})": (res.energy_trace, res.best_trace)},
                          args.plot_energy)
    if not args.quiet:
        n = len(res.grasps)
        reach = sum(t["ik_reachable"] for t in res.extras["truth"])
        print(f"{scene.name}: {n} grasps ({energy}{', plain field' if args.no_embed else ''}),"
              f" {reach}/{n} reachable by IK, {100 * res.force_closure_fraction:.0f}% force "
              f"closure; planning {res.seconds:.2f} s, verify "
              f"{res.extras['verify_seconds']:.2f} s ({time.perf_counter() - t0:.1f} s total)"
              f" -> {args.output}", file=sys.stdout)
    return 0


def cmd_rank(args) -> int:
    from reachgrasp.grasping.ranking import grasps_from_json, rank_grasps
    from reachgrasp.grasping.results import write_json_atomic
    from reachgrasp.grasping.scene import load_scene
    from reachgrasp.grasping.scene_planning import prepare

    p = Path(args.grasps)
    if not p.is_file():
        raise InputError(f"grasp file not found: {p}")
    try:
        data = json.loads(p.read_text())
    except json.JSONDecodeError as exc:
        raise InputError(f"{p} is not valid JSON: {exc.msg} (line {exc.lineno})") from None
    grasps = grasps_from_json(data)
    ps = prepare(load_scene(args.scene), arm_rule=not args.no_arm_rule)
    ranked, info = rank_grasps(ps, grasps, verify=args.verify, embed=not args.no_embed,
                               threshold=args.threshold)
    out = {"scene": ps.scene.name, "mode": "verified" if args.verify else "fast",
           "threshold": args.threshold, "joint_names": ps.robot.model.joint_names, **info,
           "grasps": []}
    for r in ranked:
        g = {k: v for k, v in (r.source or {}).items() if k != "pose_object"}
        g.update(rank_input_index=r.index, pose_object=r.pose_object.tolist(),
                 pose_robot=r.pose_robot.tolist(), sdf=r.sdf, epsilon=r.epsilon,
                 score=r.score, kept=r.kept)
        if args.verify:
            g.update(ik_reachable=r.ik_reachable, q=r.q)
        out["grasps"].append(g)
    write_json_atomic(args.output, out)
    if not args.quiet:
        extra = (f", {sum(bool(r.ik_reachable) for r in ranked)} reachable by IK "
                 f"({info['verify_seconds']:.2f} s)") if args.verify else ""
        print(f"{info['n']} grasps ranked in {info['fast_seconds'] * 1000:.1f} ms: "
              f"{info['kept']} above SDF {args.threshold}{extra} -> {args.output}")
    return 0
