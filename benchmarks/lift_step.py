"""Lift outcomes against the MuJoCo step size (script, not a test).

For each bundled scene of the study (section V-B's 36 per robot by default), the pick
method (``SA-Ours+obst pickable``, without its proof lifts) plans grasps and the motion
planner finds the first valid one; that grasp is then lift-tested by the hand alone (a) and
by the arm along its path (b) at each ``--steps-ms`` MuJoCo step, everything else from the
parameter file. A step is small enough when halving it changes no outcome.

    python benchmarks/lift_step.py --robots fetch staubli_barrett --steps-ms 2 1 0.5
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import time
from pathlib import Path

import numpy as np
from tqdm import tqdm

from reachgrasp.evaluation.paper import method, study_scenes
from reachgrasp.evaluation.picks import PickRunner, PickTask
from reachgrasp.evaluation.sweep import load_maps
from reachgrasp.physics.execute import ArmExecution
from reachgrasp.physics.lift import HandLiftTest
from reachgrasp.physics.params import load_params


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--robots", nargs="+", default=["fetch", "staubli_barrett"])
    ap.add_argument("--scenes", type=int, default=36)
    ap.add_argument("--steps-ms", type=float, nargs="+", default=[2.0, 1.0, 0.5])
    ap.add_argument("--out", default="out/bench_lift_step")
    args = ap.parse_args()
    pick = dataclasses.replace(method("SA-Ours+obst pickable"), prove=False)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    rows = []
    for robot in args.robots:
        scenes = study_scenes(robot, args.scenes)
        runner = PickRunner(load_maps(scenes, False, None))
        for si, scene in enumerate(tqdm(scenes, desc=robot, unit="scene")):
            r = runner(PickTask(scene, pick, 10000, si, None, keep=True))
            tried = r.run_json["tried"][-1] if r.run_json else None
            if not r.planned or tried is None:
                continue
            g = r.grasps_json["grasps"][tried["grasp_index"]]
            sc = runner.prepared(scene).scene
            for dt in args.steps_ms:
                params = load_params(timestep=dt / 1000.0)
                t = time.perf_counter()
                hand = HandLiftTest.from_scene(sc, params=params).run(g)
                arm = ArmExecution.from_scene(sc, params=params).run(
                    np.array(tried["path"]), g, np.array(tried["hand_dofs"]))
                rows.append({"robot": robot, "scene": scene, "step_ms": dt,
                             "hand": bool(hand.success), "arm": bool(arm.success),
                             "hand_wall_s": float(hand.wall_seconds),
                             "arm_wall_s": float(arm.wall_seconds),
                             "seconds": time.perf_counter() - t})
    (out / "lift_step.json").write_text(json.dumps(rows, indent=1))
    print("| robot | step (ms) | lift (a) hand | lift (b) arm | hand wall s median | "
          "arm wall s median |")
    print("|---|---|---|---|---|---|")
    for robot in args.robots:
        for dt in args.steps_ms:
            sel = [x for x in rows if x["robot"] == robot and x["step_ms"] == dt]
            if not sel:
                continue
            h = sum(x["hand"] for x in sel)
            a = sum(x["arm"] for x in sel)
            n = len(sel)
            print(f"| {robot} | {dt:g} | {h / n:.2f} ({h}/{n}) | {a / n:.2f} ({a}/{n}) | "
                  f"{np.median([x['hand_wall_s'] for x in sel]):.2f} | "
                  f"{np.median([x['arm_wall_s'] for x in sel]):.2f} |")
    for robot in args.robots:
        by = {}
        for x in rows:
            if x["robot"] == robot:
                by.setdefault(x["scene"], {})[x["step_ms"]] = (x["hand"], x["arm"])
        changed = [s for s, v in by.items() if len(set(v.values())) > 1]
        print(f"{robot}: outcomes that differ between steps in {len(changed)} of {len(by)} "
              f"scenes: {', '.join(s.split('/')[-1] for s in changed) or '-'}")


if __name__ == "__main__":
    main()
