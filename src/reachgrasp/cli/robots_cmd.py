"""``reachgrasp robots`` and ``reachgrasp ik``: list bundled robots (``robots init`` and
``robots check`` are in :mod:`reachgrasp.cli.robot_file_cmd`), solve one IK query."""

from __future__ import annotations

import argparse
import json

import numpy as np

from reachgrasp.cli.options import coordinate, limited
from reachgrasp.errors import InputError


def register(sub: argparse._SubParsersAction) -> None:
    from reachgrasp.cli.robot_file_cmd import add_parsers

    p = sub.add_parser("robots", help="list the bundled robots and their frames; write "
                                      "(init) or validate (check) a robot file")
    p.add_argument("--json", action="store_true", help="print JSON")
    p.set_defaults(func=cmd_robots)
    add_parsers(p.add_subparsers(dest="robots_action", metavar="{init,check}"))

    p = sub.add_parser("ik", help="collision-aware IK for one end-effector pose")
    p.add_argument("--robot", default="fetch",
                   help="bundled robot name, robot file (.yaml) or URDF path")
    p.add_argument("--link", default=None, help="tip link (default: the reachability link)")
    p.add_argument("--base", default=None, help="base link (URDF robots; default: the robot "
                                                 "file's)")
    p.add_argument("--tip", default=None, help="alias of --link for URDF robots")
    p.add_argument("--srdf", default=None, help="SRDF with disabled collision pairs")
    p.add_argument("--xyz", nargs=3, type=coordinate, required=True, metavar=("X", "Y", "Z"),
                   help="position in the base frame (m)")
    p.add_argument("--rpy", nargs=3, type=coordinate, default=[0.0, 0.0, 0.0],
                   metavar=("R", "P", "Y"), help="ZYX roll pitch yaw (rad)")
    p.add_argument("--seed", type=limited("seed"), default=0)
    p.add_argument("--no-collision", action="store_true", help="skip the collision check")
    p.add_argument("--json", action="store_true", help="print JSON")
    p.set_defaults(func=cmd_ik)


def cmd_robots(args) -> int:
    from reachgrasp.robots.registry import BUNDLED

    rows: list[dict] = [{"name": s.name, "base": s.base, "reach_link": s.reach_link,
                         "tool_link": s.tool_link,
                         "fixtures": [f["name"] for f in s.fixtures],
                         "hand": s.hand.hand if s.hand else None,
                         "hand_link": s.hand.link if s.hand else None,
                         "grid": s.grid if isinstance(s.grid, str) else None,
                         "file": s.source, "description": s.description}
                        for s in BUNDLED.values()]
    if args.json:
        print(json.dumps(rows, indent=2))
        return 0
    for r in rows:
        print(f"{r['name']:16} base={r['base']}  reach_link={r['reach_link']}  "
              f"tool={r['tool_link']}  hand={r['hand'] or '-'} on {r['hand_link'] or '-'}  "
              f"grid={r['grid'] or '-'}  fixtures={','.join(r['fixtures']) or '-'}")
        print(f"{'':16} {r['description']}")
    return 0


def cmd_ik(args) -> int:
    from dataclasses import replace

    from reachgrasp.robots.ik import IKSolver
    from reachgrasp.robots.registry import load_robot
    from reachgrasp.transforms import pose_from_xyz_rpy

    tip = args.link or args.tip
    robot = load_robot(args.robot, tip=tip, base=args.base, srdf=args.srdf)
    xyz, rpy = np.array(args.xyz), np.array(args.rpy)
    if not (np.all(np.isfinite(xyz)) and np.all(np.isfinite(rpy))):
        raise InputError("--xyz and --rpy must be finite numbers")
    T = pose_from_xyz_rpy(xyz, rpy)
    solver = IKSolver(robot.model, None if args.no_collision else robot.collision)
    if args.no_collision:
        solver.settings = replace(solver.settings, check_collision=False)
    res = solver.solve(T[None], seed=args.seed)
    ok = bool(res.success[0])
    out = {"reachable": ok,
           "q": [float(v) for v in res.q[0]] if ok else None,
           "joint_names": robot.model.joint_names,
           "position_error_m": _num(res.position_error[0]),
           "rotation_error_rad": _num(res.rotation_error[0]),
           "robot": robot.name, "base": robot.model.base, "link": robot.model.tip}
    if args.json:
        print(json.dumps(out))
    else:
        print(f"{robot.name}: {robot.model.tip} at xyz={xyz.tolist()} rpy={rpy.tolist()} -> "
              f"{'REACHABLE' if ok else 'unreachable'}")
        if ok:
            for n, v in zip(robot.model.joint_names, res.q[0], strict=True):
                print(f"  {n:24} {float(v): .5f}")
            print(f"  position error {out['position_error_m']:.2e} m, rotation error "
                  f"{out['rotation_error_rad']:.2e} rad")
    return 0


def _num(v: float) -> float | None:
    return float(v) if np.isfinite(v) else None
