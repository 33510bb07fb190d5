"""From ranked grasps to a pick: plan attempts, then a lift test of the first valid grasp.

The paper's section V-B protocol for one scene: the grasps are tried in their given order by
the motion planner (:func:`reachgrasp.motion.plan_attempts`, from the robot's ready pose)
until one yields a full arm path; that first valid grasp is lift-tested in MuJoCo, either by
the hand alone at the grasp pose (``lift="hand"``, the paper's test, level (a)) or by the arm
following the planned path, closing and lifting (``lift="arm"``, level (b)); ``"none"``
stops after motion planning.

    picker = Picker(prepare(load_scene("fetch/crowded")))
    res = picker.run(read_grasp_file("grasps.json"))      # or a ScenePlanResult
    res.attempts, res.first_valid, res.lift_success
    res.write_json("run.json")

With ``ExecutionConfig(prove=True)`` each grasp must first hold in a hand-level lift under
the parameter file's proof contact model (``proof``: the soft finger at mu 0.5), the object
moving less than ``proof.max_drop_m`` (1 cm), before the motion planner tries it: a
grasp that fails the proof is passed over (listed in ``proofs``) and tried only after every
proven grasp, when none of those planned. Plan attempts count motion planning calls only.

At level (b) the hand approaches at the opening the motion planner checked the path with
(``MotionPlan.hand_dofs``), preshapes there to the grasp's pre-grasp DOFs and closes from
them, as at level (a). Bad input (grasps planned for another
scene, robot or hand; a grasps.json grasp without ``q``; a start configuration in collision)
raises a one-line :class:`~reachgrasp.errors.ReachgraspError` before anything is tried; an
attempt that runs out of time is a failed attempt. Frames: robot base frame; metres,
radians, seconds.
"""

from __future__ import annotations

import time
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path

from reachgrasp.errors import InputError
from reachgrasp.grasp_file import GraspFile, GraspRecord
from reachgrasp.grasping.results import write_json_atomic
from reachgrasp.motion import MotionConfig, MotionPlan, MotionScene, grasp_targets, motion_scene
from reachgrasp.motion.planning import plan_grasp
from reachgrasp.physics.inputs import grasp_spec
from reachgrasp.physics.params import ContactModel, PhysicsParams, load_params
from reachgrasp.physics.results import LiftResult
from reachgrasp.workspace.prepare import PreparedScene

__all__ = ["FORMAT", "FORMAT_VERSION", "LIFT_LEVELS", "ExecutionConfig",
           "TriedGrasp", "Proof", "ExecutionResult", "Picker", "execute_grasps"]

FORMAT = "reachgrasp-execution"
FORMAT_VERSION = 1
LIFT_LEVELS = ("hand", "arm", "none")


@dataclass(frozen=True)
class ExecutionConfig:
    """``lift``: ``hand`` (level a), ``arm`` (level b) or ``none``; ``contact``: the
    hand-object contact model (None: the parameter file's default); ``max_attempts``: grasps
    tried at most (None: all); ``motion``: the motion planner's settings (time limit per
    attempt, seed); ``prove``: each grasp must pass a hand-level proof lift before it is
    tried (the parameter file's ``proof`` settings; a :class:`ContactModel` instead of True
    overrides its contact model); ``max_proofs``: proof lifts at most (then the grasps are
    tried unproven)."""

    lift: str = "hand"
    contact: ContactModel | None = None
    max_attempts: int | None = None
    motion: MotionConfig = field(default_factory=MotionConfig)
    prove: bool | ContactModel = False
    max_proofs: int = 8

    def __post_init__(self) -> None:
        if self.lift not in LIFT_LEVELS:
            raise InputError(f"lift level must be one of {', '.join(LIFT_LEVELS)}, not "
                             f"'{self.lift}'")
        if self.max_attempts is not None and self.max_attempts < 1:
            raise InputError("max_attempts must be at least 1")
        if self.max_proofs < 0:
            raise InputError("max_proofs must be at least 0")


@dataclass
class TriedGrasp:
    """One grasp tried: its motion plan and, for the first valid one, its lift test.

    ``attempt`` is 1-based; ``grasp_index`` the grasp's 0-based position in the input;
    ``lift`` is None for grasps that were not lifted (no path, or lifting off).
    """

    attempt: int
    grasp_index: int
    plan: MotionPlan
    lift: LiftResult | None = None

    @property
    def planned(self) -> bool:
        return bool(self.plan.success)

    @property
    def lift_success(self) -> bool | None:
        return None if self.lift is None else bool(self.lift.success)

    @property
    def object_drop_m(self) -> float | None:
        return None if self.lift is None else float(self.lift.object_drop_m)

    def to_dict(self) -> dict:
        return {"attempt": self.attempt, **self.plan.to_dict(), "planned": self.planned,
                "lift_success": self.lift_success, "object_drop_m": self.object_drop_m,
                "lift": None if self.lift is None else self.lift.to_dict()}


