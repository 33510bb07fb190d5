"""Motion planning from a start configuration to a grasp (OMPL RRT-Connect + approach).

Example::

    from reachgrasp.workspace.scene import load_scene
    from reachgrasp.workspace.planning import plan_scene
    from reachgrasp.workspace.prepare import prepare
    from reachgrasp.motion import plan_attempts

    ps = prepare(load_scene("fetch/crowded"))
    res = plan_attempts(ps, plan_scene(ps))
    res.attempts, res.first_valid, res.plan.path     # (M, dof), ready pose -> grasp
"""

from reachgrasp.motion.config import MotionConfig
from reachgrasp.motion.context import MotionScene, motion_scene
from reachgrasp.motion.inputs import GraspRecord, grasp_targets
from reachgrasp.motion.planning import plan_attempts, plan_grasp
from reachgrasp.motion.results import MotionPlan, Outcome, PlanAttempts, interpolate_path

__all__ = ["MotionConfig", "MotionScene", "motion_scene", "GraspRecord", "grasp_targets",
           "plan_attempts", "plan_grasp", "MotionPlan", "Outcome", "PlanAttempts",
           "interpolate_path"]
