"""The paper's section III-A study: SDF resolution and metric ratio vs classification.

One dense Fetch map (0.05 m, pitch/yaw pi/8, roll pi: the ``fetch-dense`` preset, 21.6 M
cells) is built once (or loaded with ``--map``); the coarser grids (0.1 / 0.2 m, pi/4 / pi/2)
are its exact sub-grids. 10,000 random poses in the grid box (uniform position, uniform
random rotation) are labelled by collision-aware IK (ground truth). For every translation
resolution x rotation resolution x ratio r the SDF is computed (``edt``) and each pose is
classified by the sign of the interpolated SDF. Prints accuracy, precision, recall and SDF
time; writes a plot.

    python benchmarks/sdf_sweep.py --map fetch-dense.reach [--plot sdf_sweep.png]
"""

from __future__ import annotations

import argparse
import time
from dataclasses import replace

import numpy as np

from reachgrasp.reachability.build import build_map
from reachgrasp.reachability.field import ReachabilityField
from reachgrasp.reachability.grid import GridSpec, preset
from reachgrasp.reachability.sdf import compute_sdf
from reachgrasp.reachability.storage import load, save
from reachgrasp.robots.ik import IKSettings, IKSolver
from reachgrasp.robots.registry import load_robot
from reachgrasp.transforms import quat_to_matrix

PAPER = {(0.05, "pi/8", 1.0): (0.992, 0.973), (0.1, "pi/4", 1.0): (0.979, 0.92)}


def sub_spec(spec: GridSpec, kt: int, kr: int) -> GridSpec:
    return replace(spec, x_step=spec.x_step * kt, y_step=spec.y_step * kt,
                   z_step=spec.z_step * kt, pitch_step=spec.pitch_step * kr,
                   yaw_step=spec.yaw_step * kr)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--map", help="dense .reach file (built and saved here if missing)")
    ap.add_argument("--n", type=int, default=10_000)
    ap.add_argument("--ratios", type=float, nargs="+", default=[0.1, 1, 2, 5, 10])
    ap.add_argument("--plot", default="sdf_sweep.png")
    args = ap.parse_args()
    spec = preset("fetch-dense")
    robot = load_robot("fetch", tip=spec.link)
    try:
        dense = load(args.map, expect_model_hash=robot.model.model_hash) if args.map else None
    except Exception:
        dense = None
    if dense is None:
        t = time.perf_counter()
        dense = build_map(robot, spec)
        print(f"dense build {time.perf_counter() - t:.0f} s, reachable {dense.n_reachable:,}")
        if args.map:
            save(dense, args.map)
    rng = np.random.default_rng(0)
    lo = dense.spec.mins[:3]
    hi = dense.spec.maxs[:3]
    xyz = rng.uniform(lo, hi, (args.n, 3))
    qu = rng.normal(size=(args.n, 4))
    T = np.tile(np.eye(4), (args.n, 1, 1))
    T[:, :3, :3] = quat_to_matrix(qu)
    T[:, :3, 3] = xyz
    truth = IKSolver(robot.model, robot.collision,
                     IKSettings(restarts=40, collision_restarts=80)).solve(T, seed=1).success
    print(f"ground truth: {truth.sum()} of {args.n} random poses reachable")
    rows = []
    full = dense.reachable
    for kt, tres in ((1, 0.05), (2, 0.1), (4, 0.2)):
        for kr, rname in ((1, "pi/8"), (2, "pi/4"), (4, "pi/2")):
            s = sub_spec(dense.spec, kt, kr)
            b = full[::kt, ::kt, ::kt, :, ::kr, ::kr]
            assert b.shape == s.shape, (b.shape, s.shape)
            for r in args.ratios:
                t = time.perf_counter()
                sdf, _ = compute_sdf(b, s, ratio=r)
                dt = time.perf_counter() - t
                pred = ReachabilityField(s, sdf).value(T) > 0
                tp = np.sum(pred & truth)
                rows.append(dict(t=tres, rot=rname, r=r, acc=np.mean(pred == truth),
                                 prec=tp / max(1, pred.sum()), rec=tp / max(1, truth.sum()),
                                 sec=dt, cells=s.n_cells))
                print(rows[-1], flush=True)
    print(f"\n{'trans m':>7} {'rot':>5} {'r':>5} {'cells':>10} {'accuracy':>8} {'precision':>9} "
          f"{'recall':>7} {'SDF s':>7} {'paper acc/prec':>15}")
    for x in rows:
        p = PAPER.get((x["t"], x["rot"], x["r"]))
        ps = f"{p[0]:.3f}/{p[1]:.3f}" if p else ""
        print(f"{x['t']:7.2f} {x['rot']:>5} {x['r']:5.1f} {x['cells']:10d} {x['acc']:8.3f} "
              f"{x['prec']:9.3f} {x['rec']:7.3f} {x['sec']:7.2f} {ps:>15}")
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 3, figsize=(14, 4), sharey=True)
    for ax, tres in zip(axes, (0.05, 0.1, 0.2), strict=True):
        for rname in ("pi/8", "pi/4", "pi/2"):
            sel = [x for x in rows if x["t"] == tres and x["rot"] == rname]
            ax.plot([x["r"] for x in sel], [x["acc"] for x in sel], "o-", label=f"rot {rname}")
        ax.set_xscale("log")
        ax.set_title(f"translation {tres * 100:.0f} cm")
        ax.set_xlabel("metric ratio r")
        ax.grid(alpha=0.3)
    axes[0].set_ylabel("accuracy (sign of SDF vs IK)")
    axes[0].legend()
    fig.tight_layout()
    fig.savefig(args.plot, dpi=110)
    print(f"plot -> {args.plot}")


if __name__ == "__main__":
    main()
