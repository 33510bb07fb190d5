"""IK benchmark: reachgrasp's collision-aware IK vs TRAC-IK and pybullet IK, same run.

Sets (per robot):
* ``known``: poses from FK of random collision-free configurations (known reachable);
* ``grid``: poses drawn from the cells of the paper's Fetch grid (x 0..1.2, y -1.1..1.1,
  z 0..2 m at 0.1 m; roll step pi, pitch/yaw pi/4); for the Panda a box around its base.

Every answer of every solver goes through the same check: FK within 1 mm / 0.01 rad, joint
limits, and reachgrasp's collision model. TRAC-IK (pytracik, Speed, 5 ms timeout) is retried
with random seeds up to ``--tracik-tries`` times while its answer collides; pybullet
(calculateInverseKinematics, 200 iterations) up to ``--pybullet-tries`` random restarts.

Usage::

    python benchmarks/ik.py                # 10,000 poses per set, Fetch and Panda
    python benchmarks/ik.py --n 2000 --robots fetch
"""

from __future__ import annotations

import argparse
import os
import time

import numba
import numpy as np

from reachgrasp.robots.collision import CollisionModel
from reachgrasp.robots.ik import IKSolver
from reachgrasp.robots.kinematics import forward_kinematics
from reachgrasp.robots.model import RobotModel
from reachgrasp.robots.registry import load_robot
from reachgrasp.transforms import matrix_to_quat, pose_from_xyz_rpy, rotation_angle

TOL_P, TOL_R = 1e-3, 1e-2


def panda_robot():
    import pybullet_data

    path = os.path.join(pybullet_data.getDataPath(), "franka_panda", "panda.urdf")
    model = RobotModel.from_urdf(path, base="panda_link0", tip="panda_link8", name="panda")
    return model, CollisionModel(model, margin=0.01), path


def verify(model, col, T, q):
    """Mask of answers that pass FK tolerance, limits and the collision check."""
    ok = np.all(np.isfinite(q), axis=1)
    if not ok.any():
        return ok
    qq = np.where(np.isfinite(q), q, 0.0)
    F = forward_kinematics(model, qq)
    pe = np.linalg.norm(F[:, :3, 3] - T[:, :3, 3], axis=1)
    re = rotation_angle(F[:, :3, :3], T[:, :3, :3])
    ok &= (pe < TOL_P * 1.01) & (re < TOL_R * 1.01) & model.within_limits(qq, 1e-6)
    ok &= ~col.in_collision(qq)
    return ok


def grid_poses(name, n, rng):
    if name == "fetch":
        ax = [np.arange(0, 1.2 - 1e-9, 0.1), np.arange(-1.1, 1.1 - 1e-9, 0.1),
              np.arange(0, 2.0 - 1e-9, 0.1), np.arange(-np.pi, np.pi - 1e-9, np.pi),
              np.arange(-np.pi, np.pi - 1e-9, np.pi / 4), np.arange(-np.pi, np.pi - 1e-9,
                                                                    np.pi / 4)]
        idx = [rng.integers(0, len(a), n) for a in ax]
        v = np.stack([a[i] for a, i in zip(ax, idx, strict=True)], axis=1)
        return pose_from_xyz_rpy(v[:, :3], v[:, 3:])
    xyz = rng.uniform([-0.9, -0.9, -0.2], [0.9, 0.9, 1.2], (n, 3))
    return pose_from_xyz_rpy(xyz, rng.uniform(-np.pi, np.pi, (n, 3)))


def known_poses(model, col, n, rng):
    out = []
    while sum(len(o) for o in out) < n:
        Q = model.random_configurations(4 * n, rng)
        out.append(Q[~col.in_collision(Q)])
    Q = np.concatenate(out)[:n]
    return forward_kinematics(model, Q)


def run_ours(solver, T, threads):
    numba.set_num_threads(threads)
    solver.solve(T[:4])  # warm (compiled code is cached on disk)
    t = time.perf_counter()
    res = solver.solve(T, seed=0)
    dt = time.perf_counter() - t
    numba.set_num_threads(numba.config.NUMBA_NUM_THREADS)
    return res.q, dt


def _root_link(model):
    children = {j.child for j in model._robot.joints}
    return next(lk.name for lk in model._robot.links if lk.name not in children)


def run_tracik(model, col, urdf_text, T, tries, rng):
    import pytracik

    # KDL rejects a root link with inertia (the Panda's): hang the robot on a dummy root.
    root = "reachgrasp_dummy_root"
    i = urdf_text.index(">", urdf_text.index("<robot")) + 1
    urdf_text = (urdf_text[:i] + f'<link name="{root}"/><joint name="{root}_joint" type="fixed">'
                 f'<parent link="{root}"/><child link="{_root_link(model)}"/></joint>'
                 + urdf_text[i:])
    s = pytracik.TRAC_IK(model.base, model.tip, urdf_text, 0.005, 1e-5, pytracik.SolveType.Speed)
    # KDL reads some URDFs' limits as [0, 0] (the Panda's): give TRAC-IK the model's limits.
    big = 3.0e38
    pytracik.set_joint_limits(s, list(np.where(model.continuous, -big, model.lower)),
                              list(np.where(model.continuous, big, model.upper)))
    q = np.full((len(T), model.dof), np.nan)
    t = time.perf_counter()
    for i in range(len(T)):
        quat = matrix_to_quat(T[i, :3, :3])
        for _ in range(tries):
            seed = model.random_configurations(1, rng)[0]
            out = pytracik.ik(s, seed, *T[i, :3, 3], *quat)
            if out[0] < 0:
                break  # TRAC-IK found nothing within its timeout
            qi = np.asarray(out[1:1 + model.dof])
            qi = np.where(model.continuous, (qi + np.pi) % (2 * np.pi) - np.pi, qi)
            if not col.in_collision(qi):
                q[i] = qi
                break
    return q, time.perf_counter() - t


