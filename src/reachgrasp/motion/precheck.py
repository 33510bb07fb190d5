"""The approach check as an acceptance test of the scene planner's grasps.

:class:`ApproachCheck` asks, for each grasp the truth IK reaches, what a plan attempt asks
before its transit stage (:func:`~reachgrasp.motion.planning.approach_clear`): a
collision-free arm configuration at the pre-grasp and a clear straight approach from it, in
the motion planner's own collision model. Given to
:func:`~reachgrasp.workspace.planning.plan_scene` as ``accept``, it makes the ``useful``
selection keep only grasps whose first plan attempt gets as far as the transit planning::

    ms = motion_scene(ps)
    res = plan_scene(ps, accept=ApproachCheck(ms))
    plan_attempts(ps, res, scene=ms).attempts      # mostly 1

Frames: robot base frame; configurations in ``model.joint_names`` order.
"""

from __future__ import annotations

import time
from collections.abc import Sequence

import numpy as np

from reachgrasp.grasp_file import GraspRecord
from reachgrasp.motion.context import MotionScene
from reachgrasp.motion.planning import approach_clear

__all__ = ["ApproachCheck"]


class ApproachCheck:
    """``check(grasps, q) -> list[bool]``: planner grasps (their ``pose_world``, hand root
    in the base frame, and ``pregrasp_dofs``) with the arm configurations ``q (n, dof)``
    that reach them; True where the pre-grasp and the straight approach are clear.

    ``reasons`` keeps the one-line reason of each rejected grasp (by ``id``); ``seconds``
    the time spent; ``checked`` / ``rejected`` count the grasps asked about."""

    def __init__(self, ms: MotionScene) -> None:
        self.ms = ms
        self.reasons: dict[int, str] = {}
        self.seconds = 0.0
        self.checked = 0
        self.rejected = 0

    def __call__(self, grasps: Sequence, q: np.ndarray) -> list[bool]:
        t = time.perf_counter()
        q = np.asarray(q, dtype=float).reshape(len(grasps), -1)
        out = []
        for k, (g, qk) in enumerate(zip(grasps, q, strict=True)):
            dofs = getattr(g, "pregrasp_dofs", None)
            target = GraspRecord(self.checked + k, np.asarray(g.pose_world, dtype=float), qk,
                                 None if dofs is None else np.asarray(dofs, dtype=float))
            ok, why = approach_clear(self.ms, target)
            if not ok:
                self.reasons[id(g)] = why
                self.rejected += 1
            out.append(ok)
        self.checked += len(grasps)
        self.seconds += time.perf_counter() - t
        return out
