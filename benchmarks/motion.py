"""Motion planning of planned grasps: plan attempts and planning time per attempt.

For each scene, grasps are planned with the scene planner (SA-Ours: reachability energy with
the scene's obstacles embedded; SA-C&P: contacts and potential), 20 grasps in the planner's
own order (``--select energy``, the paper's method), then motion-planned in that order from
the robot's ready pose until one yields a full path (``reachgrasp.motion.plan_attempts``).
Prints, per robot and method: success rate (scenes with a valid path), mean plan attempts
until it, and the median / p90 time per attempt, timed over every grasp of the list (each
grasp's attempt is independent of the others: the same seed and result inside or outside
``plan_attempts``), and the fraction of all grasps that plan.

Peer (``--peer``): the same attempts with a plain OMPL set-up, as one would first write it:
RRT-Connect only (no straight segment first), OMPL's own motion validator calling the
Python state checker at the same resolution, and ``SimpleSetup.simplifySolution()``.

    nice python benchmarks/motion.py                      # default scene set
    nice python benchmarks/motion.py --scenes fetch/crowded --seeds 5 --peer
"""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

import numpy as np

from reachgrasp.motion import MotionConfig, grasp_targets, motion_scene, plan_attempts
from reachgrasp.motion.planning import plan_grasp
from reachgrasp.workspace.planning import plan_scene
from reachgrasp.workspace.prepare import prepare
from reachgrasp.workspace.scene import load_scene

DEFAULT_SCENES = ["fetch/crowded", "fetch/mustard_0", "fetch/bleach_4", "fetch/pringles_2",
                  "fetch/shaving_7", "staubli_barrett/crowded", "staubli_barrett/mustard_0",
                  "staubli_barrett/bleach_4", "staubli_barrett/pringles_2",
                  "staubli_barrett/shaving_7"]
METHODS = [("SA-Ours", "reachability"), ("SA-C&P", "contact_potential")]
PAPER = {"fetch": {"SA-C&P": 2.75, "SA-Ours": 1.10},
         "staubli_barrett": {"SA-C&P": 6.2, "SA-Ours": 1.27}}


def _peer_connect(checker, lower, upper, start, goals, step, time_limit, seed, simplify=True,
                  planner_range=0.0):
    """Plain OMPL: per-state Python callback, OMPL's motion validator and simplifier."""
    from ompl import base as ob
    from ompl import geometric as og

    from reachgrasp.motion.rrt import RRTResult, _lib, _seed

    _, _, ou, _ = _lib()
    d = len(start)
    space = ob.RealVectorStateSpace(d)
    b = ob.RealVectorBounds(d)
    for i in range(d):
        b.setLow(i, float(lower[i]))
        b.setHigh(i, float(upper[i]))
    space.setBounds(b)
    _seed(ou, seed)
    ss = og.SimpleSetup(space)
    ss.setStateValidityChecker(lambda s: checker.valid_one(np.array(s[0:d])))
    si = ss.getSpaceInformation()
    si.setStateValidityCheckingResolution(step / space.getMaximumExtent())
    ss.setPlanner(og.RRTConnect(si))
    s = si.allocState()
    s[0:d] = [float(x) for x in start]
    ss.setStartState(s)
    G = ob.GoalStates(si)
    for g in goals:
        gs = si.allocState()
        gs[0:d] = [float(x) for x in g]
        G.addState(gs)
    ss.setGoal(G)
    ss.setup()
    t = time.perf_counter()
    ss.solve(max(1e-3, time_limit))
    solve = time.perf_counter() - t
    if not ss.haveExactSolutionPath():
        return RRTResult(None, -1, solve, 0.0)
    t = time.perf_counter()
    ss.simplifySolution()
    simp = time.perf_counter() - t
    p = ss.getSolutionPath()
    P = np.array([p.getState(i)[0:d] for i in range(p.getStateCount())])
    k = int(np.argmin(np.linalg.norm(goals - P[-1], axis=1)))
    return RRTResult(P, k, solve, simp)


