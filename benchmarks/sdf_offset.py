"""SA-Ours with obstacles at several SDF offsets: fraction reachable (IK) and force closure.

The reachability energy asks for poses ``offset`` grid cells inside the reachable region
(0 = the paper's energy, 0.5 = the default). Runs the scenes that
``reachable_fraction.py --scenes N`` picks, 10,000 steps, seed = scene index.

    python benchmarks/sdf_offset.py staubli_barrett 0.5 1.0 [--scenes 18]
"""

from __future__ import annotations

import argparse

import numpy as np

from reachgrasp.workspace.planning import plan_scene
from reachgrasp.workspace.prepare import prepare
from reachgrasp.workspace.scene import bundled_scenes, load_scene


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("robot")
    ap.add_argument("offsets", type=float, nargs="+")
    ap.add_argument("--scenes", type=int, default=18)
    ap.add_argument("--steps", type=int, default=10000)
    args = ap.parse_args(argv)
    names = [n for n in bundled_scenes()
             if n.startswith(args.robot + "/") and not n.endswith("crowded")]
    pick = [names[i] for i in np.linspace(0, len(names) - 1, args.scenes).round().astype(int)]
    reach = {o: [] for o in args.offsets}
    fc = {o: [] for o in args.offsets}
    for si, name in enumerate(pick):
        ps = prepare(load_scene(name))
        for o in args.offsets:
            r = plan_scene(ps, energy="reachability", embed=True, steps=args.steps, seed=si,
                           energy_options={"offset": o})
            reach[o].append(r.reachable_fraction)
            fc[o].append(np.mean([g.force_closure for g in r.grasps]) if r.grasps else 0.0)
        print(name, {o: round(reach[o][-1], 2) for o in args.offsets}, flush=True)
    for o in args.offsets:
        print(f"offset {o}: reachable {np.mean(reach[o]):.3f}, force closure {np.mean(fc[o]):.3f}")


if __name__ == "__main__":
    main()