@dataclass(frozen=True)
class Proof:
    """A grasp's proof lift: ``grasp_index`` (0-based input position), its result, and the
    largest object drop (m) that still proves the grasp."""

    grasp_index: int
    lift: LiftResult
    max_drop_m: float

    @property
    def success(self) -> bool:
        return bool(self.lift.success and self.lift.object_drop_m < self.max_drop_m)

    def to_dict(self) -> dict:
        return {"grasp_index": self.grasp_index, "success": self.success,
                "object_drop_m": float(self.lift.object_drop_m),
                "max_drop_m": float(self.max_drop_m),
                "contact_model": self.lift.contact_model, "friction": self.lift.friction,
                "wall_seconds": float(self.lift.wall_seconds)}


@dataclass
class ExecutionResult:
    """Grasps tried in order (``tried``) and the summary.

    ``attempts``: grasps tried, the valid one included; ``first_valid``: 0-based input index
    of the first grasp with a full path (None: none); ``lift_success``: whether that grasp
    lifted the object (False when no grasp planned; None when lifting was off);
    ``seconds``: wall time of the whole run, ``plan_seconds`` of the motion planning,
    ``lift_seconds`` of the lift test (model build included); ``proofs``: the proof lifts
    run (see the module docstring), ``proof_seconds`` their time.
    """

    scene: str
    robot: str
    hand: str
    lift_level: str
    contact_model: str
    friction: float
    grasps: int  # grasps given
    tried: list[TriedGrasp] = field(default_factory=list)
    seconds: float = 0.0
    plan_seconds: float = 0.0
    lift_seconds: float = 0.0
    time_limit: float = 0.0
    proofs: list[Proof] = field(default_factory=list)
    proof_seconds: float = 0.0

    @property
    def attempts(self) -> int:
        return len(self.tried)

    @property
    def valid(self) -> TriedGrasp | None:
        return next((t for t in self.tried if t.planned), None)

    @property
    def first_valid(self) -> int | None:
        v = self.valid
        return None if v is None else v.grasp_index

    @property
    def lift_success(self) -> bool | None:
        if self.lift_level == "none":
            return None
        v = self.valid
        return bool(v is not None and v.lift_success)

    @property
    def success(self) -> bool:
        """A grasp planned and (unless lifting was off) lifted the object."""
        return self.valid is not None and self.lift_success is not False

    def to_dict(self) -> dict:
        return {"format": FORMAT, "format_version": FORMAT_VERSION, "scene": self.scene,
                "robot": self.robot, "hand": self.hand, "lift_level": self.lift_level,
                "contact_model": self.contact_model, "friction": self.friction,
                "time_limit": self.time_limit, "grasps": self.grasps,
                "attempts": self.attempts, "first_valid": self.first_valid,
                "lift_success": self.lift_success, "success": self.success,
                "seconds": self.seconds, "plan_seconds": self.plan_seconds,
                "lift_seconds": self.lift_seconds, "proof_seconds": self.proof_seconds,
                "proofs": [p.to_dict() for p in self.proofs],
                "tried": [t.to_dict() for t in self.tried]}

    def write_json(self, path: str | Path) -> Path:
        """Write :meth:`to_dict` atomically (temporary file, then ``os.replace``)."""
        return write_json_atomic(path, self.to_dict())


def _require_q(grasps, targets: list[GraspRecord]) -> None:
    """A grasps.json grasp must carry ``q`` (null where the IK found none)."""
    if isinstance(grasps, (Mapping, GraspFile)):
        for t in targets:
            if t.source is not None and "q" not in t.source:
                raise InputError(f"grasp {t.index} has no 'q' (its arm configuration): plan "
                                 "the grasps in a scene (reachgrasp plan --scene) first")


