"""Fingerprints of fixed-seed outputs, to show that a refactor leaves results bit-identical.

Hashes (SHA-256 of the raw float64 / int / bool bytes):

* ``map``: a fresh fetch-paper build (reachable mask, joint indices and values, SDF);
* ``chains``: two 10,000-step SA-C&P chains per hand (Barrett, Fetch gripper) on the YCB
  mustard bottle: best-list energies, variables and terms, both energy traces;
* ``scenes``: ``plan_scene`` with IK checks on ``fetch/crowded`` and
  ``staubli_barrett/bleach_4`` (embedded map and SDF, every grasp's pose, DOFs, joints,
  energy, epsilon, contacts, terms, SDF, IK success and joint solution);
* ``field``: 20,000 value + gradient queries of the fetch-paper field.

    python tools/fingerprint.py -o before.json [--skip-build]
    python tools/fingerprint.py -o after.json && diff before.json after.json

It imports through the package's public modules, trying the current layout first.
"""

from __future__ import annotations

import argparse
import hashlib
import json
import warnings

import numpy as np


def _h(*arrays) -> str:
    h = hashlib.sha256()
    for a in arrays:
        a = np.ascontiguousarray(np.asarray(a))
        h.update(str(a.dtype).encode())
        h.update(str(a.shape).encode())
        h.update(a.tobytes())
    return h.hexdigest()[:20]


def _imports():
    try:
        from reachgrasp.workspace.planning import plan_scene
        from reachgrasp.workspace.prepare import prepare
        from reachgrasp.workspace.scene import load_scene
    except ImportError:
        from reachgrasp.grasping.scene import load_scene
        from reachgrasp.grasping.scene_planning import plan_scene, prepare
    return load_scene, prepare, plan_scene


def fp_map() -> dict:
    from reachgrasp.reachability.build import build_map
    from reachgrasp.reachability.grid import preset
    from reachgrasp.robots.registry import load_robot

    spec = preset("fetch-paper")
    rmap = build_map(load_robot("fetch", tip=spec.link), spec, seed=0, progress=False)
    return {"reachable": _h(rmap.reachable), "joint_indices": _h(rmap.joint_indices),
            "joint_values": _h(rmap.joint_values), "sdf": _h(rmap.sdf),
            "n_reachable": int(rmap.n_reachable)}


def fp_chains() -> dict:
    from reachgrasp.grasping.annealing import run_chain
    from reachgrasp.grasping.planner import GraspPlanner

    out = {}
    for hand in ("barrett", "fetch_gripper"):
        pl = GraspPlanner(hand, "ycb:006_mustard_bottle")
        for seed in (0, 1):
            c = run_chain(pl.context, pl.energy, pl.space, 10000, seed=seed,
                          best_size=80)
            E = [e.energy for e in c.best.entries]
            V = [e.state.variables for e in c.best.entries]
            terms = [sorted(e.state.terms.items()) for e in c.best.entries]
            out[f"{hand}/{seed}"] = {
                "best": _h(np.array(E), np.array(V)), "terms": _h(np.array(
                    [v for t in terms for _, v in t])),
                "traces": _h(c.energy_trace, c.best_trace),
                "counts": [c.steps, c.attempts, c.failed_steps, c.evaluations]}
    return out


def fp_scenes() -> dict:
    load_scene, prepare, plan_scene = _imports()
    out = {}
    for name in ("fetch/crowded", "staubli_barrett/bleach_4"):
        ps = prepare(load_scene(name))
        res = plan_scene(ps, steps=10000, seed=0)
        g = res.grasps
        truth = getattr(res, "checks", None)
        if truth is None:
            truth = res.extras["truth"]
            sdf = [t["sdf"] for t in truth]
            ok = [t["ik_reachable"] for t in truth]
            q = [t["q"] if t["q"] is not None else [np.nan] for t in truth]
        else:
            sdf = [t.sdf for t in truth]
            ok = [t.ik_reachable for t in truth]
            q = [t.q if t.q is not None else [np.nan] for t in truth]
        emb = ps.rmap_embedded
        out[name] = {
            "embedded": _h(emb.reachable, emb.joint_indices, emb.joint_values, emb.sdf),
            "poses": _h(np.array([x.pose_object for x in g])),
            "hand": _h(np.array([x.dofs for x in g]), np.array([x.joints for x in g]),
                       np.array([x.pregrasp_dofs for x in g])),
            "scores": _h(np.array([x.energy for x in g]), np.array([x.epsilon for x in g]),
                         np.array([x.volume for x in g])),
            "contacts": _h(np.array([[*c.point, *c.normal, c.mu] for x in g
                                     for c in x.contacts])),
            "terms": _h(np.array([v for x in g for _, v in sorted(x.terms.items())])),
            "truth": _h(np.array(sdf), np.array(ok), np.concatenate([np.ravel(v) for v in q])),
            "n_reachable": int(sum(ok)),
        }
    return out


def fp_field() -> dict:
    from reachgrasp.reachability.cache import cached_map

    field = cached_map("fetch", "fetch-paper", progress=False).field()
    rng = np.random.default_rng(7)
    P = np.column_stack([rng.uniform(-0.2, 1.4, (20000, 3)),
                         rng.uniform(-4, 4, (20000, 3))])
    v, g = field.value_and_gradient(P)
    return {"value": _h(v), "gradient": _h(g)}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("-o", "--output", required=True)
    ap.add_argument("--skip-build", action="store_true", help="leave out the map build")
    args = ap.parse_args()
    warnings.simplefilter("ignore")
    res = {"field": fp_field(), "chains": fp_chains(), "scenes": fp_scenes()}
    if not args.skip_build:
        res["map"] = fp_map()
    with open(args.output, "w") as fh:
        json.dump(res, fh, indent=1, sort_keys=True)
    print(json.dumps(res, indent=1, sort_keys=True))


if __name__ == "__main__":
    main()
