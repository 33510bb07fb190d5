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
    p.add_argument("--samples", type=_samples, default=10_000,
                   help="random configurations sampled for the self-collision matrix "
                        "(default 10,000, as MoveIt's Setup Assistant)")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.set_defaults(func=cmd_init)

    p = sub.add_parser("check", help="validate a robot file; print chain, joints, collision "
                                     "pairs and hand mount")
    p.add_argument("file", help="robot file (.yaml) or bundled robot name")
    p.add_argument("--json", action="store_true", help="print JSON")
    p.add_argument("--audit", action="store_true",
                   help="also sample the robot and report disabled collision pairs that come "
                        "closer than --margin (exit 1 when a pair disabled as 'Never' or by "
                        "the user does)")
    p.add_argument("--margin", type=float, default=None,
                   help="audit distance (m; default: the robot file's collision margin)")
    p.add_argument("--samples", type=_samples, default=2000,
                   help="random configurations of the audit (default 2,000)")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.set_defaults(func=cmd_check)


def _samples(text: str) -> int:
    try:
        v = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a whole number: {text}") from None
    if not 1 <= v <= 1_000_000:
        raise argparse.ArgumentTypeError(f"must be 1..1,000,000, got {v}")
    return v


def _write_atomic(path: Path, text: str) -> None:
    from reachgrasp.fileio import atomic_write

    with atomic_write(path, "w", what="robot file") as fh:
        fh.write(text)


def init_spec(urdf: str, base: str, tip: str, *, srdf: str | None = None,
              hand: str | None = None, hand_link: str | None = None, tool: str | None = None,
              name: str | None = None):
    """A :class:`RobotSpec` for a URDF, checked by loading it (links, hand); no ready pose
    yet (:func:`~reachgrasp.workspace.robot_setup.derive_setup` picks one).

    Without ``hand_link`` the hand is mounted on ``tip`` where its hand file's ``mount:``
    (the arm flange in the hand root frame) puts it; with ``hand_link`` the hand root is
    that link's frame."""
    from reachgrasp.grasping.hands import load_hand
    from reachgrasp.robots.description import HandMount, RobotSpec
    from reachgrasp.robots.registry import load_robot
    from reachgrasp.transforms import invert

    up = Path(urdf)
    if not up.is_file():
        raise ModelError(f"URDF file not found: {up}")
    sp = Path(srdf) if srdf else None
    if sp is not None and not sp.is_file():
        raise ModelError(f"SRDF file not found: {sp}")
    mount = None
    if hand is not None:
        hp = Path(hand)
        hname = str(hp.resolve()) if hand.endswith((".yaml", ".yml")) and hp.is_file() else hand
        pose = np.eye(4) if hand_link else invert(load_hand(hname).mount)
        mount = HandMount(hname, hand_link or tip, pose)
    spec = RobotSpec(name=name or up.stem, urdf=str(up.resolve()),
                     srdf=str(sp.resolve()) if sp else None, base=base, reach_link=tip,
                     tool_link=tool or tip, hand=mount,
                     description=f"{name or up.stem} (from {up.name})")
    robot = load_robot(spec)  # links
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


def _bar(total: int, desc: str, off: bool):
    """A tqdm bar on stderr (None when ``off``) and a ``progress(done)`` callback for it."""
    if off:
        return None, None
    from tqdm import tqdm

    bar = tqdm(total=total, unit="config", unit_scale=True, desc=desc, file=sys.stderr)
    return bar, (lambda k: bar.update(k - bar.n))


def _srdf_path(out: Path, given: str | None) -> Path:
    """Where init writes the SRDF: next to the robot file, never over the given SRDF."""
    p = out.with_suffix(".srdf")
    if given is not None and p.resolve() == Path(given).resolve():
        p = out.with_name(out.stem + ".reachgrasp.srdf")
    return p


