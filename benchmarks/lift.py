"""Lift success of planned grasps in MuJoCo (script, not a test).

Objects mode (default): grasps planned with ``grasping.planner.plan_grasps`` (SA-C&P energy)
for the Barrett hand and the Fetch gripper on the four objects of benchmarks/planner.py; the
first ``--grasps`` returned grasps of each plan are lifted by the floating hand (level a,
``physics.lift``) under the four contact models (rigid / soft finger, friction 1.0 / 0.5).
The object floats (gravity compensated) until the lift, as the planner had no table.

Scenes mode (``--scenes N``): SA-Ours (``plan_scene``, IK-verified selection) on N bundled
scenes of each robot (every k-th of the 36, spread over the four objects); the first
IK-reachable grasp is lifted by the floating hand with
the scene's table (level a) and executed by the arm (level b: a straight 10 cm approach along
the hand's approach direction from the pre-grasp to the IK solution, then close and lift).

Peer: the paper's lift success in Klamp't (section V-B): Fetch 0.95 (SA-C&P) / 0.93 (SA-Ours),
Barrett 0.75 / 0.95. Prints Markdown tables; writes JSON under --out.

    python benchmarks/lift.py --grasps 10 --out out/bench_lift
    python benchmarks/lift.py --scenes 9 --out out/bench_lift_scenes
"""

from __future__ import annotations

import argparse
import json
import time
import warnings
from pathlib import Path

import numpy as np

from reachgrasp.grasping.planner import plan_grasps
from reachgrasp.physics.lift import HandLiftTest
from reachgrasp.physics.params import contact_models, load_params

OBJECTS = {
    "mustard (YCB 006)": "ycb:006_mustard_bottle",
    "bleach (YCB 021)": "ycb:021_bleach_cleanser",
    "pringles cylinder r37.5x250": "cylinder:0.0375:0.25",
    "mug": "mug",
}
HANDS = ["barrett", "fetch_gripper"]
PAPER = {"fetch_gripper": "0.95 / 0.93", "barrett": "0.75 / 0.95"}


def objects_mode(args, params) -> list[dict]:
    rows = []
    for oname, spec in OBJECTS.items():
        for hand in args.hands:
            t = time.perf_counter()
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")
                res = plan_grasps(hand, spec, steps=args.steps, seed=args.seed)
            plan_s = time.perf_counter() - t
            grasps = res.grasps[:args.grasps]
            fc = [g.force_closure for g in grasps]
            for cm in contact_models():
                t = time.perf_counter()
                test = HandLiftTest(hand, spec, cm, params)
                build_s = time.perf_counter() - t
                for i, g in enumerate(grasps):
                    r = test.run(g)
                    rows.append({"hand": hand, "object": oname, "model": cm.label, "grasp": i,
                                 "force_closure": bool(fc[i]), "success": r.success,
                                 "drop_m": r.object_drop_m, "wall_s": r.wall_seconds,
                                 "cpu_s": r.cpu_seconds, "sim_s": r.sim_seconds, "build_s": build_s,
                                 "plan_s": plan_s, "mass_kg": r.object_mass_kg,
                                 "parts": r.convex_parts,
                                 "placement_m": r.placement_shift_m})
            print(f"  {hand} / {oname}: planned in {plan_s:.1f} s, "
                  f"{sum(fc)}/{len(fc)} in force closure", flush=True)
    return rows


def _first_reachable(res):
    for g, c in zip(res.grasps, res.checks, strict=True):
        if c.ik_reachable:
            return g, np.asarray(c.q)
    return None, None