def _use_peer(on: bool) -> None:
    import reachgrasp.motion.planning as planning
    import reachgrasp.motion.rrt as rrt

    planning.connect = _peer_connect if on else rrt.connect
    planning.straight = (lambda *a: -1) if on else rrt.straight


def _row(scene, method, seed, res, rest, variant) -> dict:
    every = res.tried + rest
    return dict(scene=scene, robot=scene.split("/")[0], method=method, seed=seed,
                variant=variant, attempts=res.attempts, first_valid=res.first_valid,
                planned=res.plan is not None, grasps=len(every),
                attempt_ms=[1e3 * p.seconds for p in every],
                outcomes=[str(p.outcome) for p in every],
                path_rad=res.plan.length if res.plan else None)


def _table(rows: list[dict]) -> None:
    print("\n| robot | method | variant | scenes x seeds | success | mean attempts (paper) "
          "| grasps that plan | attempt median ms | attempt p90 ms | attempts timed |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    keys = dict.fromkeys((r["robot"], r["method"], r["variant"]) for r in rows)
    for robot, method, variant in keys:
        rs = [r for r in rows if (r["robot"], r["method"], r["variant"]) == (robot, method,
                                                                             variant)]
        ok = [r for r in rs if r["planned"]]
        ms = np.concatenate([r["attempt_ms"] for r in rs]) if rs else np.zeros(0)
        att = np.mean([r["attempts"] for r in ok]) if ok else float("nan")
        paper = PAPER.get(robot, {}).get(method)
        plans = np.mean([o == "planned" for r in rs for o in r["outcomes"]])
        print(f"| {robot} | {method} | {variant} | {len(rs)} | {len(ok) / len(rs):.2f} | "
              f"{att:.2f} ({paper if paper else '-'}) | {plans:.2f} | {np.median(ms):.1f} | "
              f"{np.percentile(ms, 90):.1f} | {len(ms)} |")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scenes", nargs="+", default=DEFAULT_SCENES)
    ap.add_argument("--steps", type=int, default=10000)
    ap.add_argument("--seeds", type=int, default=1, help="planner seeds per scene")
    ap.add_argument("--time-limit", type=float, default=1.0, help="s per attempt")
    ap.add_argument("--peer", action="store_true", help="also run the plain OMPL peer")
    ap.add_argument("--out", default="motion_benchmark.json")
    args = ap.parse_args()
    rows = []
    cfg = MotionConfig(time_limit=args.time_limit)
    t_all = time.perf_counter()
    warm = False
    for name in args.scenes:
        ps = prepare(load_scene(name))
        ms = motion_scene(ps, cfg)
        for seed in range(args.seeds):
            for method, energy in METHODS:
                res = plan_scene(ps, energy=energy, steps=args.steps, seed=seed,
                                 select="energy")
                targets = grasp_targets(res, ps)
                if not warm and targets:  # first use: OMPL import and kernel loading
                    plan_grasp(ms, targets[0])
                    warm = True
                variants = [("ours", False)] + ([("peer", True)] if args.peer else [])
                for variant, peer in variants:
                    _use_peer(peer)
                    att = plan_attempts(ps, res, scene=ms)
                    rest = [plan_grasp(ms, t) for t in targets[att.attempts:]]
                    _use_peer(False)
                    rows.append(_row(name, method, seed, att, rest, variant))
                    r = rows[-1]
                    ms_ = r["attempt_ms"] or [float("nan")]
                    print(f"{name:28} {method:8} seed {seed} {variant:4} attempts "
                          f"{r['attempts']:2d} first valid {r['first_valid']} per attempt "
                          f"{np.median(ms_):.1f} ms (max {max(ms_):.1f}); "
                          f"{r['outcomes'].count('planned')}/{r['grasps']} plan", flush=True)
    _table(rows)
    Path(args.out).write_text(json.dumps(rows, indent=1))
    print(f"\n{len(rows)} runs in {time.perf_counter() - t_all:.0f} s; rows in {args.out}")


if __name__ == "__main__":
    main()
