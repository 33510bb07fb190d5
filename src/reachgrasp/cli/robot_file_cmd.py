"""``reachgrasp robots init`` (write a starting robot file) and ``reachgrasp robots check``
(validate one and print what it found)."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import numpy as np

from reachgrasp.errors import InputError, ModelError

__all__ = ["add_parsers", "cmd_init", "cmd_check", "robot_check"]


def add_parsers(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("init", help="write a starting robot file for a URDF")
    p.add_argument("urdf", help="URDF file (meshes resolved relative to it)")
    p.add_argument("--base", required=True, help="base link: the frame of maps and scenes")
    p.add_argument("--tip", required=True,
                   help="reachability link (the link whose poses the map stores)")
    p.add_argument("--srdf", default=None, help="SRDF (disabled collision pairs, group states)")
    p.add_argument("--hand", default=None,
                   help="hand name (barrett, fetch_gripper, panda_gripper) or hand YAML path")
    p.add_argument("--hand-link", default=None,
                   help="robot link the hand root is mounted on (default: --tip)")
    p.add_argument("--tool", default=None, help="tool point link (default: --tip)")
    p.add_argument("--name", default=None, help="robot name (default: the URDF's stem)")
    p.add_argument("-o", "--output", required=True, help="robot file to write (.yaml)")
    p.add_argument("--force", action="store_true", help="overwrite an existing file")
    p.set_defaults(func=cmd_init)

    p = sub.add_parser("check", help="validate a robot file; print chain, joints, collision "
                                     "pairs and hand mount")
    p.add_argument("file", help="robot file (.yaml) or bundled robot name")
    p.add_argument("--json", action="store_true", help="print JSON")
    p.set_defaults(func=cmd_check)


def _write_atomic(path: Path, text: str) -> None:
    from reachgrasp.fileio import atomic_write

    with atomic_write(path, "w", what="robot file") as fh:
        fh.write(text)


def init_spec(urdf: str, base: str, tip: str, *, srdf: str | None = None,
              hand: str | None = None, hand_link: str | None = None, tool: str | None = None,
              name: str | None = None):
    """A :class:`RobotSpec` for a URDF, checked by loading it (links, hand); the ready pose
    is the SRDF's group_state ``ready`` or ``home`` when it has one."""
    from reachgrasp.robots.description import HandMount, RobotSpec, parse_group_states
    from reachgrasp.robots.registry import load_robot

    up = Path(urdf)
    if not up.is_file():
        raise ModelError(f"URDF file not found: {up}")
    sp = Path(srdf) if srdf else None
    if sp is not None and not sp.is_file():
        raise ModelError(f"SRDF file not found: {sp}")
    ready: dict[str, float] = {}
    if sp is not None:
        states = parse_group_states(sp.read_text(errors="replace"))
        for key in ("ready", "home"):
            if key in states:
                ready = states[key]
                break
    mount = None
    if hand is not None:
        hp = Path(hand)
        hname = str(hp.resolve()) if hand.endswith((".yaml", ".yml")) and hp.is_file() else hand
        mount = HandMount(hname, hand_link or tip)
    spec = RobotSpec(name=name or up.stem, urdf=str(up.resolve()),
                     srdf=str(sp.resolve()) if sp else None, base=base, reach_link=tip,
                     tool_link=tool or tip, hand=mount, ready=ready,
                     description=f"{name or up.stem} (from {up.name})")
    robot = load_robot(spec)  # links, ready joints
    if mount is not None:
        _check_hand(robot, mount)
    return spec


def _check_hand(robot, mount) -> dict:
    from reachgrasp.grasping.hands import load_hand

    m = robot.model
    k, _ = m.frame_of(mount.link)
    if k != m.n_frames - 1:
        raise ModelError(f"hand link '{mount.link}' does not move rigidly with the "
                         f"reachability link '{m.tip}'")
    hand = load_hand(mount.hand)
    return {"hand": hand.name, "link": mount.link, "dofs": len(hand.dof_names),
            "joints": len(hand.joint_names)}


def cmd_init(args) -> int:
    from reachgrasp.robots.description import description_text

    out = Path(args.output)
    if not out.name.endswith((".yaml", ".yml")):
        raise InputError(f"robot file must end in .yaml: {out}")
    if out.exists() and not args.force:
        raise InputError(f"{out} exists (use --force to overwrite)")
    if not out.parent.is_dir():
        raise InputError(f"folder {out.parent} does not exist")
    spec = init_spec(args.urdf, args.base, args.tip, srdf=args.srdf, hand=args.hand,
                     hand_link=args.hand_link, tool=args.tool, name=args.name)
    header = ("reachgrasp robot file (written by 'reachgrasp robots init'; edit me).\n"
              "Keys: urdf/srdf (paths relative to this file), base, reach_link, tool,\n"
              "hand {name, link, xyz, rpy}, defaults, fixtures [shapes, base frame],\n"
              "grid (preset, grid file or mapping; default: from the robot's reach),\n"
              "ready {joint: value} or an SRDF group_state name, margin (m).\n"
              "Check it with: reachgrasp robots check " + out.name)
    _write_atomic(out, description_text(spec, out.parent.resolve(), header))
    print(f"wrote {out}: {spec.name}, {spec.base} -> {spec.reach_link}"
          f"{', hand ' + spec.hand.hand if spec.hand else ''}")
    return 0