def cmd_init(args) -> int:
    from dataclasses import replace

    from reachgrasp.robots.description import description_text
    from reachgrasp.workspace.robot_setup import derive_setup

    out = Path(args.output)
    if not out.name.endswith((".yaml", ".yml")):
        raise InputError(f"robot file must end in .yaml: {out}")
    if not out.parent.is_dir():
        raise InputError(f"folder {out.parent} does not exist")
    srdf_out = _srdf_path(out, args.srdf)
    for p in (out, srdf_out):
        if p.exists() and not args.force:
            raise InputError(f"{p} exists (use --force to overwrite)")
    spec = init_spec(args.urdf, args.base, args.tip, srdf=args.srdf, hand=args.hand,
                     hand_link=args.hand_link, tool=args.tool, name=args.name)
    bar, progress = _bar(args.samples, "collision matrix", args.no_progress)
    try:
        setup = derive_setup(spec, samples=args.samples, progress=progress)
    finally:
        if bar is not None:
            bar.close()
    from reachgrasp.fileio import atomic_write

    with atomic_write(srdf_out, "w", what="SRDF") as fh:
        fh.write(setup.srdf)
    spec = replace(spec, srdf=str(srdf_out.resolve()), ready=setup.ready)
    header = ("reachgrasp robot file (written by 'reachgrasp robots init'; edit me).\n"
              "Keys: urdf/srdf (paths relative to this file), base, reach_link, tool,\n"
              "hand {name, link, xyz, rpy}, defaults, fixtures [shapes, base frame],\n"
              "grid (preset, grid file or mapping; default: from the robot's reach),\n"
              "ready {joint: value} or an SRDF group_state name, margin (m),\n"
              "limits {joint: [lower, upper]} (narrow the URDF's limits; rad or m).\n"
              f"The SRDF {srdf_out.name} holds the sampled self-collision matrix.\n"
              "Check it with: reachgrasp robots check " + out.name)
    _write_atomic(out, description_text(spec, out.parent.resolve(), header))
    c = setup.matrix.counts()
    print(f"wrote {out}: {spec.name}, {spec.base} -> {spec.reach_link}"
          f"{', hand ' + Path(spec.hand.hand).stem + ' on ' + spec.hand.link if spec.hand else ''}")
    print(f"wrote {srdf_out}: self-collision matrix of {setup.matrix.samples:,} random "
          f"configurations: {len(setup.matrix.disabled)} pairs disabled ({c['Adjacent']} "
          f"adjacent, {c['Default']} in collision at the default pose, {c['Always']} always, "
          f"{c['Never']} never in collision, {c['User']} from the SRDF), "
          f"{len(setup.matrix.enabled)} checked")
    for (a, b), f in setup.user_colliding[:3]:
        print(f"  note: the given SRDF disables {a} - {b}, which collided in {f:.1%} of the "
              "samples (kept disabled; see 'robots check --audit')")
    print(f"ready pose: {setup.ready_how}: "
          f"{[round(v, 4) for v in setup.ready.values()]}")
    return 0


def robot_check(name_or_path: str) -> dict:
    """What ``robots check`` prints, as a mapping (chain, joints, pairs, hand, grid)."""
    from reachgrasp.reachability.grid_default import robot_grid
    from reachgrasp.reachability.grid_file import grid_key
    from reachgrasp.robots.collision import CollisionModel
    from reachgrasp.robots.registry import load_robot, resolve_spec
    from reachgrasp.transforms import pose_to_xyz_rpy
    from reachgrasp.workspace.robot_hand import hand_in_urdf
    from reachgrasp.workspace.robot_setup import checked_model

    spec = resolve_spec(name_or_path)
    robot = load_robot(spec)
    m = robot.model
    hand = None
    if spec.hand is not None:
        hand = _check_hand(robot, spec.hand)
        hand["mount_xyz_rpy"] = [round(float(v), 6) for v in pose_to_xyz_rpy(spec.hand.pose)]
        from reachgrasp.grasping.hands import load_hand

        hand["checked_from"] = ("the URDF" if hand_in_urdf(m, load_hand(spec.hand.hand))
                                else "the hand file")
    # the robot with its fixtures and the hand file's links (when the URDF has no hand)
    hm = checked_model(m, spec)
    col = robot.collision if hm is m else CollisionModel(hm, robot.fixtures,
                                                         margin=robot.margin)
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


