"""Plan time of the default (useful) selection with and without its robust quality (script,
not a test).

Warm, in process: per robot, N bundled scenes spread over the objects, one warm-up plan, then
per scene ``plan_scene(ps, robust=False)`` (the planner's order, the peer) and
``plan_scene(ps)`` (the robust order) interleaved; medians and their ratio.

    python benchmarks/robust_quality_timing.py 6
"""

from __future__ import annotations

import sys
import time
import warnings

import numpy as np

from reachgrasp.workspace.planning import plan_scene
from reachgrasp.workspace.prepare import prepare
from reachgrasp.workspace.scene import bundled_scenes, load_scene


def main() -> None:
    n = int(sys.argv[1]) if len(sys.argv) > 1 else 6
    warnings.simplefilter("ignore")
    for robot in ("fetch", "staubli_barrett"):
        names = [x for x in sorted(bundled_scenes())
                 if x.startswith(robot + "/") and "crowded" not in x]
        names = names[::max(1, len(names) // n)][:n]
        pss = [prepare(load_scene(s)) for s in names]
        plan_scene(pss[0])  # warm: kernels and caches loaded before timing
        plan_scene(pss[0], robust=False)
        robust, plain = [], []
        for ps in pss:
            t = time.perf_counter()
            plan_scene(ps, robust=False)
            plain.append(time.perf_counter() - t)
            t = time.perf_counter()
            plan_scene(ps)
            robust.append(time.perf_counter() - t)
        print(f"{robot}: n={n} median plan s: robust order {np.median(robust):.3f}, planner "
              f"order {np.median(plain):.3f}, ratio of medians "
              f"{np.median(robust) / np.median(plain):.2f}", flush=True)


if __name__ == "__main__":
    main()
