"""Physics (MuJoCo): models built from our hands, objects and robots, and lift tests.

Level (a), :class:`HandLiftTest`: the hand alone at the grasp pose closes and lifts the object
(the paper's test). Level (b), :class:`ArmExecution`: the robot follows a joint-space path,
closes the hand and lifts. Parameters: :func:`load_params` (``params.yaml``); contact models:
:class:`ContactModel` / :func:`contact_models`.
"""

from reachgrasp.physics.params import ContactModel, PhysicsParams, contact_models, load_params
from reachgrasp.physics.results import LiftResult, PhaseInfo

__all__ = ["ContactModel", "PhysicsParams", "contact_models", "load_params", "LiftResult",
           "PhaseInfo", "HandLiftTest", "lift_grasps", "ArmExecution"]


def __getattr__(name):  # heavy imports (mujoco, trimesh) on first use
    if name in ("HandLiftTest", "lift_grasps"):
        from reachgrasp.physics import lift

        return getattr(lift, name)
    if name == "ArmExecution":
        from reachgrasp.physics.execute import ArmExecution

        return ArmExecution
    raise AttributeError(name)