def run_pybullet(model, col, urdf_path, T, tries, rng):
    import pybullet as p

    cid = p.connect(p.DIRECT)
    body = p.loadURDF(urdf_path, useFixedBase=True, physicsClientId=cid)
    names = {}
    movable = []
    for j in range(p.getNumJoints(body, physicsClientId=cid)):
        info = p.getJointInfo(body, j, physicsClientId=cid)
        names[info[1].decode()] = j
        if info[2] != p.JOINT_FIXED:
            movable.append(info[1].decode())
        if info[12].decode() == model.tip:
            tip = j
    cols = [movable.index(n) for n in model.joint_names]
    jidx = [names[n] for n in model.joint_names]
    q = np.full((len(T), model.dof), np.nan)
    t = time.perf_counter()
    for i in range(len(T)):
        quat = matrix_to_quat(T[i, :3, :3])
        for _ in range(tries):
            q0 = model.random_configurations(1, rng)[0]
            for jj, v in zip(jidx, q0, strict=True):
                p.resetJointState(body, jj, v, physicsClientId=cid)
            sol = p.calculateInverseKinematics(
                body, tip, T[i, :3, 3], quat, lowerLimits=list(model.lower),
                upperLimits=list(model.upper), jointRanges=list(model.upper - model.lower),
                restPoses=list(q0), maxNumIterations=200, residualThreshold=1e-5,
                physicsClientId=cid)
            qi = np.asarray(sol)[cols]
            qi = np.where(model.continuous, (qi + np.pi) % (2 * np.pi) - np.pi, qi)
            if verify(model, col, T[i:i + 1], qi[None])[0]:
                q[i] = qi
                break
    dt = time.perf_counter() - t
    p.disconnect(cid)
    return q, dt


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=10_000, help="poses per set")
    ap.add_argument("--n-peers", type=int, default=None,
                    help="poses per set for TRAC-IK/pybullet (default: --n)")
    ap.add_argument("--robots", nargs="+", default=["fetch", "panda"])
    ap.add_argument("--tracik-tries", type=int, default=5)
    ap.add_argument("--pybullet-tries", type=int, default=5)
    ap.add_argument("--no-pybullet", action="store_true")
    args = ap.parse_args()
    npeer = args.n_peers or args.n
    rows = []
    for name in args.robots:
        if name == "panda":
            model, col, path = panda_robot()
        else:
            r = load_robot(name)
            model, col = r.model, r.collision
            from reachgrasp.robots.registry import _data_path

            path = str(_data_path(r.spec.urdf))
        rng = np.random.default_rng(7)
        solver = IKSolver(model, col)
        sets = {"known": known_poses(model, col, args.n, rng), "grid": grid_poses(name, args.n,
                                                                                 rng)}
        for sname, T in sets.items():
            q1, t1 = run_ours(solver, T, 1)
            q2, t2 = run_ours(solver, T, 2)
            ok1 = verify(model, col, T, q1)
            ok2 = verify(model, col, T, q2)
            Tp = T[:npeer]
            qt, tt = run_tracik(model, col, model.urdf_text, Tp, args.tracik_tries,
                                np.random.default_rng(1))
            okt = verify(model, col, Tp, qt)
            row = dict(robot=name, set=sname, n=len(T), ours=ok1.mean(), ours_2t=ok2.mean(),
                       qps1=len(T) / t1, qps2=len(T) / t2, tracik=okt.mean(),
                       tracik_qps=len(Tp) / tt,
                       agree=(ok1[:npeer] & okt).sum() / max(1, okt.sum()),
                       ours_not_tracik=int((ok1[:npeer] & ~okt).sum()))
            if not args.no_pybullet:
                npb = min(npeer, 2000)
                qb, tb = run_pybullet(model, col, path, T[:npb], args.pybullet_tries,
                                      np.random.default_rng(2))
                okb = verify(model, col, T[:npb], qb)
                row.update(pybullet=okb.mean(), pybullet_qps=npb / tb)
            rows.append(row)
            print(row, flush=True)
    print()
    hdr = (f"{'robot':8} {'set':6} {'n':>6} {'ours':>7} {'TRAC-IK':>7} {'pybullet':>8} "
           f"{'agree':>7} {'ours q/s 1T':>11} {'ours q/s 2T':>11} {'TRAC q/s':>9} "
           f"{'pyb q/s':>8} {'x TRAC/core':>11}")
    print(hdr)
    for r in rows:
        print(f"{r['robot']:8} {r['set']:6} {r['n']:6d} {r['ours']:7.4f} {r['tracik']:7.4f} "
              f"{r.get('pybullet', float('nan')):8.4f} {r['agree']:7.4f} {r['qps1']:11.0f} "
              f"{r['qps2']:11.0f} {r['tracik_qps']:9.0f} {r.get('pybullet_qps', float('nan')):8.0f}"
              f" {r['qps1'] / r['tracik_qps']:11.1f}")
    print("\nagree = fraction of TRAC-IK's collision-free solutions that ours also solves.")


if __name__ == "__main__":
    main()
