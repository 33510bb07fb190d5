"""Robust grasp quality: does the first grasp of a plain ``plan --scene`` lift (script, not a
test)?

Per bundled scene (36 per robot), one ``plan_scene`` with the default (useful) selection and
20 grasps gives three orders of the same grasps: the robust order (``after``), the planner's
own order (``before``: the useful selection as it was, by ``planner_rank``) and the useful
grasps by plain epsilon (``epsilon``, ties by SDF). The paper's order (``--select energy``,
SA-Ours) is planned beside them (``paper``). The first grasp and the top 5 of each order
(the paper's: its first grasp) are lifted in the project's hand-level lift test
(``physics.lift.HandLiftTest``: the scene's table, soft finger at mu 0.5, no proofs). Then
the object is moved 5 mm in a random horizontal direction and turned 5 degrees about the
vertical through its centre (seeded per scene), and the hand, at the planned world pose,
closes and lifts the first grasp of each order again. ``proof``: the first grasp meets the
pick's proof criterion (the same soft-finger mu 0.5 lift, the object moved under
``proof.max_drop_m``).

Plan time: the default selection's ``plan_scene`` wall time, warm in process (one unscored
warm-up plan per robot first), with and without its robust-quality part (the same call).

Peers: the ``before``, ``epsilon`` and ``paper`` orders, same run, same lift test.

    python benchmarks/robust_quality.py                                # all 72 scenes
    python benchmarks/robust_quality.py --robots fetch --scenes 4      # a subset
    python benchmarks/robust_quality.py --quick                        # 2 scenes per robot
    python benchmarks/robust_quality.py --report a/robust_quality.json b/robust_quality.json
"""

from __future__ import annotations

import argparse
import json
import time
import warnings
from pathlib import Path

import numpy as np

ROBOTS = ("fetch", "staubli_barrett")
ORDERS = ("after", "before", "epsilon", "paper")


def _perturbed(T_obj: np.ndarray, rng: np.random.Generator, shift_m: float,
               turn_rad: float) -> np.ndarray:
    """The object pose (robot frame) moved ``shift_m`` horizontally in a random direction and
    turned ``turn_rad`` (random sign) about the world vertical through its origin."""
    a = rng.uniform(0, 2 * np.pi)
    s = turn_rad * (1 if rng.uniform() < 0.5 else -1)
    c, n = np.cos(s), np.sin(s)
    R = np.array([[c, -n, 0], [n, c, 0], [0, 0, 1.0]])
    T = T_obj.copy()
    T[:3, :3] = R @ T_obj[:3, :3]
    T[:3, 3] = T_obj[:3, 3] + shift_m * np.array([np.cos(a), np.sin(a), 0.0])
    return T


def _spec(g, pose_object: np.ndarray | None = None) -> dict:
    return {"pose_object": (g.pose_object if pose_object is None else pose_object).tolist(),
            "dofs": [float(x) for x in g.dofs],
            "pregrasp_dofs": [float(x) for x in g.pregrasp_dofs]}


def run_scene(name: str, args, params, robust_cfg, idx: int) -> dict:
    from reachgrasp.physics.lift import HandLiftTest
    from reachgrasp.physics.params import ContactModel
    from reachgrasp.workspace.planning import plan_scene
    from reachgrasp.workspace.prepare import prepare
    from reachgrasp.workspace.scene import load_scene

    scene = load_scene(name)
    ps = prepare(scene)
    t = time.perf_counter()
    res = plan_scene(ps, steps=args.steps, seed=args.seed, robust=robust_cfg)
    wall = time.perf_counter() - t
    t = time.perf_counter()
    paper = plan_scene(ps, steps=args.steps, seed=args.seed, select="energy", robust=False)
    paper_wall = time.perf_counter() - t
    before = [res.grasps[i] for i in np.argsort(res.planner_rank)]
    # a simpler peer: the same useful grasps by their plain epsilon, ties by SDF
    useful = set(id(g) for g, u in zip(res.grasps, res.useful, strict=True) if u)
    sdf = {id(g): c.sdf for g, c in zip(res.grasps, res.checks, strict=True)}
    by_eps = sorted(before, key=lambda g: (0, -g.epsilon, -sdf[id(g)]) if id(g) in useful
                    else (1, 0.0, 0.0))
    orders = {"after": res.grasps, "before": before, "epsilon": by_eps, "paper": paper.grasps}
    hand = ps.loaded_hand()
    test = HandLiftTest.from_scene(scene, ContactModel("soft", args.friction), params,
                                   ps.robot, hand=hand, obj=ps.obj)
    cache: dict[int, object] = {}

    def lift(g):
        if id(g) not in cache:
            cache[id(g)] = test.run(_spec(g))
        return cache[id(g)]

    row: dict = {"scene": name, "robot": scene.robot, "plan_s": wall,
                 "plan_s_without_robust": wall - res.robust_seconds,
                 "robust_s": res.robust_seconds, "paper_plan_s": paper_wall,
                 "useful": sum(res.useful), "n": len(res.grasps)}
    for o, gs in orders.items():
        top = gs[:1] if o == "paper" else gs[:5]  # the paper's order: its first grasp
        lifts = [lift(g) for g in top]
        row[f"{o}_first"] = bool(lifts[0].success) if lifts else False
        row[f"{o}_top5"] = [bool(r.success) for r in lifts]
        row[f"{o}_first_drop_m"] = float(lifts[0].object_drop_m) if lifts else None
        row[f"{o}_proof"] = bool(lifts and lifts[0].success
                                 and lifts[0].object_drop_m < params.proof.max_drop_m)
    # the object moved before the lift; the hand at the planned world pose
    rng = np.random.default_rng(1000 + idx)
    T0 = scene.object_pose
    T1 = _perturbed(T0, rng, args.shift_mm / 1000, np.radians(args.turn_deg))
    test.object_pose = T1
    M = np.linalg.inv(T1) @ T0
    for o, gs in orders.items():
        row[f"{o}_perturbed"] = (bool(test.run(_spec(gs[0], M @ gs[0].pose_object)).success)
                                 if gs else False)
    test.object_pose = T0
    if res.robust:
        row["first_robust_score"] = res.robust[0].score
        row["first_pfc"] = res.robust[0].force_closure_probability
    return row