def robot_check(name_or_path: str) -> dict:
    """What ``robots check`` prints, as a mapping (chain, joints, pairs, hand, grid)."""
    from reachgrasp.reachability.grid_default import robot_grid
    from reachgrasp.reachability.grid_file import grid_key
    from reachgrasp.robots.registry import load_robot, resolve_spec
    from reachgrasp.transforms import pose_to_xyz_rpy

    spec = resolve_spec(name_or_path)
    robot = load_robot(spec)
    m, col = robot.model, robot.collision
    hand = None
    if spec.hand is not None:
        hand = _check_hand(robot, spec.hand)
        hand["mount_xyz_rpy"] = [round(float(v), 6) for v in pose_to_xyz_rpy(spec.hand.pose)]
    q = robot.ready_configuration()
    ready_free = not bool(col.in_collision(q))
    pairs = [] if ready_free else sorted(sorted(p) for p in col.colliding_pairs(q))
    grid = robot_grid(robot)
    fixtures = [f.name for f in robot.fixtures]
    return {
        "name": robot.name, "file": spec.source, "urdf": spec.urdf, "srdf": spec.srdf,
        "chain": m.frame_links + ([m.tip] if m.frame_links[-1] != m.tip else []),
        "base": m.base, "reach_link": m.tip,
        "tool_link": spec.tool_link, "dof": m.dof,
        "joints": [{"name": j.name, "kind": j.kind, "lower": j.lower, "upper": j.upper}
                   for j in m.joints],
        "links_with_geometry": len(m.link_geometry), "fixtures": fixtures,
        "collision_pairs": {
            "checked": len(col.link_pairs),
            "self": sum(not b.startswith("fixture:") for _, b in col.link_pairs),
            "fixture": sum(b.startswith("fixture:") for _, b in col.link_pairs),
            "disabled_by_srdf": len(m.disabled_pairs),
            "disabled_touching_at_zero": len(col.default_disabled),
            "margin_m": col.margin},
        "hand": hand,
        "ready": {"q": [float(v) for v in q], "named": bool(spec.ready),
                  "collision_free": ready_free, "colliding_pairs": pairs},
        "grid": {"name": grid_key(grid), "shape": list(grid.shape), "cells": grid.n_cells,
                 "source": "robot file" if spec.grid is not None else "derived from reach",
                 "x": [grid.x_min, grid.x_max], "y": [grid.y_min, grid.y_max],
                 "z": [grid.z_min, grid.z_max]},
    }


def _ready_status(r: dict) -> int:
    """1 (with one line on stderr) when the ready pose collides: motion planning and
    execution start there and refuse it."""
    rd = r["ready"]
    if rd["collision_free"]:
        return 0
    what = " ({} with {})".format(*rd["colliding_pairs"][0]) if rd["colliding_pairs"] else ""
    print(f"reachgrasp: robots check: the ready pose of '{r['name']}' is in collision{what}; "
          "give a collision-free 'ready' in the robot file", file=sys.stderr)
    return 1


def cmd_check(args) -> int:
    r = robot_check(args.file)
    if args.json:
        print(json.dumps(r, indent=1))
        return _ready_status(r)
    print(f"{r['name']}: {r['file']}")
    print(f"  urdf {r['urdf']}" + (f"\n  srdf {r['srdf']}" if r["srdf"] else ""))
    print(f"  chain {' -> '.join(r['chain'])} ({r['dof']} joints); tool {r['tool_link']}")
    for j in r["joints"]:
        print(f"    {j['name']:28} {j['kind']:10} [{j['lower']: .4f}, {j['upper']: .4f}]")
    cp = r["collision_pairs"]
    print(f"  collision pairs: {cp['checked']} checked ({cp['self']} self, {cp['fixture']} "
          f"fixture), {cp['disabled_by_srdf']} disabled by the SRDF, "
          f"{cp['disabled_touching_at_zero']} touching at the zero pose; margin "
          f"{cp['margin_m']} m; fixtures {', '.join(r['fixtures']) or '-'}")
    h = r["hand"]
    if h is None:
        print("  hand: none (scenes must name 'hand' and 'hand_link')")
    else:
        print(f"  hand {h['hand']} ({h['dofs']} DOF) on {h['link']} at xyz rpy "
              f"{h['mount_xyz_rpy']}")
    rd = r["ready"]
    print(f"  ready pose {'named' if rd['named'] else 'default (zero clipped)'}: "
          f"{np.round(rd['q'], 4).tolist()}, "
          f"{'collision-free' if rd['collision_free'] else 'IN COLLISION'}")
    g = r["grid"]
    print(f"  grid {g['name']} ({g['source']}): {' x '.join(map(str, g['shape']))} = "
          f"{g['cells']:,} cells, x {g['x']}, y {g['y']}, z {g['z']} m")
    return _ready_status(r)
