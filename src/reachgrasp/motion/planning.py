"""Motion planning for one grasp, and plan attempts over a ranked grasp list.

One attempt, within ``config.time_limit`` seconds:

0. the hand openings to try (``approach_openings``: the grasp's own pre-grasp DOF values
   first, then half open, then fully open) are screened by the hand alone: its pose at the
   pre-grasp, along the approach line and at the grasp does not depend on the arm, so an
   opening whose hand collides there is dropped before any IK;
1. the pre-grasp pose and distinct collision-free IK solutions of it, first seeded by the
   hints only (the grasp's own configuration, the start configuration), then, if none of
   those has a clear approach, by ``goal_samples`` random starts as well;
2. the straight approach from each of them to the grasp (:mod:`reachgrasp.motion.approach`),
   opening by opening; those with a clear approach become the goal states;
3. a straight joint-space segment from the start to the nearest goal state, and where every
   such segment is blocked, RRT-Connect to the goal states, then path simplification.

The path is the transit path followed by the approach path, with the hand held at the
opening that gave it (``MotionPlan.hand_dofs``). Every failure is a failed attempt with an
:class:`~reachgrasp.motion.results.Outcome` and a one-line reason, never an exception; bad
input raises :class:`~reachgrasp.errors.ReachgraspError` before planning.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from reachgrasp.motion.approach import approach_paths, line_targets
from reachgrasp.motion.config import MotionConfig
from reachgrasp.motion.context import Checkers, MotionScene, motion_scene, start_contact
from reachgrasp.motion.goals import joint_distance, pregrasp_goals, pregrasp_pose
from reachgrasp.motion.inputs import GraspRecord, grasp_targets
from reachgrasp.motion.results import MotionPlan, Outcome, PlanAttempts, path_length
from reachgrasp.motion.rrt import connect, straight
from reachgrasp.transforms import invert

__all__ = ["plan_grasp", "plan_attempts", "approach_clear"]


def _seed(cfg: MotionConfig, index: int) -> int:
    return (int(cfg.seed) * 1_000_003 + int(index)) & 0x7FFFFFFF


@dataclass
class _Goals:
    """Pre-grasp configurations found, and the approach paths of the clear ones."""

    found: list[np.ndarray] = field(default_factory=list)
    clear: list[np.ndarray] = field(default_factory=list)  # pre-grasp configurations
    tails: list[np.ndarray] = field(default_factory=list)  # their approach paths
    checkers: Checkers | None = None  # of the hand opening that gave them
    hand_dofs: np.ndarray | None = None  # that opening (None: the robot's own hand links)
    reason: str = ""
    hand_blocked: Outcome | None = None  # every opening's hand collides along the line
    ik_seconds: float = 0.0
    approach_seconds: float = 0.0


def _sweep(ch: Checkers, F: np.ndarray, step: float) -> tuple[Outcome | None, str]:
    """The hand alone (no arm) along the approach: last-frame poses ``F (n + 1, 4, 4)`` from
    the pre-grasp to the grasp. Returns (None, "") when clear."""
    if not ch.free.hand_pose_valid(F[:1])[0]:
        return Outcome.NO_PREGRASP_IK, "the hand collides at the pre-grasp pose"
    ok = ch.approach.hand_pose_valid(F[1:-1])
    if not ok.all():
        k = int(np.argmin(ok)) + 1
        return Outcome.APPROACH_BLOCKED, f"the hand collides {k * step:.3f} m along the approach"
    if not ch.arrive.hand_pose_valid(F[-1:])[0]:
        return Outcome.APPROACH_BLOCKED, "the hand collides at the grasp pose"
    return None, ""


class _Postures:
    """(hand DOF values or None, their checkers) per approach opening whose hand alone sweeps
    the approach line clear; each built when first needed and kept for the second IK stage."""

    def __init__(self, ms: MotionScene, target: GraspRecord, F: np.ndarray) -> None:
        self._made: list = []
        self._todo = iter([None] if target.pregrasp_dofs is None else
                          [ms.opened(target.pregrasp_dofs, t) for t in ms.config.approach_openings])
        self._ms, self._F = ms, F
        self._tried: list[np.ndarray] = []
        self.blocked: list[tuple[Outcome, str]] = []

    def __iter__(self):
        yield from self._made
        for d in self._todo:
            if d is not None and any(np.allclose(d, e) for e in self._tried):
                continue
            self._tried.append(d)
            ch = self._ms.checkers(d)
            outcome, why = _sweep(ch, self._F, self._ms.config.approach_step)
            if outcome is not None:
                self.blocked.append((outcome, why))
                continue
            self._made.append((d, ch))
            yield self._made[-1]


def _goals(ms: MotionScene, target: GraspRecord, seed: int) -> _Goals:
    cfg = ms.config
    model = ms.model
    pre = pregrasp_pose(target.need("pose_world"), ms.approach_dir, cfg.pregrasp_distance)
    pre_link = pre @ ms.hand_to_link
    grasp_link = target.need("pose_world") @ ms.hand_to_link
    line = np.concatenate([pre_link[None], line_targets(pre_link, grasp_link,
                                                        cfg.approach_step)])
    postures = _Postures(ms, target, line @ invert(model.tip_offset))
    out = _Goals()
    t = time.perf_counter()
    if next(iter(postures), None) is None:  # no opening sweeps clear: no IK can help
        out.approach_seconds = time.perf_counter() - t
        out.hand_blocked = max((o for o, _ in postures.blocked),
                               key=lambda o: o is Outcome.APPROACH_BLOCKED)
        out.reason = next(w for o, w in postures.blocked if o is out.hand_blocked)
        return out
    out.approach_seconds = time.perf_counter() - t
    # stage 1: IK seeded by the hints alone; stage 2: the hints and random starts
    hints = [h for h in (target.q, ms.start) if h is not None]
    stages = [(hints, len(hints)), (hints, len(hints) + cfg.goal_samples)]
    for hints, samples in stages:
        t = time.perf_counter()
        found = pregrasp_goals(ms.goal_ik, model, pre_link, hints, samples, cfg.max_goals,
                               cfg.goal_separation, seed)
        Q = [q for q in found if all(joint_distance(q, f, model.continuous) >= cfg.goal_separation
                                     for f in out.found)]
        out.ik_seconds += time.perf_counter() - t
        if not Q:
            continue
        out.found += Q
        t = time.perf_counter()
        for dofs, ch in postures:
            free = [q for q, ok in zip(Q, ch.free.valid(np.array(Q)), strict=True) if ok]
            if not free:
                out.reason = out.reason or "the arm collides at the pre-grasp"
                continue
            appr = approach_paths(ms, ch, grasp_link, pre_link, np.array(free))
            for q, p, r in zip(free, appr.paths, appr.reasons, strict=True):
                if p is not None:
                    out.clear.append(q)
                    out.tails.append(p)
                elif not out.reason:
                    out.reason = r
            if out.clear:
                out.checkers, out.hand_dofs = ch, dofs
                break
        out.approach_seconds += time.perf_counter() - t
        if out.clear:
            break
    return out


def approach_clear(ms: MotionScene, target: GraspRecord) -> tuple[bool, str]:
    """Stages 0-2 of an attempt alone (no transit planning): whether some collision-free
    pre-grasp configuration has a clear straight approach to ``target``, with the attempt's
    own seed, and the reason when none has. (True, "") when the attempt would go on to the
    transit stage."""
    g = _goals(ms, target, _seed(ms.config, target.index))
    if g.clear:
        return True, ""
    if g.hand_blocked is not None:
        return False, g.reason
    if not g.found:
        return False, "no collision-free arm configuration reaches the pre-grasp"
    return False, g.reason or "no clear straight approach"


def plan_grasp(ms: MotionScene, target: GraspRecord) -> MotionPlan:
    """Plan from ``ms.start`` to ``target`` (see module docstring)."""
    cfg = ms.config
    model = ms.model
    t0 = time.perf_counter()
    deadline = t0 + cfg.time_limit
    seed = _seed(cfg, target.index)
    g = _goals(ms, target, seed)
    info: dict[str, Any] = {"goal_seconds": g.ik_seconds,
                            "approach_seconds": g.approach_seconds, "goals": len(g.found),
                            "clear_goals": len(g.clear)}

    def fail(outcome: Outcome, reason: str, **extra: Any) -> MotionPlan:
        return MotionPlan(target.index, False, outcome, reason, model.joint_names,
                          np.zeros((0, model.dof)), seconds=time.perf_counter() - t0,
                          **info, **extra)

    if g.hand_blocked is not None:
        return fail(g.hand_blocked, g.reason)
    if not g.found:
        return fail(Outcome.NO_PREGRASP_IK, "no collision-free arm configuration reaches the "
                    f"pre-grasp {cfg.pregrasp_distance:.3f} m back")
    if not g.clear:
        return fail(Outcome.APPROACH_BLOCKED, f"no clear straight approach from "
                    f"{len(g.found)} pre-grasp configurations (first: {g.reason})")
    if time.perf_counter() >= deadline:
        return fail(Outcome.TIMEOUT, "time limit reached before the transit planning")
    goals = np.array(g.clear)
    ch = g.checkers
    if ch is None:  # pragma: no cover - set whenever a clear goal was found
        return fail(Outcome.APPROACH_BLOCKED, "no checkers for the clear goals")
    if not ch.free.valid(ms.start):  # the hand at this opening: no path can leave the start
        what = start_contact(ms, g.hand_dofs)
        return fail(Outcome.START_IN_COLLISION, "start configuration in collision"
                    + (f": {what}" if what else " with the hand at this grasp's opening"))
    t = time.perf_counter()
    transit: np.ndarray | None
    k = straight(ch.free, ms.start, goals, cfg.check_step)
    if k >= 0:
        transit, simplify_s = np.array([ms.start, goals[k]]), 0.0
    else:
        rrt = connect(ch.free, model.lower, model.upper, ms.start, goals, cfg.check_step,
                      deadline - time.perf_counter(), seed, cfg.simplify, cfg.planner_range)
        transit, k, simplify_s = rrt.path, rrt.goal_index, rrt.simplify_seconds
    rrt_s = time.perf_counter() - t - simplify_s
    if transit is None:
        return fail(Outcome.TIMEOUT, f"RRT-Connect found no path to {len(goals)} pre-grasp "
                    f"configurations in {rrt_s:.3f} s", rrt_seconds=rrt_s)
    path = np.vstack([transit, g.tails[k][1:]])
    return MotionPlan(target.index, True, Outcome.PLANNED, "", model.joint_names, path,
                      approach_index=len(transit) - 1, length=path_length(path),
                      hand_dofs=g.hand_dofs,
                      seconds=time.perf_counter() - t0, rrt_seconds=rrt_s,
                      simplify_seconds=simplify_s, **info)


def plan_attempts(ps, grasps, config: MotionConfig | None = None,
                  start: np.ndarray | None = None, max_attempts: int | None = None,
                  scene: MotionScene | None = None) -> PlanAttempts:
    """Try ``grasps`` in order until one yields a full path (the paper's plan attempts).

    ``ps``: the :class:`~reachgrasp.workspace.prepare.PreparedScene` the grasps were
    planned in; ``grasps``: anything :func:`~reachgrasp.motion.inputs.grasp_targets` reads;
    ``start`` defaults to the robot's ready pose; ``scene`` reuses a built
    :class:`MotionScene` (then ``config`` and ``start`` are its own).
    """
    targets = grasp_targets(grasps, ps)
    ms = scene if scene is not None else motion_scene(ps, config, start)
    out = PlanAttempts()
    t0 = time.perf_counter()
    for tg in targets[:max_attempts]:
        plan = plan_grasp(ms, tg)
        out.tried.append(plan)
        if plan.success:
            break
    out.seconds = time.perf_counter() - t0
    return out
