"""Grasp and execution files in the formats of ``plan --scene`` and ``execute``, made here.

Each grasp puts the hand where the Fetch's wrist is at a chosen arm configuration, so the
arm configuration ``q`` and the hand pose agree as they do for an IK-verified grasp.
"""

from __future__ import annotations

import json

import numpy as np
import pytest

from reachgrasp.grasping.hands import load_hand
from reachgrasp.robots.kinematics import forward_kinematics
from reachgrasp.transforms import invert
from reachgrasp.workspace.scene import load_scene

SCENE = "fetch/crowded"


def arm_configs(model, n: int, seed: int = 0) -> np.ndarray:
    """``n`` configurations reaching forward over the table (joint limits respected)."""
    rng = np.random.default_rng(seed)
    base = np.array([0.3, 0.0, 0.3, 0.0, -1.2, 0.0, 0.9, 0.0])
    q = base + rng.uniform(-0.35, 0.35, (n, model.dof))
    return np.clip(q, model.lower, model.upper)


def scene_grasps(fetch, n: int = 4, seed: int = 0, reachable=None, epsilon=None) -> dict:
    """A grasps.json mapping for ``fetch/crowded`` (README "grasps.json" fields)."""
    scene = load_scene(SCENE)
    hand = load_hand(scene.hand)
    m = fetch.model
    k, off = m.frame_of(scene.hand_link)
    tip_from_hand = invert(off) @ m.tip_offset
    Q = arm_configs(m, n, seed)
    tips = forward_kinematics(m, Q)
    joints = hand.joint_values(hand.dof_default)
    grasps = []
    for i in range(n):
        pw = tips[i] @ invert(tip_from_hand)
        ok = True if reachable is None else bool(reachable[i])
        eps = 0.1 if epsilon is None else float(epsilon[i])
        grasps.append({
            "pose_world": pw.tolist(), "pose_object": (invert(scene.object_pose) @ pw).tolist(),
            "dofs": hand.dof_default.tolist(), "joints": joints.tolist(), "energy": -1.0 - i,
            "epsilon": eps, "volume": 0.01, "contacts": [], "terms": {},
            "pose_robot": tips[i].tolist(), "sdf": 1.5, "ik_reachable": ok,
            "q": Q[i].tolist() if ok else None, "joint_names": m.joint_names})
    return {"hand": scene.hand, "object": {"name": "cylinder_r0.0375_h0.25"}, "seed": seed,
            "grasps": grasps, "scene": scene.name, "robot": "fetch",
            "reachability_link": m.tip}


def execution_file(fetch, grasps: dict, lifts: list, steps: int = 5,
                   shuffle_names: bool = True) -> dict:
    """A run.json mapping (``tried`` list, issue 12's fields): grasp k is tried k-th; a lift
    of None means no arm path was found, True / False a path from the rest configuration to
    the grasp's ``q`` (joint names in reversed order) and that lift result."""
    m = fetch.model
    names = list(m.joint_names)
    order = np.arange(m.dof)[::-1] if shuffle_names else np.arange(m.dof)
    start = np.clip(np.zeros(m.dof), m.lower, m.upper)
    tried = []
    for k, lift in enumerate(lifts):
        q = grasps["grasps"][k]["q"]
        planned = lift is not None
        path = None
        if planned:
            path = np.linspace(start, np.asarray(q), steps)[:, order].tolist()
        tried.append({"attempt": k + 1, "planned": planned, "plan_seconds": 0.01, "path": path,
                      "joint_names": [names[j] for j in order], "lift_success": lift,
                      "object_drop_m": 0.0})
    return {"attempts": len(tried), "first_valid": 0, "lift_success": lifts[0], "tried": tried}


@pytest.fixture()
def write_json(tmp_path):
    def write(name: str, data: dict):
        p = tmp_path / name
        p.write_text(json.dumps(data))
        return p

    return write


@pytest.fixture()
def make_grasps(fetch):
    return lambda **kw: scene_grasps(fetch, **kw)


@pytest.fixture()
def make_execution(fetch):
    return lambda grasps, lifts, **kw: execution_file(fetch, grasps, lifts, **kw)