def scenes_mode(args, params) -> list[dict]:
    from reachgrasp.physics.execute import ArmExecution
    from reachgrasp.workspace.planning import plan_scene
    from reachgrasp.workspace.prepare import prepare
    from reachgrasp.workspace.scene import bundled_scenes, load_scene

    rows = []
    names = sorted(bundled_scenes())
    for robot in ("fetch", "staubli_barrett"):
        chosen = [n for n in names if n.startswith(robot + "/") and "crowded" not in n]
        step = max(1, len(chosen) // max(args.scenes, 1))
        for name in chosen[::step][:args.scenes]:  # spread over the objects
            scene = load_scene(name)
            t = time.perf_counter()
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")
                ps = prepare(scene)
                res = plan_scene(ps, steps=args.steps, seed=args.seed, select="verified")
            plan_s = time.perf_counter() - t
            g, q = _first_reachable(res)
            if g is None:
                print(f"  {name}: no IK-reachable grasp", flush=True)
                continue
            hand = ps.loaded_hand()
            for cm in contact_models():
                ra = HandLiftTest.from_scene(scene, cm, params, ps.robot, hand=hand,
                                             obj=ps.obj).run(g)
                ex = ArmExecution.from_scene(scene, cm, params, robot=ps.robot, hand=hand,
                                             obj=ps.obj)
                path = ex.straight_approach(q)
                rb = ex.run(path, g)
                for level, r in (("hand", ra), ("arm", rb)):
                    rows.append({"robot": robot, "scene": name, "model": cm.label,
                                 "level": level, "success": r.success,
                                 "drop_m": r.object_drop_m, "wall_s": r.wall_seconds,
                                 "cpu_s": r.cpu_seconds,
                                 "placement_m": r.placement_shift_m, "plan_s": plan_s,
                                 "force_closure": bool(g.force_closure),
                                 "hand_error_m": r.hand_position_error_m})
            print(f"  {name}: planned in {plan_s:.1f} s", flush=True)
    return rows


def _table(rows, keys, title) -> str:
    groups: dict[tuple, list[dict]] = {}
    for r in rows:
        groups.setdefault(tuple(r[k] for k in keys), []).append(r)
    head = ("| " + " | ".join(keys) + " | lifts | success | median drop mm "
            "| object moved > 1 cm before closing | wall s/lift | CPU s/lift |")
    lines = [f"\n**{title}**\n", head, "|" + "---|" * (len(keys) + 6)]
    for k, rs in groups.items():
        ok = sum(r["success"] for r in rs)
        lines.append("| " + " | ".join(str(v) for v in k) + f" | {len(rs)} | "
                     f"{ok / len(rs):.2f} ({ok}/{len(rs)}) | "
                     f"{1000 * np.median([r['drop_m'] for r in rs]):.1f} | "
                     f"{sum(r['placement_m'] > 0.01 for r in rs)} | "
                     f"{np.mean([r['wall_s'] for r in rs]):.3f} | "
                     f"{np.mean([r['cpu_s'] for r in rs]):.3f} |")
    return "\n".join(lines)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--hands", nargs="+", default=HANDS)
    ap.add_argument("--steps", type=int, default=10000)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--grasps", type=int, default=10, help="grasps lifted per plan")
    ap.add_argument("--scenes", type=int, default=0, help="bundled scenes per robot")
    ap.add_argument("--params", default=None, help="physics parameter file")
    ap.add_argument("--single-point", action="store_true",
                    help="one contact point per convex pair (solver.multiccd off)")
    ap.add_argument("--open-approach", action="store_true",
                    help="level b: approach with the hand open (arm.approach_opening open)")
    ap.add_argument("--out", default="out/bench_lift")
    ap.add_argument("--tables-only", action="store_true",
                    help="re-tabulate the lift.json of --out without running anything")
    args = ap.parse_args()
    over = {}
    if args.single_point:
        over["solver"] = {"multiccd": False}
    if args.open_approach:
        over["arm"] = {"approach_opening": "open"}
    params = load_params(args.params, **over)
    t0 = time.perf_counter()
    out = Path(args.out)
    if args.tables_only:
        rows = json.loads((out / "lift.json").read_text())
        args.scenes = args.scenes or ("scene" in rows[0] if rows else 0)
    if args.scenes:
        rows = rows if args.tables_only else scenes_mode(args, params)
        text = (_table(rows, ["robot", "level", "model"], "Lift success, first reachable grasp")
                + _table(rows, ["level", "model"], "All scenes"))
    else:
        rows = rows if args.tables_only else objects_mode(args, params)
        text = (_table(rows, ["hand", "model"], "Per hand and contact model")
                + _table(rows, ["hand", "object", "model"], "Per hand, object, contact model"))
    walls = np.array([r["wall_s"] for r in rows]) if rows else np.zeros(1)
    cpus = np.array([r["cpu_s"] for r in rows]) if rows else np.zeros(1)
    text += (f"\n\nper lift: wall median {np.median(walls):.3f} s (max {walls.max():.3f} s), "
             f"CPU median {np.median(cpus):.3f} s (max {cpus.max():.3f} s)"
             + ("" if args.tables_only else f"; total {time.perf_counter() - t0:.0f} s")
             + ". Paper (Klamp't, SA-C&P / SA-Ours): "
             + ", ".join(f"{h} {v}" for h, v in PAPER.items()))
    print(text)
    if args.tables_only:
        return
    out.mkdir(parents=True, exist_ok=True)
    (out / "lift.json").write_text(json.dumps(rows, indent=1))
    (out / "lift.md").write_text(text + "\n")


if __name__ == "__main__":
    main()
