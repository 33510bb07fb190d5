"""Benchmark: scene preparation time with and without the arm rule (script, not a test).

For every ``--every``-th bundled scene per robot, embeds the table and obstacles into the
robot's cached map twice: with the paper's position rule only (``arm_rule=False``) and with
our arm rule added (each cell keeps the first of its stored arm configurations that misses the
table and the obstacles, or becomes unreachable; benchmarks/online.py compares it with the
earlier IK re-solve). Reports the median and largest embedding times (SDF included)
and the number of cells the arm rule removes.

    python benchmarks/scene_embedding.py [--every 3]
"""

from __future__ import annotations

import argparse
import warnings

import numpy as np

from reachgrasp.workspace.prepare import prepare
from reachgrasp.workspace.scene import bundled_scenes, load_scene


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--robots", nargs="+", default=["fetch", "staubli_barrett"])
    ap.add_argument("--every", type=int, default=3, help="take every N-th bundled scene")
    args = ap.parse_args(argv)
    warnings.simplefilter("ignore")
    print("| robot | scenes | embed s, position rule (median / max) | with arm rule "
          "(median / max) | cells removed by the arm rule (median / max) |")
    print("|---|---|---|---|---|")
    for robot in args.robots:
        names = [n for n in bundled_scenes() if n.startswith(robot + "/")][::args.every]
        prepare(load_scene(names[0]))  # warm-up: map load, IK workspace, JIT caches
        t = {False: [], True: []}
        removed = []
        for n in names:
            for arm in (False, True):
                ps = prepare(load_scene(n), arm_rule=arm)
                t[arm].append(ps.embed_seconds)
                if arm:
                    rec = ps.rmap_embedded.build["embedded_obstacles"][-1]
                    removed.append(rec["cells_removed_by_arm"])
        print(f"| {robot} | {len(names)} | {np.median(t[False]):.2f} / {max(t[False]):.2f} | "
              f"{np.median(t[True]):.2f} / {max(t[True]):.2f} | "
              f"{int(np.median(removed))} / {max(removed)} |", flush=True)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
