"""RRT-Connect (OMPL) in the arm's joint space, validity from our own checkers.

The space is a real vector space with the model's joint limits as bounds (continuous joints
have the model's [-pi, pi]: the range the IK returns, so every goal lies inside it). OMPL's
own console output goes to a temporary file and from there into this module's logger
(``reachgrasp.motion.rrt``, level DEBUG), never to the terminal. States
are checked by a :class:`~reachgrasp.motion.validity.Checker` through a Python callback,
segments by a custom OMPL motion validator that hands the whole segment to one compiled
call (states at most ``check_step`` apart, the same spacing OMPL's resolution would give).
The goal is a set of configurations (``ob.GoalStates``). OMPL's random generator is seeded
before every query, so a query with the same seed gives the same path whenever it finishes
within its time limit.
"""

from __future__ import annotations

import logging
import time
from dataclasses import dataclass

import numpy as np

from reachgrasp.motion.validity import Checker

__all__ = ["RRTResult", "connect", "straight"]

log = logging.getLogger(__name__)

_ompl = None
_output: list = []  # [OMPL's output handler, its file, bytes already logged]


def _capture(ou) -> None:
    """Send OMPL's console output to a temporary file (removed at exit), read by _drain."""
    import atexit
    import os
    import tempfile

    fd, path = tempfile.mkstemp(prefix="reachgrasp-ompl-", suffix=".log")
    os.close(fd)
    handler = ou.OutputHandlerFile(path)
    ou.useOutputHandler(handler)
    _output[:] = [handler, path, 0]

    def _remove() -> None:
        try:
            os.unlink(path)
        except OSError:
            pass

    atexit.register(_remove)


def _drain() -> None:
    """OMPL's output since the last call, into this module's log (DEBUG)."""
    if not _output:
        return
    try:
        with open(_output[1], "rb") as fh:
            fh.seek(_output[2])
            text = fh.read()
    except OSError:
        return
    _output[2] += len(text)
    for line in text.decode(errors="replace").splitlines():
        if line.strip():
            log.debug("OMPL: %s", line.strip())


def _lib():
    """OMPL's modules and our segment validator class, made on first use; OMPL's log is
    quietened to warnings."""
    global _ompl
    if _ompl is None:
        from reachgrasp.optional import require

        ob = require("ompl.base", "motion planning (OMPL)")
        og = require("ompl.geometric", "motion planning (OMPL)")
        ou = require("ompl.util", "motion planning (OMPL)")

        class SegmentValidator(ob.MotionValidator):
            """OMPL motion validator calling ``fn(s1, s2) -> bool`` for a whole segment."""

            def __init__(self, si, fn) -> None:
                super().__init__(si)
                self.fn = fn

            def checkMotion(self, s1, s2) -> bool:
                return self.fn(s1, s2)

        ou.setLogLevel(ou.LogLevel.LOG_WARN)
        _capture(ou)
        _ompl = (ob, og, ou, SegmentValidator)
    return _ompl


def _seed(ou, seed: int) -> None:
    # OMPL reports re-seeding after its first random draw as an error, yet re-seeds all the
    # same (each query builds new samplers and planners from the seeded generator)
    level = ou.getLogLevel()
    ou.setLogLevel(ou.LogLevel.LOG_NONE)
    ou.RNG.setSeed(int(seed) % 2_147_483_646 + 1)  # OMPL refuses 0
    ou.setLogLevel(level)


@dataclass
class RRTResult:
    """``path (M, dof)`` from the start to ``goals[goal_index]`` (None when not found)."""

    path: np.ndarray | None
    goal_index: int
    solve_seconds: float
    simplify_seconds: float


def connect(checker: Checker, lower: np.ndarray, upper: np.ndarray, start: np.ndarray,
            goals: np.ndarray, step: float, time_limit: float, seed: int,
            simplify: bool = True, planner_range: float = 0.0) -> RRTResult:
    """Plan from ``start (dof,)`` to any of ``goals (K, dof)`` within ``time_limit`` seconds.

    ``step``: largest joint-space distance (rad) between checked states of a segment. The
    simplification (vertex reduction, partial shortcuts, collapsing close vertices; a fixed
    number of steps) is not part of the time limit.
    """
    ob, og, ou, SegmentValidator = _lib()
    d = int(len(start))
    space = ob.RealVectorStateSpace(d)
    b = ob.RealVectorBounds(d)
    for i in range(d):
        b.setLow(i, float(lower[i]))
        b.setHigh(i, float(upper[i]))
    space.setBounds(b)
    _seed(ou, seed)
    ss = og.SimpleSetup(space)
    si = ss.getSpaceInformation()

    def is_valid(state) -> bool:
        return checker.valid_one(np.array(state[0:d]))

    def segment_valid(s1, s2) -> bool:
        return checker.segment_valid(np.array(s1[0:d]), np.array(s2[0:d]), step)

    ss.setStateValidityChecker(is_valid)
    si.setStateValidityCheckingResolution(min(1.0, step / space.getMaximumExtent()))
    validator = SegmentValidator(si, segment_valid)
    si.setMotionValidator(validator)
    planner = og.RRTConnect(si)
    if planner_range > 0:
        planner.setRange(float(planner_range))
    ss.setPlanner(planner)
    s = si.allocState()
    s[0:d] = [float(x) for x in start]
    ss.setStartState(s)
    goal = ob.GoalStates(si)
    for g in goals:
        gs = si.allocState()
        gs[0:d] = [float(x) for x in g]
        goal.addState(gs)
    ss.setGoal(goal)
    ss.setup()
    t = time.perf_counter()
    try:
        ss.solve(max(1e-3, float(time_limit)))
    finally:
        _drain()
    solve_s = time.perf_counter() - t
    if not ss.haveExactSolutionPath():
        return RRTResult(None, -1, solve_s, 0.0)
    path = ss.getSolutionPath()
    t = time.perf_counter()
    if simplify:
        ps = og.PathSimplifier(si)
        ps.reduceVertices(path)
        ps.partialShortcutPath(path, 30, 10)
        ps.collapseCloseVertices(path)
    simp_s = time.perf_counter() - t
    P = np.array([path.getState(i)[0:d] for i in range(path.getStateCount())], dtype=float)
    k = int(np.argmin(np.linalg.norm(np.asarray(goals) - P[-1], axis=1)))
    P[-1] = goals[k]  # the goal state itself, not its float copy through OMPL
    P[0] = start
    return RRTResult(P, k, solve_s, simp_s)


def straight(checker: Checker, start: np.ndarray, goals: np.ndarray, step: float) -> int:
    """Index of the nearest goal joined to ``start`` by a valid straight segment, or -1.

    Tried before RRT-Connect: where it succeeds it is the path the simplifier would reduce an
    RRT-Connect path to."""
    order = np.argsort(np.linalg.norm(np.asarray(goals) - start, axis=1), kind="stable")
    for k in order:
        if checker.segment_valid(start, goals[k], step):
            return int(k)
    return -1
