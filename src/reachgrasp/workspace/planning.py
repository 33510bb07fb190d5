"""Reachability-aware grasp planning in a scene, with the truth check of every grasp.

:func:`plan_scene` runs the grasp planner on a :class:`~reachgrasp.workspace.prepare.
PreparedScene` (its hand and object; the robot's fixtures, the scene's table and obstacles
posed in the object frame as the hand's obstacles), with the
reachability energy bound to the scene's field, then checks every returned grasp by
collision-aware IK in the full scene (:mod:`reachgrasp.workspace.verify`).
"""

from __future__ import annotations

import dataclasses
import time

import numpy as np

from reachgrasp.errors import InputError
from reachgrasp.grasping.energies import Energy, get_energy
from reachgrasp.grasping.planner import GraspPlanner, PlannerConfig
from reachgrasp.robots.ik import IKResult
from reachgrasp.transforms import invert
from reachgrasp.workspace.energy import SceneBinding
from reachgrasp.workspace.prepare import PreparedScene
from reachgrasp.workspace.results import ScenePlanResult
from reachgrasp.workspace.verify import check_grasps, verify

__all__ = ["plan_scene", "SELECTIONS"]

SELECTIONS = ("energy", "verified")


def plan_scene(ps: PreparedScene, energy: str | Energy = "reachability", embed: bool = True,
               config: PlannerConfig | None = None, select: str = "energy",
               energy_options: dict | None = None, steps: int | None = None,
               seed: int | None = None) -> ScenePlanResult:
    """Plan grasps in the scene and attach the truth check to each grasp.

    ``config`` gives every planner setting; ``steps`` and ``seed``, when given, override its
    fields (default: 10,000 steps, seed 0). ``energy`` is a registered name or alias
    (``reachability``/SA-Ours by default, ``contact_potential``/SA-C&P) or an instance; the
    reachability energy is bound to the scene's field (embedded unless ``embed`` is False).

    ``select="energy"`` returns the planner's grasps (for the reachability energy those inside
    the map's reachable region first, then force closure, then energy), the paper's method.
    ``select="verified"`` asks the planner for twice as many grasps, runs the truth IK on all
    of them and returns the IK-reachable ones first (then force closure, then energy): the
    same annealing, with the IK check moved before the selection.
    """
    if select not in SELECTIONS:
        raise InputError(f"unknown selection '{select}' ({' or '.join(SELECTIONS)})")
    en = get_energy(energy, **(energy_options or {})) if isinstance(energy, str) else energy
    field = ps.field(embed)
    Tinv = invert(ps.scene.object_pose)
    # the hand must miss the robot's own fixtures (a cell's table and walls, a floor) as well
    # as the scene's table and obstacles; all posed in the object frame for the planner
    shapes = list(ps.robot.fixtures) + ps.scene.world_shapes()
    obstacles = [dataclasses.replace(s, pose=Tinv @ s.pose) for s in shapes]
    cfg = config or PlannerConfig()
    if steps is not None:
        cfg = dataclasses.replace(cfg, steps=int(steps))
    if seed is not None:
        cfg = dataclasses.replace(cfg, seed=int(seed))
    want = cfg.best_size
    if select == "verified":
        cfg = dataclasses.replace(cfg, best_size=2 * want,
                                  candidates=max(cfg.candidates, 2 * want))
    planner = GraspPlanner(ps.loaded_hand(), ps.obj, en, obstacles=obstacles,
                           object_pose_world=ps.scene.object_pose, config=cfg,
                           scene=SceneBinding(field, ps.hand_to_link))
    res = planner.plan()
    t = time.perf_counter()
    link = np.array([g.pose_world @ ps.hand_to_link for g in res.grasps]).reshape(-1, 4, 4)
    ik = verify(ps, link, seed=cfg.seed)
    if select == "verified":
        order = sorted(range(len(res.grasps)), key=lambda i: (
            not ik.success[i], not res.grasps[i].force_closure, res.grasps[i].energy))[:want]
        res.grasps = [res.grasps[i] for i in order]
        link = link[order]
        ik = IKResult(ik.success[order], ik.q[order], ik.position_error[order],
                      ik.rotation_error[order], ik.attempts[order])
    checks = check_grasps(link, ik, field)
    verify_s = time.perf_counter() - t
    model = ps.robot.model
    return ScenePlanResult(
        plan=res, checks=checks, scene=ps.scene.name, robot=ps.robot.name,
        reachability_link=model.tip, joint_names=list(model.joint_names),
        object_pose_robot=ps.scene.object_pose.copy(), selection=select, embedded=bool(embed),
        arm_rule=bool(embed and ps.arm_rule), verify_seconds=verify_s,
        embed_seconds=ps.embed_seconds)
