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
    p.add_argument("--current", nargs="+", type=coordinate, default=None, metavar="Q",
                   help="current joint values (rad or m, chain order): the solution nearest "
                        "them is preferred (default: the robot's ready pose)")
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
    m = robot.model
    ref = _reference(robot, args.current)
    solver = IKSolver(m, None if args.no_collision else robot.collision)
    if args.no_collision:
        solver.settings = replace(solver.settings, check_collision=False)
    res = solver.solve(T[None], seeds=ref[None], seed=args.seed)
    ok = bool(res.success[0])
    q = nearest_equivalent(m, res.q[0], ref) if ok else None
    out = {"reachable": ok,
           "q": [float(v) for v in q] if q is not None else None,
           "joint_names": m.joint_names,
           "position_error_m": _num(res.position_error[0]),
           "rotation_error_rad": _num(res.rotation_error[0]),
           "reason": None if ok else _why_not(solver, robot, T, res, args.seed),
           "robot": robot.name, "base": m.base, "link": m.tip}
    if args.json:
        print(json.dumps(out))
    else:
        print(f"{robot.name}: {robot.model.tip} at xyz={xyz.tolist()} rpy={rpy.tolist()} -> "
              f"{'REACHABLE' if ok else 'unreachable'}")
        if not ok:
            print(f"  {out['reason']}")
        if q is not None:
            for n, v in zip(robot.model.joint_names, q, strict=True):
                print(f"  {n:24} {float(v): .5f}")
            print(f"  position error {out['position_error_m']:.2e} m, rotation error "
                  f"{out['rotation_error_rad']:.2e} rad")
    return 0


def _reference(robot, current) -> np.ndarray:
    """The configuration IK stays near: ``--current`` (checked) or the ready pose."""
    m = robot.model
    if current is None:
        return robot.ready_configuration()
    q = np.asarray(current, float)
    if q.shape != (m.dof,) or not np.all(np.isfinite(q)):
        raise InputError(f"--current needs {m.dof} finite values ({', '.join(m.joint_names)})")
    if not m.within_limits(q):
        raise InputError("--current is outside the joint limits")
    return q


def nearest_equivalent(m, q: np.ndarray, ref: np.ndarray) -> np.ndarray:
    """``q`` with each revolute joint moved by whole turns toward ``ref`` (same pose, same
    collisions) while it stays within the limits."""
    q = np.array(q, float)
    rev = [i for i, j in enumerate(m.joints) if j.kind in ("revolute", "continuous")]
    for i in rev:
        k = np.round((ref[i] - q[i]) / (2 * np.pi))
        for t in (k, k - np.sign(k) if k else 0):
            v = q[i] + 2 * np.pi * t
            if m.lower[i] - 1e-9 <= v <= m.upper[i] + 1e-9:
                q[i] = v
                break
    return q


def _why_not(solver, robot, T, res, seed: int) -> str:
    """One line: why IK found no solution for ``T``."""
    from dataclasses import replace

    if int(res.attempts[0]) == 0:
        return ("outside the tip's sampled workspace (position or tool direction): no "
                "configuration within the joint limits reaches it")
    if solver.collision is None or not solver.settings.check_collision:
        return (f"IK did not converge in {int(res.attempts[0])} starts (closest: position "
                f"error {float(res.position_error[0]):.3g} m)")
    free = replace(solver.settings, check_collision=False)
    r2 = solver.solve(T[None], seed=seed, settings=free)
    if not bool(r2.success[0]):
        return (f"IK did not converge in {int(res.attempts[0])} starts (closest: position "
                f"error {float(res.position_error[0]):.3g} m)")
    pairs = sorted(tuple(sorted(p)) for p in solver.collision.colliding_pairs(r2.q[0]))
    what = f" ({pairs[0][0]} with {pairs[0][1].removeprefix('fixture:')})" if pairs else ""
    return f"every solution found is in collision{what}"


def _num(v: float) -> float | None:
    return float(v) if np.isfinite(v) else None
