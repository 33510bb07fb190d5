"""Typed planning results and their JSON form (metres, radians, object frame unless noted)."""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from reachgrasp.fileio import atomic_write
from reachgrasp.grasp_file import FORMAT, VERSION
from reachgrasp.grasping.contacts import Contact

__all__ = ["Grasp", "PlanResult", "PlanStats", "Contact", "write_json_atomic"]


def _mat(a: np.ndarray) -> list:
    return [[float(x) for x in row] for row in np.asarray(a)]


@dataclass
class Grasp:
    """One planned grasp.

    ``pose_object``/``pose_world``: hand root pose (4x4, m) in the object/world frame;
    ``pregrasp_dofs``: DOFs of the annealed state; ``dofs``/``joints``: after autograsp;
    ``energy``: annealing energy of the state; ``epsilon``/``volume``: 6-D L1 quality of the
    real contacts (epsilon -1 when not force closure; volume NaN unless
    ``PlannerConfig.volume``); ``terms``: energy terms (e.g. contact,
    potential) of the annealed state (of the closed pose after a retry, with ``approach_m``);
    ``closing``: how the hand was closed (``annealed``: where annealing left it, or a retry,
    ``approach`` / ``open-approach``, see :mod:`reachgrasp.grasping.closing`); ``surface``:
    the object surface the grasp was planned on (:data:`~reachgrasp.grasping.objects.
    SURFACES`); ``obstructed``: moving links resting on an obstacle (checked with
    ``PlannerConfig.clear_fingers``, :mod:`reachgrasp.grasping.obstruction`). ``joints``
    are in the hand's joint order (``PlanResult.hand_joint_names``), ``dofs`` in its DOF
    order; contact normals point into the object.
    """

    pose_object: np.ndarray
    pose_world: np.ndarray
    pregrasp_dofs: np.ndarray
    dofs: np.ndarray
    joints: np.ndarray
    energy: float
    epsilon: float
    volume: float
    contacts: list[Contact]
    terms: dict = field(default_factory=dict)
    closing: str = "annealed"
    surface: str = ""
    obstructed: tuple[str, ...] = ()

    @property
    def force_closure(self) -> bool:
        return self.epsilon > 0

    def to_dict(self) -> dict:
        return {
            "pose_object": _mat(self.pose_object),
            "pose_world": _mat(self.pose_world),
            "pregrasp_dofs": [float(x) for x in self.pregrasp_dofs],
            "dofs": [float(x) for x in self.dofs],
            "joints": [float(x) for x in self.joints],
            "energy": float(self.energy),
            "epsilon": float(self.epsilon),
            "volume": float(self.volume) if np.isfinite(self.volume) else None,
            "terms": {k: float(v) for k, v in self.terms.items()},
            "closing": self.closing,
            "surface": self.surface,
            "obstructed": list(self.obstructed),
            "contacts": [c.to_dict() for c in self.contacts],
        }


@dataclass(frozen=True)
class PlanStats:
    """Counters of a planning run: annealing ``steps_per_second`` (all chains), restart
    rounds used, chains run (a speculative round left unused included), the CPU seconds of
    annealing per chain slot, candidates autograsped, and the force-closure fraction of the
    first round's lowest-energy states (GraspIt's own rule)."""

    steps_per_second: float = 0.0
    restarts_used: int = 0
    chains_run: int = 0
    anneal_cpu_seconds: float = 0.0
    candidates: int = 0
    force_closure_fraction_lowest_energy: float = 0.0

    def to_dict(self) -> dict:
        return {"steps_per_second": float(self.steps_per_second),
                "restarts_used": int(self.restarts_used), "chains_run": int(self.chains_run),
                "anneal_cpu_seconds": float(self.anneal_cpu_seconds),
                "candidates": int(self.candidates),
                "force_closure_fraction_lowest_energy":
                    float(self.force_closure_fraction_lowest_energy)}


@dataclass
class PlanResult:
    """A planning run: grasps sorted by energy plus run statistics.

    ``steps``: annealing steps per chain (k advanced); ``attempts``: steps tried including
    failed ones; ``evaluations``: neighbour states generated; ``seconds``: wall time of the
    whole run; ``anneal_seconds``: time in annealing; ``energy_trace``/``best_trace``: current and
    best energy per step of the first chain; ``stats``: further counters;
    ``hand_joint_names`` / ``hand_dof_names``: the order of each grasp's ``joints`` /
    ``dofs``; ``friction``: Coulomb friction of each hand link against the object (the
    ``mu`` of its contacts).
    """

    grasps: list[Grasp]
    hand: str
    object: dict
    seed: int
    steps: int
    attempts: int
    failed_steps: int
    evaluations: int
    seconds: float
    anneal_seconds: float
    chains: int
    energy: str
    schedule: dict
    energy_trace: np.ndarray
    best_trace: np.ndarray
    stats: PlanStats = field(default_factory=PlanStats)
    hand_joint_names: list[str] = field(default_factory=list)
    hand_dof_names: list[str] = field(default_factory=list)
    friction: dict[str, float] = field(default_factory=dict)

    @property
    def force_closure_fraction(self) -> float:
        if not self.grasps:
            return 0.0
        return float(np.mean([g.force_closure for g in self.grasps]))

    def to_dict(self, traces: bool = False) -> dict:
        d = {
            "format": FORMAT,
            "format_version": VERSION,
            "hand": self.hand,
            "object": self.object,
            "seed": int(self.seed),
            "steps": int(self.steps),
            "attempts": int(self.attempts),
            "failed_steps": int(self.failed_steps),
            "evaluations": int(self.evaluations),
            "seconds": float(self.seconds),
            "anneal_seconds": float(self.anneal_seconds),
            "chains": int(self.chains),
            "energy": self.energy,
            "schedule": self.schedule,
            "force_closure_fraction": self.force_closure_fraction,
            "hand_joint_names": list(self.hand_joint_names),
            "hand_dof_names": list(self.hand_dof_names),
            "friction": {k: float(v) for k, v in self.friction.items()},
            "grasps": [g.to_dict() for g in self.grasps],
        }
        d.update(self.stats.to_dict())
        if traces:  # JSON has no infinity: steps before the first legal state become null
            d["energy_trace"] = [float(x) if np.isfinite(x) else None for x in self.energy_trace]
            d["best_trace"] = [float(x) if np.isfinite(x) else None for x in self.best_trace]
        return d

    def write_json(self, path: str | Path, traces: bool = False) -> Path:
        return write_json_atomic(path, self.to_dict(traces))


def write_json_atomic(path: str | Path, data: dict) -> Path:
    """Write ``data`` as JSON to ``path`` atomically (:func:`reachgrasp.fileio.atomic_write`:
    temporary file, fsync, ``os.replace``, umask permissions); the folder must exist."""
    p = Path(path)
    text = json.dumps(data, indent=1, allow_nan=False) + "\n"  # fails before any file exists
    with atomic_write(p, "w", what="grasp file") as fh:
        fh.write(text)
    return p