def _rate(rows, key) -> str:
    vals = [bool(x) for r in rows for x in (r[key] if isinstance(r[key], list) else [r[key]])]
    return f"{np.mean(vals):.3f} ({sum(vals)}/{len(vals)})" if vals else "-"


def table(rows) -> str:
    out = ["| robot | order | first lifts | top-5 lift | first lifts, object moved 5 mm / "
           "5 deg | first passes proof | plan s median |",
           "|---|---|---|---|---|---|---|"]
    for robot in ROBOTS:
        rr = [r for r in rows if r["robot"] == robot]
        if not rr:
            continue
        for o in ORDERS:
            key = {"after": "plan_s", "before": "plan_s_without_robust",
                   "epsilon": "plan_s_without_robust", "paper": "paper_plan_s"}[o]
            top5 = "-" if o == "paper" else _rate(rr, o + "_top5")  # its first grasp only
            out.append(f"| {robot} | {o} | {_rate(rr, o + '_first')} | "
                       f"{top5} | {_rate(rr, o + '_perturbed')} | "
                       f"{_rate(rr, o + '_proof')} | "
                       f"{np.median([r[key] for r in rr]):.2f} |")
    return "\n".join(out)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--robots", nargs="+", choices=ROBOTS, default=list(ROBOTS))
    ap.add_argument("--scenes", type=int, default=36,
                    help="N scenes per robot, spread over the objects (36: all)")
    ap.add_argument("--quick", action="store_true", help="2 scenes per robot")
    ap.add_argument("--steps", type=int, default=10000)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--friction", type=float, default=0.5, help="lift test friction (0.5)")
    ap.add_argument("--samples", type=int, default=None,
                    help="robust samples (default RobustConfig's)")
    ap.add_argument("--contact", choices=["soft", "point"], default="soft",
                    help="robust quality's contact model (default soft)")
    ap.add_argument("--shift-mm", type=float, default=5.0)
    ap.add_argument("--turn-deg", type=float, default=5.0)
    ap.add_argument("--out", default="out/bench_robust_quality")
    ap.add_argument("--report", nargs="+", metavar="JSON", default=None,
                    help="print the table of earlier runs' robust_quality.json files (e.g. "
                         "one per robot, run side by side) and stop")
    args = ap.parse_args()
    warnings.simplefilter("ignore")
    if args.report:
        rows = [r for f in args.report for r in json.loads(Path(f).read_text())["rows"]]
        print(table(rows))
        return

    from tqdm import tqdm

    from reachgrasp.grasping.robust_quality import RobustConfig
    from reachgrasp.physics.params import load_params
    from reachgrasp.workspace.planning import plan_scene
    from reachgrasp.workspace.prepare import prepare
    from reachgrasp.workspace.scene import bundled_scenes, load_scene

    params = load_params()
    kw = {} if args.samples is None else {"samples": args.samples}
    robust_cfg = RobustConfig(contact=args.contact, seed=args.seed, **kw)
    n = 2 if args.quick else args.scenes
    names = sorted(bundled_scenes())
    todo = []
    for robot in args.robots:  # a subset is spread over the objects
        mine = [x for x in names if x.startswith(robot + "/") and "crowded" not in x]
        todo += mine[::max(1, len(mine) // max(n, 1))][:n]
    rows = []
    t0 = time.perf_counter()
    warmed: set[str] = set()
    bar = tqdm(total=len(todo), unit="scene", desc="robust quality")
    for i, name in enumerate(todo):
        robot = name.split("/")[0]
        if robot not in warmed:  # compiled kernels and caches loaded before any timing
            plan_scene(prepare(load_scene(name)), steps=args.steps, seed=args.seed,
                       robust=robust_cfg)
            warmed.add(robot)
        rows.append(run_scene(name, args, params, robust_cfg, i))
        bar.update(1)
        bar.set_postfix_str(f"{name}: after {int(rows[-1]['after_first'])} before "
                            f"{int(rows[-1]['before_first'])}")
    bar.close()
    md = table(rows)
    print(md)
    print(f"\n{len(rows)} scenes in {time.perf_counter() - t0:.0f} s")
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    (out / "robust_quality.json").write_text(json.dumps(
        {"args": vars(args), "robust": robust_cfg.to_dict(), "rows": rows}, indent=1) + "\n")
    (out / "robust_quality.md").write_text(md + "\n")


if __name__ == "__main__":
    main()
