"""Mesh-faithful collision against python-fcl on the URDF's own meshes (the peer and judge).

For the Franka Panda, Kuka iiwa and xArm6 of ``pybullet_data`` (meshes unchanged, no SRDF:
pairs touching at the zero pose are off), N random configurations within the joint limits
are checked by our collision model and by python-fcl (BVH of each link's triangles, the same
checked pairs). Prints per robot and covering: false accepts (exact collision that we
accept; must be 0), false rejections (share of exactly free configurations we reject), and
the check time per configuration, ours (compiled kernel, one thread) against fcl. The
``box`` rows are the former rule (each mesh as its oriented bounding box plus up to 48
spheres covering it). Also: pairs the zero-pose rule switched off although their meshes do
not touch exactly at the zero pose.

    nice python benchmarks/mesh_collision.py [--n 10000] [--margin 0.01] [--spheres 16]
"""

from __future__ import annotations

import argparse
import os
import time

import numba
import numpy as np

from reachgrasp.robots.collision import CollisionModel
from reachgrasp.robots.mesh_reference import ExactChecker
from reachgrasp.robots.model import RobotModel

ROBOTS = {"panda": ("franka_panda/panda.urdf", "panda_link0", "panda_hand"),
          "kuka_iiwa": ("kuka_iiwa/model.urdf", "lbr_iiwa_link_0", "lbr_iiwa_link_7"),
          "xarm6": ("xarm/xarm6_robot.urdf", "link_base", "link6")}


def main() -> None:
    import pybullet_data

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=10_000, help="random configurations per robot")
    ap.add_argument("--margin", type=float, default=0.01, help="clearance (m), as Robot's")
    ap.add_argument("--spheres", type=int, default=16, help="covering spheres per mesh")
    ap.add_argument("--seed", type=int, default=1)
    args = ap.parse_args()
    numba.set_num_threads(1)
    root = pybullet_data.getDataPath()
    rows = []
    for name, (urdf, base, tip) in ROBOTS.items():
        model = RobotModel.from_urdf(os.path.join(root, urdf), base=base, tip=tip, name=name)
        Q = model.random_configurations(args.n, np.random.default_rng(args.seed))
        q0 = np.clip(np.zeros(model.dof), model.lower, model.upper)
        for label, n_sph in (("box", 0), (f"spheres<={args.spheres}", args.spheres)):
            col = CollisionModel(model, margin=args.margin, mesh_spheres=n_sph)
            judge = ExactChecker(model, pairs=col.link_pairs)
            col.in_collision(Q[:8])  # compiled before timing
            t = time.perf_counter()
            ours = col.in_collision(Q)
            t_ours = (time.perf_counter() - t) / len(Q)
            t = time.perf_counter()
            exact = judge.in_collision(Q)
            t_fcl = (time.perf_counter() - t) / len(Q)
            near = sum(not judge.in_collision(q0, pairs=[tuple(sorted(p))])
                       for p in col.default_disabled)
            rows.append((name, label, len(col.s_frame), len(col.link_pairs), near,
                         float(exact.mean()), int(np.sum(exact & ~ours)),
                         float(np.sum(ours & ~exact) / max(1, np.sum(~exact))),
                         t_ours * 1e6, t_fcl * 1e6))
    print(f"{args.n:,} random configurations per robot, margin {args.margin} m, "
          f"judge python-fcl (mesh BVH)\n")
    print(f"{'robot':10} {'covering':12} {'spheres':>7} {'pairs':>5} {'off,near':>8} "
          f"{'exact coll':>10} {'false acc':>9} {'false rej':>9} {'ours us':>8} {'fcl us':>8}")
    for r in rows:
        print(f"{r[0]:10} {r[1]:12} {r[2]:7d} {r[3]:5d} {r[4]:8d} {r[5]:10.2%} {r[6]:9d} "
              f"{r[7]:9.2%} {r[8]:8.1f} {r[9]:8.0f}")


if __name__ == "__main__":
    main()
