"""Compile (or load from numba's cache) every kernel that planning in a scene uses, once.

:func:`warm_up` runs each compiled path on tiny data: a small map build (IK with its
collision check, alternatives, the SDF's two code paths), scene preparation with the arm rule,
an obstacle update, SA-Ours (the verified and the useful selection) and SA-C&P planning with
autograsp and quality, the truth IK and ranking. Run it once after installing
(``reachgrasp warmup``); later processes then load the kernels instead of compiling them.
"""

from __future__ import annotations

import tempfile
import warnings
from pathlib import Path

import numpy as np

__all__ = ["warm_up"]


def warm_up() -> None:
    """See the module docstring; writes nothing outside a temporary directory and numba's
    kernel cache."""
    from reachgrasp.grasping.planner import GraspPlanner, PlannerConfig
    from reachgrasp.reachability import sdf
    from reachgrasp.reachability.build import build_map
    from reachgrasp.reachability.grid import GridSpec
    from reachgrasp.reachability.storage import save
    from reachgrasp.robots.registry import load_robot
    from reachgrasp.transforms import pose_from_xyz_rpy
    from reachgrasp.workspace.planning import plan_scene
    from reachgrasp.workspace.prepare import prepare
    from reachgrasp.workspace.ranking import rank_grasps
    from reachgrasp.workspace.scene import scene_from_dict

    warnings.simplefilter("ignore")
    robot = load_robot("fetch")
    spec = GridSpec(0.4, 1.0, 0.2, -0.3, 0.3, 0.2, 0.6, 1.0, 0.2, -np.pi, np.pi, np.pi,
                    -np.pi, np.pi, np.pi / 2, -np.pi, np.pi, np.pi / 2, link=robot.model.tip)
    sdf._warm_up(True)
    sdf._warm_up(False)
    rmap = build_map(robot, spec, progress=False)
    with tempfile.TemporaryDirectory() as d:
        path = Path(d) / "warmup.reach"
        save(rmap, path)
        scene = scene_from_dict({
            "robot": "fetch", "reachability": str(path),
            "object": {"spec": "cylinder:0.0375:0.25", "xyz": [0.7, 0.0, 0.75]},
            "table": {"type": "box", "size": [0.5, 0.8, 0.75], "xyz": [0.9, 0.0, 0.375]},
            "obstacles": [{"type": "box", "name": "b", "size": [0.06, 0.06, 0.2],
                           "xyz": [0.75, 0.25, 0.85]},
                          {"type": "cylinder", "name": "c", "radius": 0.03, "length": 0.2,
                           "xyz": [0.6, -0.2, 0.85]}]}, name="warmup")
        ps = prepare(scene)
        ps.move_obstacle("b", pose_from_xyz_rpy(np.array([0.75, 0.3, 0.85]), np.array([0, 0, 0.3])))
        res = plan_scene(ps, steps=300, select="verified")
        plan_scene(ps, steps=300)  # the useful selection: retries, the finger-obstruction check
        rank_grasps(ps, [{"pose_object": g.pose_object} for g in res.grasps], verify=True)
        plan_scene(ps, energy="contact_potential", steps=300, select="energy")
        GraspPlanner("barrett", "box:0.06:0.06:0.2", config=PlannerConfig(steps=300)).plan()
