"""Where SA-Ours's candidates fail: reachability by the map and by IK, closure, contacts.

For each scene, one 10,000-step chain of SA-Ours with the scene embedded (no restarts) keeps
its 80 best states; every state is closed two ways (GraspIt's autograsp where annealing left
it; with the retries, moved in with the posture held, then opened and moved in, see
``reachgrasp.grasping.closing``) and each result is checked by collision-aware IK in the full
scene. Printed per scene and reachability offset: candidates inside the map's reachable
region (R > 0), IK-reachable, in 6-D force closure and useful (both) per closing, useful and
admissible; for the GraspIt-closed ones that are admissible but not in closure, which links
touch (fingers touching, palm, proximal links) and the palm's median distance to the object.
Peer: the same candidates closed GraspIt's way.

    python benchmarks/candidate_failures.py staubli_barrett/bleach_4 staubli_barrett/mustard_4
    python benchmarks/candidate_failures.py --offsets 0.5 0 --seed 0 staubli_barrett/shaving_4
"""

from __future__ import annotations

import argparse
import dataclasses
from collections import Counter

import numpy as np

from reachgrasp.grasping.closing import close_candidate
from reachgrasp.grasping.planner import GraspPlanner, PlannerConfig
from reachgrasp.grasping.world import hand_link_poses
from reachgrasp.transforms import invert
from reachgrasp.workspace.energy import ReachabilityEnergy, SceneBinding
from reachgrasp.workspace.prepare import prepare
from reachgrasp.workspace.scene import load_scene
from reachgrasp.workspace.verify import verify


def touching(closed, root: str) -> str:
    """Label of the links in contact: '3 links+palm+prox' (fingers' links touching, the root
    link, a proximal link among them)."""
    links = {c.link for c in closed.contacts}
    tags = [f"{len(links - {root})} links"] + [t for t, ok in (
        ("palm", root in links), ("prox", any(n.endswith("proximal") for n in links))) if ok]
    return "+".join(tags)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("scenes", nargs="+")
    ap.add_argument("--offsets", type=float, nargs="+", default=[0.5, 0.0],
                    help="reachability SDF offsets (0.5: the paper methods' default here)")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--steps", type=int, default=10000)
    args = ap.parse_args()
    print(f"{'scene':28} {'off':>4} {'cands':>5} {'R>0':>4} {'IK':>4} | fc / useful / "
          "useful & R>0: GraspIt, retries | admissible, not fc (GraspIt): links touching, "
          "palm distance")
    for name in args.scenes:
        ps = prepare(load_scene(name))
        Tinv = invert(ps.scene.object_pose)
        obstacles = [dataclasses.replace(s, pose=Tinv @ s.pose)
                     for s in ps.scene.world_shapes()]
        for off in args.offsets:
            en = ReachabilityEnergy(offset=off)
            planner = GraspPlanner(ps.loaded_hand(), ps.obj, en, obstacles=obstacles,
                                   object_pose_world=ps.scene.object_pose,
                                   config=PlannerConfig(steps=args.steps, seed=args.seed),
                                   scene=SceneBinding(ps.field(True), ps.hand_to_link))
            hand, world, obj = planner.hand, planner.world, planner.obj
            states = [e.state for e in planner.run_chain(args.steps, args.seed).best.entries]
            adm = np.array([s.terms.get("reachability", 0.0) > 0 for s in states])
            closings = {}
            for how in ("graspit", "retries"):
                out = [close_candidate(hand, world, s.pose_object, s.dofs, s.joints,
                                       planner._epsilon, retry=how == "retries")
                       for s in states]
                link = np.array([ps.scene.object_pose @ c.pose @ ps.hand_to_link for c in out])
                ik = verify(ps, link, seed=args.seed).success
                closings[how] = (out, ik)
            fc = {k: np.array([c.force_closure for c in v[0]]) for k, v in closings.items()}
            use = {k: fc[k] & closings[k][1] for k in closings}
            plain = closings["graspit"][0]
            bad = [c for c, a, f in zip(plain, adm, fc["graspit"], strict=True) if a and not f]
            palm = []
            for c in bad:
                P = hand_link_poses(hand, c.pose, c.joints)[0]
                pts = hand.links[0].points @ P[:3, :3].T + P[:3, 3]
                palm.append(float(obj.query(pts)[0].min()))
            cats = Counter(touching(c, hand.links[0].name) for c in bad).most_common(4)
            cols = ", ".join(f"{int(fc[k].sum())} / {int(use[k].sum())} / "
                             f"{int((use[k] & adm).sum())}" for k in ("graspit", "retries"))
            print(f"{name:28} {off:4.1f} {len(states):5d} {int(adm.sum()):4d} "
                  f"{int(closings['graspit'][1].sum()):4d} | {cols} | {len(bad)}: "
                  f"{', '.join(f'{k} {n}' for k, n in cats)}; palm "
                  f"{1000 * np.median(palm) if palm else float('nan'):.0f} mm", flush=True)


if __name__ == "__main__":
    main()
