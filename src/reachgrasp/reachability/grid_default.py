"""A default grid from a robot's reach, for robots whose description names no grid.

The position bounds are the box of reachability-link positions over random collision-free
configurations (robot base frame, metres), grown by one step on each side and rounded
outward to multiples of the step; the angle axes are periodic with ``angles`` cells per
turn (fetch-paper's 2, 8, 8 by default).
"""

from __future__ import annotations

import numpy as np

from reachgrasp.errors import ModelError
from reachgrasp.reachability.grid import TWO_PI, GridSpec
from reachgrasp.reachability.grid_file import grid_with, resolve_grid
from reachgrasp.robots.kinematics import forward_kinematics
from reachgrasp.robots.registry import Robot

__all__ = ["reach_grid", "robot_grid", "DEFAULT_STEP", "DEFAULT_ANGLES"]

DEFAULT_STEP = 0.1
DEFAULT_ANGLES = (2, 8, 8)


def reach_grid(robot: Robot, step: float = DEFAULT_STEP,
               angles: tuple[int, int, int] = DEFAULT_ANGLES, samples: int = 20000,
               seed: int = 0) -> GridSpec:
    """Unbound grid covering where ``robot``'s reachability link can be (see module doc).

    ``samples`` random configurations within the joint limits (seeded, so the grid is the
    same for a given robot); those in collision (self or fixtures) are dropped."""
    m = robot.model
    rng = np.random.default_rng(seed)
    Q = m.random_configurations(samples, rng)
    free = ~np.asarray(robot.collision.in_collision(Q), dtype=bool)
    if free.sum() < max(10, samples // 1000):
        from reachgrasp.robots.collision_matrix import blocking_text

        most = blocking_text(robot.collision, Q[:2000])
        raise ModelError(f"robot '{robot.name}': almost every random configuration is in "
                         f"collision{' (most often ' + most + ')' if most else ''}; cannot "
                         "derive a default grid: give 'grid' in the robot file, or 'reach "
                         "build --grid/--bounds'")
    p = forward_kinematics(m, Q[free])[:, :3, 3]
    lo = np.round(np.floor(p.min(axis=0) / step - 1e-9) * step - step, 9)
    hi = np.round(np.ceil(p.max(axis=0) / step + 1e-9) * step + step, 9)
    ang = [(-np.pi, np.pi, TWO_PI / int(n)) for n in angles]
    return GridSpec(float(lo[0]), float(hi[0]), step, float(lo[1]), float(hi[1]), step,
                    float(lo[2]), float(hi[2]), step,
                    *ang[0], *ang[1], *ang[2])


def robot_grid(robot: Robot, grid: str | dict | GridSpec | None = None, *,
               bounds: list[float] | None = None, step: float | None = None,
               angles: list[int] | None = None) -> GridSpec:
    """The unbound grid of a map of ``robot``: ``grid`` (preset name, grid file or mapping)
    if given, else the robot description's default grid, else :func:`reach_grid`; then the
    command-line overrides of :func:`~reachgrasp.reachability.grid_file.grid_with`."""
    if grid is None and robot.spec is not None and robot.spec.grid is not None:
        grid = robot.spec.grid
        base_dir = robot.spec.base_dir
    else:
        base_dir = None
    if grid is not None:
        spec = resolve_grid(grid, base_dir)
    elif bounds is not None:  # no need to sample the reach
        spec = grid_with(GridSpec(0.0, 1.0, DEFAULT_STEP, 0.0, 1.0, DEFAULT_STEP, 0.0, 1.0,
                                  DEFAULT_STEP), angles=list(DEFAULT_ANGLES))
    else:
        spec = reach_grid(robot, step=step or DEFAULT_STEP,
                          angles=tuple(angles) if angles else DEFAULT_ANGLES)  # type: ignore
    return grid_with(spec, bounds=bounds, step=step, angles=angles)
