"""reachgrasp: workspace-aware online grasp planning.

The entry points a user needs, in one namespace::

    import reachgrasp as rg

    scene = rg.load_scene("fetch/crowded")              # robot base frame, metres
    rmap = rg.load_map("fetch", grid="test-coarse")     # or the scene's own map (default)
    res = rg.plan_scene(rg.prepare(scene, rmap), steps=2000, seed=0)
    res.grasps[0].pose_world                            # 4x4 hand pose, robot base frame

The names are loaded on first use (module ``__getattr__``), so ``import reachgrasp`` stays
cheap: it imports no trimesh, MuJoCo or OMPL (numba only, to configure its cache). Each
name is the object of its home module
(``rg.plan_scene is reachgrasp.workspace.planning.plan_scene``).
"""

from __future__ import annotations

from importlib import import_module
from typing import TYPE_CHECKING, Any

from reachgrasp._jit_cache import configure as _configure_jit_cache

__version__ = "0.1.0"

# public name -> home module; the TYPE_CHECKING block below names the same (tests/test_api.py)
_EXPORTS: dict[str, str] = {
    "load_robot": "reachgrasp.robots.registry",
    "Robot": "reachgrasp.robots.registry",
    "load_map": "reachgrasp.reachability.maps",
    "ReachabilityMap": "reachgrasp.reachability.storage",
    "load_hand": "reachgrasp.grasping.hands",
    "Hand": "reachgrasp.grasping.hands",
    "load_object": "reachgrasp.grasping.objects",
    "GraspObject": "reachgrasp.grasping.objects",
    "plan_grasps": "reachgrasp.grasping.planner",
    "PlannerConfig": "reachgrasp.grasping.planner",
    "PlanResult": "reachgrasp.grasping.results",
    "Grasp": "reachgrasp.grasping.results",
    "load_scene": "reachgrasp.workspace.scene",
    "Scene": "reachgrasp.workspace.scene",
    "prepare": "reachgrasp.workspace.prepare",
    "PreparedScene": "reachgrasp.workspace.prepare",
    "plan_scene": "reachgrasp.workspace.planning",
    "ScenePlanResult": "reachgrasp.workspace.results",
    "MotionConfig": "reachgrasp.motion.config",
    "Picker": "reachgrasp.picking.execution",
    "ExecutionConfig": "reachgrasp.picking.execution",
    "ExecutionResult": "reachgrasp.picking.execution",
    "ReachgraspError": "reachgrasp.errors",
}

__all__ = [
    "__version__", "load_robot", "Robot", "load_map", "ReachabilityMap", "load_hand", "Hand",
    "load_object", "GraspObject", "plan_grasps", "PlannerConfig", "PlanResult", "Grasp",
    "load_scene", "Scene", "prepare", "PreparedScene", "plan_scene", "ScenePlanResult",
    "MotionConfig", "Picker", "ExecutionConfig", "ExecutionResult", "ReachgraspError",
]

if TYPE_CHECKING:
    from reachgrasp.errors import ReachgraspError
    from reachgrasp.grasping.hands import Hand, load_hand
    from reachgrasp.grasping.objects import GraspObject, load_object
    from reachgrasp.grasping.planner import PlannerConfig, plan_grasps
    from reachgrasp.grasping.results import Grasp, PlanResult
    from reachgrasp.motion.config import MotionConfig
    from reachgrasp.picking.execution import ExecutionConfig, ExecutionResult, Picker
    from reachgrasp.reachability.maps import load_map
    from reachgrasp.reachability.storage import ReachabilityMap
    from reachgrasp.robots.registry import Robot, load_robot
    from reachgrasp.workspace.planning import plan_scene
    from reachgrasp.workspace.prepare import PreparedScene, prepare
    from reachgrasp.workspace.results import ScenePlanResult
    from reachgrasp.workspace.scene import Scene, load_scene


def __getattr__(name: str) -> Any:
    """Load a public name from its home module on first use (and keep it here)."""
    module = _EXPORTS.get(name)
    if module is None:
        raise AttributeError(f"module 'reachgrasp' has no attribute '{name}'")
    value = getattr(import_module(module), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(_EXPORTS))


_configure_jit_cache()