def robot_audit(name_or_path: str, margin: float | None = None, samples: int = 2000,
                progress=None) -> dict:
    """``robots check --audit``: disabled pairs that come closer than ``margin`` m (default
    the robot's collision margin) in ``samples`` random configurations."""
    from reachgrasp.robots.collision_matrix import srdf_reasons
    from reachgrasp.robots.registry import load_robot, resolve_spec
    from reachgrasp.workspace.robot_setup import audit, checked_model

    spec = resolve_spec(name_or_path)
    robot = load_robot(spec)
    margin = robot.margin if margin is None else float(margin)
    if not (0 <= margin < 0.5):
        raise InputError(f"--margin must be in [0, 0.5) m, got {margin}")
    reasons = (srdf_reasons(Path(spec.srdf).read_text(errors="replace")) if spec.srdf
               else {_pair(p): "Default" for p in robot.collision.default_disabled})
    found = audit(checked_model(robot.model, spec), reasons, margin, samples,
                  progress=progress)
    return {"margin_m": margin, "samples": samples, "disabled_pairs": len(reasons),
            "closer": [{"link1": a.link1, "link2": a.link2, "reason": a.reason,
                        "fraction": a.fraction, "example_q": a.example} for a in found]}


def _pair(p) -> tuple[str, str]:
    a, b = sorted(p)
    return a, b


def _audit_status(a: dict) -> int:
    bad = [p for p in a["closer"] if p["reason"] in ("Never", "User")]
    if not bad:
        return 0
    p = bad[0]
    print(f"reachgrasp: robots check --audit: {len(bad)} disabled pair"
          f"{'s' if len(bad) != 1 else ''} came closer than {a['margin_m']} m; first "
          f"{p['link1']} - {p['link2']} (disabled as '{p['reason']}') in "
          f"{p['fraction']:.1%} of {a['samples']:,} samples", file=sys.stderr)
    return 1


def cmd_check(args) -> int:
    r = robot_check(args.file)
    status = _ready_status
    if args.audit:
        bar, progress = _bar(args.samples, "audit", args.no_progress or args.json)
        try:
            r["audit"] = robot_audit(args.file, args.margin, args.samples, progress)
        finally:
            if bar is not None:
                bar.close()

        def status(r):
            return max(_ready_status(r), _audit_status(r["audit"]))
    elif args.margin is not None:
        raise InputError("--margin applies to --audit")
    if args.json:
        print(json.dumps(r, indent=1))
        return status(r)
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
              f"{h['mount_xyz_rpy']}; collision geometry from {h['checked_from']}")
    rd = r["ready"]
    print(f"  ready pose {'named' if rd['named'] else 'default (zero clipped)'}: "
          f"{np.round(rd['q'], 4).tolist()}, "
          f"{'collision-free' if rd['collision_free'] else 'IN COLLISION'}")
    g = r["grid"]
    print(f"  grid {g['name']} ({g['source']}): {' x '.join(map(str, g['shape']))} = "
          f"{g['cells']:,} cells, x {g['x']}, y {g['y']}, z {g['z']} m")
    if "audit" in r:
        a = r["audit"]
        print(f"  audit: {len(a['closer'])} of {a['disabled_pairs']} disabled pairs came "
              f"closer than {a['margin_m']} m in {a['samples']:,} samples")
        for p in a["closer"]:
            print(f"    {p['link1']} - {p['link2']} ({p['reason']}): {p['fraction']:.1%}")
    return status(r)
