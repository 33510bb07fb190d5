"""Pick runs of a study: plan grasps in a scene, try them in order, lift the first valid one.

A :class:`PickTask` is a :class:`~reachgrasp.evaluation.sweep.SweepTask` plus the motion
planner's time limit per attempt; a :class:`PickRunner` (a
:class:`~reachgrasp.evaluation.sweep.SweepRunner` with the same prepared-scene cache, so it
runs on the same pools through :func:`~reachgrasp.evaluation.sweep.run_sweep`) plans the
grasps, runs the plan attempts from the robot's ready pose
(:class:`~reachgrasp.picking.execution.Picker`) and lift-tests the first valid grasp at
both levels: the hand alone at the grasp pose (a) and the arm along the planned path (b),
with the parameter file's default contact model.
"""

from __future__ import annotations

import time
from collections import OrderedDict
from dataclasses import asdict, dataclass, field

import numpy as np

from reachgrasp.evaluation.sweep import SweepRunner, SweepTask
from reachgrasp.motion import MotionConfig
from reachgrasp.physics.inputs import grasp_spec
from reachgrasp.picking.execution import ExecutionConfig, Picker
from reachgrasp.workspace.planning import plan_scene

__all__ = ["PickTask", "PickRow", "PickRunner", "mean_or_nan"]


@dataclass(frozen=True)
class PickTask(SweepTask):
    """A planning run followed by plan attempts and lift tests. ``time_limit``: seconds per
    motion planning attempt; ``keep``: return the grasps.json and run.json mappings in the
    row (for pictures)."""

    time_limit: float = 1.0
    keep: bool = False


@dataclass
class PickRow:
    """Outcome of one :class:`PickTask`.

    ``planned``: some grasp got a full arm path; ``attempts``: grasps tried up to and with it
    (all of them when none planned); ``first_valid``: its 0-based rank; ``lift_hand`` /
    ``lift_arm``: lift success of that grasp at level (a) / (b) (None: no valid grasp);
    ``drop_hand_m`` / ``drop_arm_m``: the object's drop in the hand frame (m);
    ``reachable`` / ``useful``: fractions of the returned grasps (truth IK; and force
    closure); ``plan_seconds``: grasp planning; ``motion_seconds``: every attempt;
    ``attempt_seconds``: per attempt; ``outcomes``: per attempt;
    ``lift_wall_seconds``: wall time per lift (a, b; warm model); ``proofs`` /
    ``proofs_failed``: proof lifts run / failed before the first valid grasp (methods with
    ``prove``), ``proof_seconds`` their time.
    """

    robot: str
    scene: str
    method: str
    steps: int
    seed: int
    grasps: int
    reachable: float
    useful: float
    planned: bool
    attempts: int
    first_valid: int | None
    lift_hand: bool | None
    lift_arm: bool | None
    drop_hand_m: float | None
    drop_arm_m: float | None
    plan_seconds: float
    motion_seconds: float
    attempt_seconds: list[float]
    outcomes: list[str]
    lift_wall_seconds: list[float]
    total_seconds: float
    proofs: int = 0
    proofs_failed: int = 0
    proof_seconds: float = 0.0
    grasps_json: dict | None = field(default=None, repr=False)
    run_json: dict | None = field(default=None, repr=False)

    def to_dict(self) -> dict:
        d = asdict(self)
        d.pop("grasps_json")
        d.pop("run_json")
        return d


class PickRunner(SweepRunner):
    """``runner(task) -> PickRow``; keeps a :class:`Picker` per prepared scene, time limit
    and proof setting (its MuJoCo models are built on the first lift and reused). A method
    with ``prove`` proves each grasp by a hand-level lift before its plan attempt (the
    physics parameters' ``proof`` settings)."""

    def __init__(self, maps, keep: int = 8) -> None:
        super().__init__(maps, keep)
        self._pickers: OrderedDict[tuple[str, float, bool], Picker] = OrderedDict()

    def __getstate__(self):
        return {**super().__getstate__(), "_pickers": OrderedDict()}

    def picker(self, scene: str, time_limit: float, prove: bool = False) -> Picker:
        key = (scene, float(time_limit), bool(prove))
        p = self._pickers.pop(key, None)
        ps = self.prepared(scene)
        if p is None or p.ps is not ps:
            p = Picker(ps, ExecutionConfig(lift="hand",
                                           motion=MotionConfig(time_limit=time_limit),
                                           prove=bool(prove)))
        self._pickers[key] = p
        while len(self._pickers) > self.keep:
            self._pickers.popitem(last=False)
        return p

    def __call__(self, task: SweepTask) -> PickRow:  # type: ignore[override]
        t0 = time.perf_counter()
        limit = task.time_limit if isinstance(task, PickTask) else 1.0
        picker = self.picker(task.scene, limit, task.method.prove)
        ps, m = picker.ps, task.method
        res = plan_scene(ps, energy=m.energy, embed=m.embed, steps=task.steps, seed=task.seed,
                         select=m.select, config=m.config(task.config),
                         accept=self.acceptance(task, picker.motion))
        run = picker.run(res, lift="hand")
        v = run.valid
        arm = None
        walls = []
        if v is not None and v.lift is not None:
            walls.append(float(v.lift.wall_seconds))
            spec = grasp_spec(res.grasps[v.grasp_index], ps.loaded_hand())
            arm = picker.lift("arm", spec, v.plan)
            walls.append(float(arm.wall_seconds))
        keep = isinstance(task, PickTask) and task.keep
        return PickRow(
            robot=ps.scene.robot, scene=task.scene, method=m.label, steps=task.steps,
            seed=task.seed, grasps=len(res.grasps), reachable=float(res.reachable_fraction),
            useful=float(res.useful_fraction), planned=v is not None, attempts=run.attempts,
            first_valid=run.first_valid,
            lift_hand=None if v is None else v.lift_success,
            lift_arm=None if arm is None else bool(arm.success),
            drop_hand_m=None if v is None else v.object_drop_m,
            drop_arm_m=None if arm is None else float(arm.object_drop_m),
            plan_seconds=float(res.plan.seconds + res.robust_seconds),
            motion_seconds=float(run.plan_seconds),
            attempt_seconds=[float(t.plan.seconds) for t in run.tried],
            outcomes=[str(t.plan.outcome) for t in run.tried], lift_wall_seconds=walls,
            total_seconds=time.perf_counter() - t0, proofs=len(run.proofs),
            proofs_failed=sum(not p.success for p in run.proofs),
            proof_seconds=float(run.proof_seconds),
            grasps_json=res.to_dict() if keep else None,
            run_json=run.to_dict() if keep else None)


def mean_or_nan(values) -> float:
    """Mean of the values that are not None (nan when there are none)."""
    v = [float(x) for x in values if x is not None]
    return float(np.mean(v)) if v else float("nan")
