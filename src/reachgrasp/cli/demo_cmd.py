"""``reachgrasp demo``: the main job on the bundled Fetch, end to end.

Builds (or reuses) the Fetch reachability map, answers reachability queries for a few
end-effector poses with the map's SDF and verifies them with the collision-aware IK, draws a
slice of the map, plans reachable grasps in the bundled ``fetch/crowded`` scene and renders
that scene to a PNG (headless Chromium; skipped with a note when it is not installed).
Output goes to ``--out`` (default ``reachgrasp-demo/``).
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np

from reachgrasp.cli.options import limited


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("demo", help="end-to-end demo on the bundled Fetch")
    p.add_argument("--out", default="reachgrasp-demo", help="output folder")
    p.add_argument("--grid", default="fetch-paper", help="reachability grid preset")
    p.add_argument("--rebuild", action="store_true", help="rebuild the map even if present")
    p.add_argument("--seed", type=limited("seed"), default=0)
    p.set_defaults(func=cmd_demo)


def cmd_demo(args) -> int:
    from reachgrasp.reachability.build import build_map
    from reachgrasp.reachability.grid import preset
    from reachgrasp.reachability.storage import load, save
    from reachgrasp.robots.ik import IKSolver
    from reachgrasp.robots.registry import load_robot
    from reachgrasp.transforms import pose_from_xyz_rpy
    from reachgrasp.viewers.reach_slice import plot_slice

    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    spec = preset(args.grid)
    robot = load_robot("fetch")
    path = out / f"fetch-{args.grid}.reach"
    if path.exists() and not args.rebuild:
        rmap = load(path, expect_model_hash=robot.model.model_hash)
        print(f"[1/4] reusing {path} ({rmap.n_reachable:,} reachable poses)")
    else:
        print(f"[1/4] building the Fetch reachability map on grid {args.grid} "
              f"({spec.n_cells:,} poses)")
        chunks = path.with_name(path.name + ".chunks")
        rmap = build_map(robot, spec, seed=args.seed, chunk_dir=chunks)
        save(rmap, path)
        import shutil

        shutil.rmtree(chunks, ignore_errors=True)
        print(f"      {rmap.n_reachable:,} of {spec.n_cells:,} reachable, built in "
              f"{rmap.timings['build_seconds']:.1f} s, SDF {rmap.timings['sdf_seconds']:.2f} s")
    field = rmap.field()
    rng = np.random.default_rng(args.seed)
    n = 2000
    xyz = rng.uniform([0.2, -0.9, 0.2], [1.1, 0.9, 1.6], (n, 3))
    rpy = rng.uniform(-np.pi, np.pi, (n, 3))
    T = pose_from_xyz_rpy(xyz, rpy)
    sdf = field.value(T)
    truth = IKSolver(robot.model, robot.collision).solve(T, seed=args.seed).success
    pred = sdf > 0
    acc = float((pred == truth).mean())
    prec = float((pred & truth).sum() / max(1, pred.sum()))
    print(f"[2/4] {n} random gripper poses: SDF sign vs true collision-aware IK: accuracy "
          f"{acc:.3f}, precision {prec:.3f} ({int(truth.sum())} truly reachable)")
    png = out / "fetch-slice-z0.9.png"
    plot_slice(rmap, z=0.9, out=png)
    print(f"[3/4] reachability slice at z = 0.9 m -> {png}")
    scene_png = _scene_picture(rmap, out, args.seed)
    (out / "demo.json").write_text(json.dumps({"map": str(path), "reachable": rmap.n_reachable,
                                               "sdf_accuracy": acc, "sdf_precision": prec,
                                               "scene_picture": scene_png}, indent=2))
    return 0


def _scene_picture(rmap, out: Path, seed: int) -> str | None:
    """Plan grasps in ``fetch/crowded`` with the demo's map and render the scene to a PNG."""
    import time

    from reachgrasp.grasping.planner import PlannerConfig
    from reachgrasp.grasping.results import write_json_atomic
    from reachgrasp.viewers.headless import find_chromium, render_png
    from reachgrasp.workspace.planning import USEFUL_CONFIG, plan_scene
    from reachgrasp.workspace.prepare import prepare
    from reachgrasp.workspace.scene import load_scene

    t0 = time.perf_counter()
    scene = load_scene("fetch/crowded")
    ps = prepare(scene, rmap=rmap)
    cfg = PlannerConfig(steps=2500, seed=seed, best_size=10, **USEFUL_CONFIG)
    d = plan_scene(ps, config=cfg, select="useful").to_dict()
    grasps = out / "fetch-crowded-grasps.json"
    write_json_atomic(grasps, d)
    n_ok = sum(bool(g["ik_reachable"]) for g in d["grasps"])
    if find_chromium() is None:
        print(f"[4/4] {scene.name}: {n_ok}/{len(d['grasps'])} grasps reachable by IK -> "
              f"{grasps}; scene picture skipped (no Chromium: apt-get install chromium)")
        return None
    t_plan = time.perf_counter() - t0
    png = render_png(scene, d, 0, out / "fetch-crowded-scene.png")
    print(f"[4/4] {scene.name}: {n_ok}/{len(d['grasps'])} grasps reachable by IK -> {grasps} "
          f"({t_plan:.1f} s); scene with grasp 0 -> {png} "
          f"({time.perf_counter() - t0 - t_plan:.1f} s; 'reachgrasp view --grasps {grasps}' "
          "for the 3-D view)")
    return str(png)
