"""The truth check of grasps: collision-aware IK in the full scene, never the map.

For each grasp the reachability link's pose in the robot base frame is solved by
:class:`~reachgrasp.robots.ik.IKSolver` with the scene's checker (arm against table,
obstacles and object; self-collision; the robot's fixtures), seeded from the stored joint
solution of the nearest map cell (the configuration the embedding kept, which misses the
table and obstacles, else the plain map's).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from reachgrasp.reachability.field import ReachabilityField
from reachgrasp.robots.ik import IKResult
from reachgrasp.transforms import pose_to_xyz_rpy
from reachgrasp.workspace.prepare import PreparedScene

__all__ = ["GraspCheck", "verify", "check_grasps"]


@dataclass(frozen=True)
class GraspCheck:
    """The truth check of one grasp: ``pose_robot`` (4x4 reachability-link pose, robot base
    frame, m), its SDF value ``sdf`` (plain field, grid-cell units), ``ik_reachable`` and the
    arm configuration ``q`` that reaches it (``joint_names`` order; None when unreachable)."""

    pose_robot: np.ndarray
    sdf: float
    ik_reachable: bool
    q: np.ndarray | None

    def to_dict(self) -> dict:
        return {"pose_robot": np.asarray(self.pose_robot).tolist(), "sdf": float(self.sdf),
                "ik_reachable": bool(self.ik_reachable),
                "q": None if self.q is None else [float(v) for v in self.q]}


def verify(ps: PreparedScene, link_poses: np.ndarray, seed: int = 0) -> IKResult:
    """Collision-aware IK in the full scene for reachability-link poses ``(N, 4, 4)``."""
    T = np.asarray(link_poses, float).reshape(-1, 4, 4)
    spec = ps.rmap.spec
    seeds = np.full((len(T), ps.robot.model.dof), np.nan)
    if len(T):
        idx = spec.nearest_index(pose_to_xyz_rpy(T))
        for i, k in enumerate(np.atleast_1d(idx)):
            q = ps.rmap_embedded.joint_solution(int(k))
            if q is None:
                q = ps.rmap.joint_solution(int(k))
            if q is not None:
                seeds[i] = q
    return ps.solver().solve(T, seeds=seeds, seed=seed)


def check_grasps(link_poses: np.ndarray, ik: IKResult, field: ReachabilityField
                 ) -> list[GraspCheck]:
    """:class:`GraspCheck` per pose from an IK result, with the SDF value read from
    ``field`` (the one the planner used)."""
    T = np.asarray(link_poses, float).reshape(-1, 4, 4)
    sdf = field.value(T) if len(T) else np.zeros(0)
    return [GraspCheck(T[i], float(sdf[i]), bool(ik.success[i]),
                       ik.q[i].copy() if ik.success[i] else None) for i in range(len(T))]
