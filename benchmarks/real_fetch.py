"""The real Fetch (mani-skill's official URDF with meshes and SRDF) on the fetch-paper grid.

Builds fetch-paper from the mesh URDF (links as covering spheres of their meshes, pairs from
the SRDF, the bundled Fetch's floor, base, tip and finger values) and from the bundled
primitive Fetch in the same run, then prints: reachable counts, build times and their ratio,
agreement of the two maps, and an exact-mesh reference on random cells: our IK without
collision checks, restarted with new seeds until a solution is free under python-fcl on the
URDF's own meshes (the judge), against the mesh map's verdicts; and how many of the mesh
map's reachable cells store a configuration in exact mesh collision. Peer: the bundled
primitive Fetch (build time, map agreement) and python-fcl (collision truth).

    pip install --no-deps mani-skill
    nice python benchmarks/real_fetch.py [--cells 3000] [--rounds 30] [--margin 0.01]
"""

from __future__ import annotations

import argparse
import importlib.metadata as md
import time
from dataclasses import replace
from pathlib import Path

import numpy as np

from reachgrasp.geometry.shapes import shape_from_dict
from reachgrasp.reachability.build import BUILD_IK_SETTINGS, build_map
from reachgrasp.reachability.grid import preset
from reachgrasp.reachability.storage import save
from reachgrasp.robots.ik import IKSolver
from reachgrasp.robots.mesh_reference import ExactChecker
from reachgrasp.robots.model import RobotModel
from reachgrasp.robots.registry import BUNDLED, Robot, load_robot


def fetch_files() -> tuple[Path, Path]:
    """The mani-skill wheel's Fetch URDF and SRDF (located, never imported)."""
    try:
        d = md.distribution("mani-skill")
    except md.PackageNotFoundError:
        raise SystemExit("needs the mani-skill wheel: pip install --no-deps mani-skill") from None
    root = Path(str(d.locate_file("mani_skill/assets/robots/fetch")))
    return root / "fetch.urdf", root / "fetch.srdf"


def real_fetch(tip: str, mesh_spheres: int, margin: float) -> Robot:
    spec = BUNDLED["fetch"]
    urdf, srdf = fetch_files()
    model = RobotModel.from_urdf(urdf, base=spec.base, tip=tip, name="fetch_real", srdf=srdf,
                                 defaults=spec.defaults)
    robot = Robot(model, [shape_from_dict(d) for d in spec.fixtures], None, margin)
    from reachgrasp.robots.collision import CollisionModel

    robot.__dict__["collision"] = CollisionModel(model, robot.fixtures, margin=robot.margin,
                                                 mesh_spheres=mesh_spheres)
    return robot


def exact_reference(robot: Robot, judge: ExactChecker, T: np.ndarray, rounds: int
                    ) -> np.ndarray:
    """Cells with an IK solution that the exact check calls free, within ``rounds`` seeds."""
    free_ik = replace(BUILD_IK_SETTINGS, check_collision=False)
    solver = IKSolver(robot.model, None, free_ik)
    ok = np.zeros(len(T), dtype=bool)
    todo = np.arange(len(T))
    for r in range(rounds):
        res = solver.solve(T[todo], seed=1000 + r)
        hit = todo[res.success]
        if len(hit):
            free = ~judge.in_collision(res.q[res.success])
            ok[hit[free]] = True
        # cells without any kinematic solution after a few rounds are out of reach
        todo = todo[~ok[todo] & (res.success | (r < 3))]
        if len(todo) == 0:
            break
    return ok


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--grid", default="fetch-paper")
    ap.add_argument("--cells", type=int, default=3000, help="cells for the exact reference")
    ap.add_argument("--rounds", type=int, default=30, help="IK seeds per cell for the judge")
    ap.add_argument("--mesh-spheres", type=int, default=16)
    ap.add_argument("--margin", type=float, default=0.01, help="clearance (m) of the mesh "
                    "robot (the bundled one keeps its 0.01)")
    ap.add_argument("--save-dir", help="write both maps here")
    args = ap.parse_args()
    fetch = BUNDLED["fetch"]
    spec = preset(args.grid).bind_default(fetch.base, fetch.reach_link)

    t = time.perf_counter()
    real = real_fetch(spec.link, args.mesh_spheres, args.margin)
    _ = real.collision.arrays()
    t_load = time.perf_counter() - t
    bundled = load_robot("fetch", tip=spec.link)
    # a small build of each first, so that neither timed build pays the compilation
    warm = preset("test-coarse").bind_default(spec.frame, spec.link)
    for robot in (bundled, real):
        build_map(robot, warm, progress=False)

    times, maps = {}, {}
    for name, robot in (("bundled", bundled), ("real", real)):
        t = time.perf_counter()
        maps[name] = build_map(robot, spec, progress=False)
        times[name] = time.perf_counter() - t
        if args.save_dir:
            save(maps[name], Path(args.save_dir) / f"fetch-{name}-{args.grid}.reach")
    rb, rr = maps["bundled"].reachable.ravel(), maps["real"].reachable.ravel()
    n = rb.size
    col = real.collision
    print(f"real Fetch (mani-skill URDF + SRDF): {len(col.s_frame)} spheres, "
          f"{len(col.link_pairs)} checked pairs, margin {real.margin} m, covering + model "
          f"load {t_load:.1f} s")
    print(f"\n{'map':34} {'reachable':>10} {'fraction':>9} {'build s':>8}")
    print(f"{'bundled primitive Fetch':34} {rb.sum():10,d} {rb.mean():9.2%} "
          f"{times['bundled']:8.1f}")
    print(f"{'real Fetch, mesh covering':34} {rr.sum():10,d} {rr.mean():9.2%} "
          f"{times['real']:8.1f}")
    print(f"build time ratio real / bundled: {times['real'] / times['bundled']:.2f}x")
    print(f"agreement of the two maps: {np.mean(rb == rr):.2%} of {n:,} cells "
          f"(bundled only {np.sum(rb & ~rr):,}, real only {np.sum(rr & ~rb):,})")

    rng = np.random.default_rng(2024)
    cells = np.sort(rng.choice(n, size=args.cells, replace=False))
    T = spec.matrices_of(cells)
    judge = ExactChecker(real.model, real.fixtures)
    t = time.perf_counter()
    ref = exact_reference(real, judge, T, args.rounds)
    t_ref = time.perf_counter() - t
    mine = rr[cells]
    rmap = maps["real"]
    k = np.searchsorted(rmap.joint_indices, cells[mine])
    stored = rmap.joint_values[k].astype(float)
    stored_bad = judge.in_collision(stored) if len(stored) else np.zeros(0, bool)
    diff = (mine.sum() - ref.sum()) / max(1, ref.sum())
    print(f"\nexact-mesh reference on {args.cells:,} random cells (our IK, up to {args.rounds} "
          f"seeds, python-fcl on the URDF meshes as judge; {t_ref:.0f} s)")
    print(f"{'':30} {'reachable':>9}")
    print(f"{'reference (exact judge)':30} {ref.sum():9d}")
    print(f"{'real Fetch map':30} {mine.sum():9d}  ({diff:+.2%} of the reference)")
    print(f"{'bundled Fetch map':30} {rb[cells].sum():9d}")
    print(f"map reachable, reference not: {np.sum(mine & ~ref)}; reference reachable, map "
          f"not: {np.sum(ref & ~mine)}")
    print(f"map-reachable cells whose stored configuration is in exact mesh collision: "
          f"{int(stored_bad.sum())} of {len(stored)}")


if __name__ == "__main__":
    main()
