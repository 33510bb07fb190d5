"""``reachgrasp demo``: the main job on the bundled Fetch, end to end.

Builds (or reuses) the Fetch reachability map, answers reachability queries for a few
end-effector poses with the map's SDF and verifies them with the collision-aware IK, and
draws a slice of the map. Output goes to ``--out`` (default ``reachgrasp-demo/``).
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
    robot = load_robot("fetch", tip=spec.link)
    path = out / f"fetch-{args.grid}.reach"
    if path.exists() and not args.rebuild:
        rmap = load(path, expect_model_hash=robot.model.model_hash)
        print(f"[1/3] reusing {path} ({rmap.n_reachable:,} reachable poses)")
    else:
        print(f"[1/3] building the Fetch reachability map on grid {args.grid} "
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
    print(f"[2/3] {n} random gripper poses: SDF sign vs true collision-aware IK: accuracy "
          f"{acc:.3f}, precision {prec:.3f} ({int(truth.sum())} truly reachable)")
    png = out / "fetch-slice-z0.9.png"
    plot_slice(rmap, z=0.9, out=png)
    print(f"[3/3] reachability slice at z = 0.9 m -> {png}")
    (out / "demo.json").write_text(json.dumps({"map": str(path), "reachable": rmap.n_reachable,
                                               "sdf_accuracy": acc, "sdf_precision": prec},
                                              indent=2))
    return 0
