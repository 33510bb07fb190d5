"""Typed results of planning in a scene, and their JSON form (grasps.json with a scene).

Frames: ``pose_robot`` and the object pose in the robot base frame; grasp poses as in
:class:`~reachgrasp.grasping.results.Grasp` (object and world frames); metres and radians.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from reachgrasp.grasping.results import Grasp, PlanResult, write_json_atomic
from reachgrasp.grasping.robust_quality import RobustConfig, RobustQuality
from reachgrasp.workspace.verify import GraspCheck

__all__ = ["ScenePlanResult"]


@dataclass
class ScenePlanResult:
    """The planner's result in a scene with the truth check of every returned grasp.

    ``checks[i]`` belongs to ``plan.grasps[i]``; ``verify_seconds`` is the time of the truth
    IK after planning (with the ``"useful"`` selection the IK of the candidates runs inside
    planning and counts in ``plan.seconds``), ``embed_seconds`` that of the scene embedding;
    ``selection`` is ``"useful"`` (useful grasps first, the IK inside the planner),
    ``"energy"`` (the planner's order, the paper's) or ``"verified"`` (IK-reachable first);
    ``embedded`` whether the field had the scene embedded, ``arm_rule`` whether the embedding
    used the arm rule; ``scene_file`` the scene file planned in (absolute; None for a
    bundled scene) and ``robot_model`` the robot model's hash, both written when set;
    ``robust[i]`` the robust quality of ``plan.grasps[i]`` (None when not
    computed), ``robust_seconds`` its time, ``robust_config`` its settings, and
    ``planner_rank[i]`` the 0-based position of ``plan.grasps[i]`` in the planner's own
    order (the useful selection reorders its useful grasps by robust quality).
    """

    plan: PlanResult
    checks: list[GraspCheck]
    scene: str
    robot: str
    reachability_link: str
    joint_names: list[str]
    object_pose_robot: np.ndarray
    selection: str
    embedded: bool
    arm_rule: bool
    verify_seconds: float
    embed_seconds: float
    scene_file: str | None = None
    robot_model: str | None = None
    robust: list[RobustQuality] | None = None
    robust_seconds: float = 0.0
    robust_config: RobustConfig | None = None
    planner_rank: list[int] = field(default_factory=list)

    @property
    def grasps(self) -> list[Grasp]:
        return self.plan.grasps

    @property
    def reachable_fraction(self) -> float:
        """Fraction of the returned grasps reachable by IK in the full scene."""
        return float(np.mean([c.ik_reachable for c in self.checks])) if self.checks else 0.0

    @property
    def useful_fraction(self) -> float:
        """Fraction of the returned grasps both reachable by IK and in force closure."""
        return float(np.mean(self.useful)) if self.checks else 0.0

    @property
    def useful(self) -> list[bool]:
        """Per returned grasp: reachable by IK in the full scene and in 6-D force closure."""
        return [bool(c.ik_reachable and g.force_closure)
                for g, c in zip(self.grasps, self.checks, strict=True)]

    @property
    def first_useful_rank(self) -> int | None:
        """Position (1-based) of the first useful grasp in the returned order; None if none."""
        u = self.useful
        return u.index(True) + 1 if any(u) else None

    def to_dict(self, traces: bool = False) -> dict:
        """grasps.json: the planner's fields plus, per grasp, ``pose_robot``, ``sdf``,
        ``ik_reachable``, ``q``, ``joint_names``, ``robust_quality`` (null when not computed)
        and ``planner_rank``, and the scene's run fields."""
        d = self.plan.to_dict(traces)
        for i, (g, c) in enumerate(zip(d["grasps"], self.checks, strict=True)):
            g.update(c.to_dict())
            g["joint_names"] = list(self.joint_names)
            g["robust_quality"] = self.robust[i].to_dict() if self.robust else None
            g["planner_rank"] = (int(self.planner_rank[i]) if i < len(self.planner_rank)
                                 else i)
        d.update(scene=self.scene, robot=self.robot, reachability_link=self.reachability_link,
                 object_pose_robot=np.asarray(self.object_pose_robot).tolist(),
                 selection=self.selection, embedded=self.embedded, arm_rule=self.arm_rule,
                 joint_names=list(self.joint_names),
                 reachable_fraction=self.reachable_fraction,
                 useful_fraction=self.useful_fraction,
                 first_useful_rank=self.first_useful_rank,
                 verify_seconds=float(self.verify_seconds),
                 embed_seconds=float(self.embed_seconds),
                 robust_seconds=float(self.robust_seconds),
                 robust_config=(self.robust_config.to_dict() if self.robust_config is not None
                                else None))
        if self.scene_file is not None:
            d["scene_file"] = self.scene_file
        if self.robot_model is not None:
            d["robot_model"] = self.robot_model
        return d

    def write_json(self, path: str | Path, traces: bool = False) -> Path:
        return write_json_atomic(path, self.to_dict(traces))