class Picker:
    """Motion planning and lift tests in one prepared scene; models built once and reused.

    ``ps``: the :class:`~reachgrasp.workspace.prepare.PreparedScene` the grasps were planned
    in; ``scene``: a :class:`~reachgrasp.motion.MotionScene` of it to reuse (then
    ``config.motion`` is ignored). The motion scene is built (and the start configuration
    checked) here; the MuJoCo models on their first lift.

    Example::

        import reachgrasp as rg

        ps = rg.prepare(rg.load_scene("fetch/crowded"), rg.load_map("fetch", grid="test-coarse"))
        picker = rg.Picker(ps, rg.ExecutionConfig(lift="hand"))   # level (a): the hand alone
        res = picker.run(rg.plan_scene(ps, steps=2000, seed=0))   # or a grasps.json mapping
        res.attempts, res.first_valid, res.lift_success
        res.write_json("run.json")
    """

    def __init__(self, ps: PreparedScene, config: ExecutionConfig | None = None,
                 params: PhysicsParams | None = None, scene: MotionScene | None = None):
        self.ps = ps
        self.config = config or ExecutionConfig()
        self.params = params or load_params()
        self.contact = self.config.contact or self.params.default_contact()
        self.motion = scene if scene is not None else motion_scene(ps, self.config.motion)
        prove = self.config.prove
        self.proof_contact = (prove if isinstance(prove, ContactModel)
                              else self.params.proof_contact())
        self._tests: dict[tuple[str, ContactModel], object] = {}

    def lift_test(self, level: str, contact: ContactModel | None = None):
        """The level's MuJoCo test (``HandLiftTest`` or ``ArmExecution``) for ``contact``
        (default the run's contact model), built once."""
        contact = contact or self.contact
        key = (level, contact)
        if key not in self._tests:
            from reachgrasp.physics.execute import ArmExecution
            from reachgrasp.physics.lift import HandLiftTest

            ps = self.ps
            kind = HandLiftTest if level == "hand" else ArmExecution
            self._tests[key] = kind.from_scene(ps.scene, contact, self.params,
                                               robot=ps.robot, hand=ps.loaded_hand(),
                                               obj=ps.obj)
        return self._tests[key]

    def lift(self, level: str, spec: GraspRecord, plan: MotionPlan) -> LiftResult:
        """Lift test of one grasp with its motion plan at ``level`` (``hand`` or ``arm``)."""
        test = self.lift_test(level)
        if level == "hand":
            return test.run(spec)  # type: ignore[attr-defined]
        return test.run(plan.path, spec, plan.hand_dofs)  # type: ignore[attr-defined]

    def run(self, grasps, lift: str | None = None) -> ExecutionResult:
        """Try ``grasps`` in order (a ScenePlanResult, a read or parsed grasps.json, or a list
        of its grasps) and lift the first valid one at ``lift`` (default ``config.lift``)."""
        level = self.config.lift if lift is None else lift
        ExecutionConfig(lift=level)  # validates the level
        t0 = time.perf_counter()
        ps, hand = self.ps, self.ps.loaded_hand()
        targets = grasp_targets(grasps, ps)
        _require_q(grasps, targets)
        specs = [grasp_spec(t, hand) if level != "none" else None for t in targets]
        out = ExecutionResult(ps.scene.name, ps.robot.name, hand.name, level,
                              self.contact.name, float(self.contact.friction), len(targets),
                              time_limit=float(self.motion.config.time_limit))
        cfg = self.config
        deferred: list = []  # targets that failed their proof: tried after the proven ones
        for tg in targets:
            if self._out_of_attempts(out):
                break
            if cfg.prove is not False and len(out.proofs) < cfg.max_proofs:
                t = time.perf_counter()
                spec = specs[tg.index] or grasp_spec(tg, hand)
                test = self.lift_test("hand", self.proof_contact)
                proof = Proof(tg.index, test.run(spec),  # type: ignore[attr-defined]
                              self.params.proof.max_drop_m)
                out.proof_seconds += time.perf_counter() - t
                out.proofs.append(proof)
                if not proof.success:
                    deferred.append(tg)
                    continue
            if self._attempt(out, tg, specs, level):
                break
        else:
            for tg in deferred:
                if self._out_of_attempts(out) or self._attempt(out, tg, specs, level):
                    break
        out.seconds = time.perf_counter() - t0
        return out

    def _out_of_attempts(self, out: ExecutionResult) -> bool:
        cap = self.config.max_attempts
        return cap is not None and len(out.tried) >= cap

    def _attempt(self, out: ExecutionResult, tg, specs, level: str) -> bool:
        """Plan grasp ``tg`` (one attempt); lift it when it planned. True when it planned."""
        plan = plan_grasp(self.motion, tg)
        out.plan_seconds += plan.seconds
        tried = TriedGrasp(len(out.tried) + 1, tg.index, plan)
        out.tried.append(tried)
        if not plan.success:
            return False
        spec = specs[tg.index]
        if spec is not None:
            t = time.perf_counter()
            tried.lift = self.lift(level, spec, plan)
            out.lift_seconds = time.perf_counter() - t
        return True


def execute_grasps(ps: PreparedScene, grasps, config: ExecutionConfig | None = None,
                   params: PhysicsParams | None = None) -> ExecutionResult:
    """One-shot :class:`Picker` run: plan attempts over ``grasps``, lift the first valid."""
    return Picker(ps, config, params).run(grasps)
