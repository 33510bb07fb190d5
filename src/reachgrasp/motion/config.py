"""Settings of the motion planner (metres, radians, seconds)."""

from __future__ import annotations

from dataclasses import dataclass

from reachgrasp.errors import InputError

__all__ = ["MotionConfig"]


@dataclass(frozen=True)
class MotionConfig:
    """Motion planning settings.

    ``check_step`` is the largest joint-space distance (Euclidean over the joint vector, rad;
    a prismatic joint's metres count as radians) between two checked states of a segment.
    """

    pregrasp_distance: float = 0.10  # m the grasp is pulled back along the approach direction
    time_limit: float = 1.0  # s per attempt: goal IK, approach, RRT-Connect, simplification
    seed: int = 0
    check_step: float = 0.02  # rad between checked states
    approach_step: float = 0.005  # m between approach waypoints
    max_joint_step: float = 0.15  # rad: a larger jump between approach waypoints breaks it
    goal_samples: int = 8  # IK starts for the pre-grasp pose (after the hints)
    goal_collision_restarts: int = 32  # IK starts allowed once a pre-grasp solve hit something
    max_goals: int = 6  # distinct pre-grasp configurations kept as goal states
    goal_separation: float = 0.2  # rad: closer IK solutions count as one
    planner_range: float = 0.0  # RRT-Connect step (rad); 0 = OMPL's default
    simplify: bool = True
    # hand openings tried for the transit and approach, as fractions of the way from the
    # grasp's pre-grasp DOF values (0) to fully open (1); the first with a clear approach
    # wins. The pre-grasp posture first: the hand then closes from where the grasp planner
    # left it, and opening at the grasp (whose finger sweep nothing checks) is not needed
    approach_openings: tuple[float, ...] = (0.0, 0.5, 1.0)
    object_clearance: float = 0.01  # m the hand keeps from the target before the approach
    # m the hand description's points keep from the table, obstacles and fixtures at the
    # opening it moves with (the robot's own hand links are checked at theirs, with the
    # collision margin); a few millimetres more than half of ``hand_spacing``, so that no
    # edge slips between two points
    obstacle_clearance: float = 0.005
    end_penetration: float = 0.005  # m the hand may reach into the target at the grasp
    hand_spacing: float = 0.004  # m between sample points on the hand's link shapes

    def __post_init__(self) -> None:
        positive = ("pregrasp_distance", "time_limit", "check_step", "approach_step",
                    "max_joint_step", "goal_separation", "hand_spacing")
        for name in positive:
            v = getattr(self, name)
            if not (v > 0 and v < float("inf")):
                raise InputError(f"motion setting {name} must be positive and finite, got {v}")
        if not self.approach_openings or not all(0 <= t <= 1 for t in self.approach_openings):
            raise InputError("motion setting approach_openings needs fractions in [0, 1]")
        if self.goal_samples < 1 or self.max_goals < 1:
            raise InputError("motion settings goal_samples and max_goals must be at least 1")
        for name in ("planner_range", "end_penetration", "object_clearance",
                     "obstacle_clearance"):
            if not getattr(self, name) >= 0:
                raise InputError(f"motion setting {name} must be >= 0")
