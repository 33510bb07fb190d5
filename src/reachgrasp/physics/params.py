"""Typed physics parameters, loaded from ``params.yaml`` (SI units; see that file's comments).

``load_params()`` gives the shipped defaults; ``load_params("mine.yaml")`` overrides them key
by key; an unknown key or a bad value raises :class:`~reachgrasp.errors.InputError`.
:class:`ContactModel` names one of the contact models the lift tests compare.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field, fields
from pathlib import Path

from reachgrasp.errors import InputError

__all__ = ["PhysicsParams", "ContactModel", "load_params", "contact_models", "DEFAULT_PARAMS"]

DEFAULT_PARAMS = Path(__file__).with_name("params.yaml")
INTEGRATORS = ("Euler", "implicit", "implicitfast", "RK4")


@dataclass(frozen=True)
class SolverParams:
    cone: str = "elliptic"
    impratio: float = 10.0
    iterations: int = 100
    tolerance: float = 1e-8
    noslip_iterations: int = 10
    multiccd: bool = True


@dataclass(frozen=True)
class ContactParams:
    model: str = "soft"
    friction: float = 1.0
    patch_radius: float = 0.01
    soft_condim: int = 4
    rolling: float = 0.0
    solref: tuple = (0.01, 1.0)
    solimp: tuple = (0.95, 0.99, 0.001, 0.5, 2.0)
    margin: float = 0.0
    support_friction: float = 0.6


@dataclass(frozen=True)
class ObjectParams:
    density: float = 1000.0
    mass_kg: float | None = None
    min_mass_kg: float = 0.02


@dataclass(frozen=True)
class DecompositionParams:
    method: str = "auto"
    convex_fill: float = 0.98
    max_hulls: int = 16
    resolution: int = 100000
    coacd_threshold: float = 0.05
    min_part_volume: float = 1e-9


@dataclass(frozen=True)
class ServoParams:
    """A joint servo: gain (N/m or N m/rad), force limit (N or N m), damping, armature."""

    kp: float = 1.0
    force_limit: float = 1.0
    damping: float = 0.0
    armature: float = 0.0


@dataclass(frozen=True)
class HandParams:
    density: float = 1000.0
    gravity_compensation: bool = True
    coupling: str = "per_joint"
    hold_fraction: float = 0.8
    prismatic: ServoParams = field(default_factory=lambda: ServoParams(3000.0, 60.0, 30.0, 0.01))
    revolute: ServoParams = field(default_factory=lambda: ServoParams(20.0, 2.0, 0.3, 0.001))
    weld_solref: tuple = (0.01, 1.0)
    per_hand: dict = field(default_factory=dict)

    def for_hand(self, name: str) -> HandParams:
        """These parameters with the ``per_hand[name]`` overrides applied."""
        over = {k: v for k, v in (self.per_hand.get(name) or {}).items() if k != "link_mass"}
        if "per_hand" in over:
            raise InputError(f"physics parameters: unknown key 'hand.per_hand.{name}.per_hand'")
        return _merge(self, over, f"hand.per_hand.{name}") if over else self

    def link_mass(self, hand: str) -> dict:
        return dict((self.per_hand.get(hand) or {}).get("link_mass") or {})


@dataclass(frozen=True)
class ArmParams:
    kp_revolute: float = 3000.0
    kv_revolute: float = 150.0
    kp_prismatic: float = 50000.0
    kv_prismatic: float = 5000.0
    armature: float = 0.1
    density: float = 500.0
    gravity_compensation: bool = True
    max_joint_speed: float = 1.0
    approach_opening: str = "pregrasp"
    settle_s: float = 0.4
    preshape_s: float = 0.3
    lift_waypoints: int = 10


@dataclass(frozen=True)
class ProtocolParams:
    rest_s: float = 0.3
    settle_s: float = 0.1
    close_s: float = 0.6
    squeeze_s: float = 0.4
    lift_height_m: float = 0.2
    lift_s: float = 1.0
    hold_s: float = 2.0
    success_drop_m: float = 0.02
    early_stop_m: float = 0.1


@dataclass(frozen=True)
class ProofParams:
    model: str = "soft"
    friction: float = 0.5
    max_drop_m: float = 0.01


@dataclass(frozen=True)
class PhysicsParams:
    """All parameters of the lift tests (see ``params.yaml`` for meaning and units)."""

    timestep: float = 0.001
    integrator: str = "implicitfast"
    solver: SolverParams = field(default_factory=SolverParams)
    contact: ContactParams = field(default_factory=ContactParams)
    object: ObjectParams = field(default_factory=ObjectParams)
    decomposition: DecompositionParams = field(default_factory=DecompositionParams)
    hand: HandParams = field(default_factory=HandParams)
    arm: ArmParams = field(default_factory=ArmParams)
    protocol: ProtocolParams = field(default_factory=ProtocolParams)
    proof: ProofParams = field(default_factory=ProofParams)
    source: str = ""

    def default_contact(self) -> ContactModel:
        return ContactModel(self.contact.model, self.contact.friction)

    def proof_contact(self) -> ContactModel:
        """The contact model of a grasp's proof lift (``proof`` in ``params.yaml``)."""
        return ContactModel(self.proof.model, self.proof.friction)


@dataclass(frozen=True)
class ContactModel:
    """A hand-object contact model: ``rigid`` (condim 3) or ``soft`` (soft finger) at ``mu``."""

    name: str = "soft"
    friction: float = 1.0

    def __post_init__(self):
        if self.name not in ("rigid", "soft"):
            raise InputError(f"unknown contact model '{self.name}' (rigid or soft)")
        if not (math.isfinite(self.friction) and self.friction > 0):
            raise InputError(f"contact friction must be a positive number, got {self.friction}")

    def condim(self, p: ContactParams) -> int:
        return 3 if self.name == "rigid" else int(p.soft_condim)

    def friction_triple(self, p: ContactParams) -> tuple[float, float, float]:
        """MuJoCo ``friction`` (sliding, torsional m, rolling m) of the hand geoms."""
        if self.name == "rigid":
            return (self.friction, 0.0, 0.0)
        return (self.friction, 3 * math.pi / 16 * self.friction * p.patch_radius, p.rolling)

    @property
    def label(self) -> str:
        return f"{self.name} mu={self.friction:g}"


def contact_models(frictions=(1.0, 0.5)) -> list[ContactModel]:
    """The four compared models: rigid and soft, each at friction 1.0 and 0.5."""
    return [ContactModel(n, f) for n in ("rigid", "soft") for f in frictions]


# --------------------------------------------------------------------------- loading

def _merge(obj, data, where: str):
    """A copy of dataclass ``obj`` with the values of mapping ``data`` (recursively)."""
    if not isinstance(data, dict):
        raise InputError(f"physics parameters: '{where}' must be a mapping")
    known = {f.name: f for f in fields(obj)}
    changes = {}
    for key, value in data.items():
        if key not in known or key == "source":
            raise InputError(f"physics parameters: unknown key '{where}.{key}'"
                             if where else f"physics parameters: unknown key '{key}'")
        cur = getattr(obj, key)
        name = f"{where}.{key}" if where else key
        if dataclasses.is_dataclass(cur):
            changes[key] = _merge(cur, value, name)
        elif key == "per_hand":
            if not isinstance(value, dict):
                raise InputError(f"physics parameters: '{name}' must be a mapping")
            changes[key] = {**cur, **value}
        else:
            changes[key] = _coerce(cur, value, name)
    return dataclasses.replace(obj, **changes)


def _coerce(cur, value, name: str):
    if value is None:
        return None
    try:
        if isinstance(cur, bool):
            if not isinstance(value, bool):
                raise ValueError
            return value
        if isinstance(cur, tuple):
            out = tuple(float(v) for v in value)
            if len(out) != len(cur) or not all(math.isfinite(v) for v in out):
                raise ValueError
            return out
        if isinstance(cur, int):
            if float(value) != int(value):
                raise ValueError
            return int(value)
        if isinstance(cur, float) or cur is None:
            v = float(value)
            if not math.isfinite(v):
                raise ValueError
            return v
        return str(value)
    except (TypeError, ValueError):
        raise InputError(f"physics parameters: bad value {value!r} for '{name}'") from None


def _validate(p: PhysicsParams) -> PhysicsParams:
    def positive(name, v):
        if not v > 0:
            raise InputError(f"physics parameters: '{name}' must be positive, got {v}")

    positive("timestep", p.timestep)
    if p.integrator not in INTEGRATORS:
        raise InputError(f"physics parameters: integrator must be one of {', '.join(INTEGRATORS)}")
    if p.solver.cone not in ("elliptic", "pyramidal"):
        raise InputError("physics parameters: solver.cone must be elliptic or pyramidal")
    if p.contact.soft_condim not in (4, 6):
        raise InputError("physics parameters: contact.soft_condim must be 4 or 6")
    for name in [None, *p.hand.per_hand]:
        if name is not None and not isinstance(p.hand.per_hand[name], dict):
            raise InputError(f"physics parameters: 'hand.per_hand.{name}' must be a mapping")
        h = p.hand if name is None else p.hand.for_hand(name)
        where = "hand" if name is None else f"hand.per_hand.{name}"
        if h.coupling not in ("per_joint", "rigid"):
            raise InputError(f"physics parameters: {where}.coupling must be per_joint or rigid")
        if not 0 <= h.hold_fraction <= 1:
            raise InputError(f"physics parameters: {where}.hold_fraction must be in [0, 1]")
    if p.decomposition.method not in ("auto", "vhacd", "coacd", "hull"):
        raise InputError("physics parameters: decomposition.method must be auto, vhacd, "
                         "coacd or hull")
    ContactModel(p.contact.model, p.contact.friction)
    if p.proof.model not in ("rigid", "soft"):
        raise InputError("physics parameters: proof.model must be rigid or soft")
    positive("proof.friction", p.proof.friction)
    positive("proof.max_drop_m", p.proof.max_drop_m)
    for name in ("settle_s", "close_s", "lift_s", "success_drop_m", "early_stop_m"):
        positive(f"protocol.{name}", getattr(p.protocol, name))
    for name in ("rest_s", "squeeze_s", "hold_s", "lift_height_m"):
        if getattr(p.protocol, name) < 0:
            raise InputError(f"physics parameters: 'protocol.{name}' must not be negative")
    positive("object.density", p.object.density)
    if p.object.mass_kg is not None:
        positive("object.mass_kg", p.object.mass_kg)
    positive("arm.max_joint_speed", p.arm.max_joint_speed)
    if not p.arm.preshape_s >= 0:
        raise InputError("physics parameters: 'arm.preshape_s' must not be negative")
    if p.arm.approach_opening not in ("pregrasp", "open"):
        raise InputError("physics parameters: arm.approach_opening must be pregrasp or open")
    for kind in ("prismatic", "revolute"):
        s = getattr(p.hand, kind)
        positive(f"hand.{kind}.kp", s.kp)
        positive(f"hand.{kind}.force_limit", s.force_limit)
    return p


def load_params(path: str | Path | None = None, **overrides) -> PhysicsParams:
    """Defaults from ``params.yaml``, then the file at ``path``, then ``overrides``
    (top-level keys, e.g. ``timestep=0.001`` or ``protocol={"hold_s": 1.0}``)."""
    from reachgrasp.fileio import read_yaml

    def read(p: Path) -> dict:
        data = read_yaml(p, "physics parameter file") or {}
        if not isinstance(data, dict):
            raise InputError(f"{p}: physics parameters must be a mapping")
        return data

    params = _merge(PhysicsParams(), read(DEFAULT_PARAMS), "")
    src = str(DEFAULT_PARAMS)
    if path is not None:
        params = _merge(params, read(Path(path)), "")
        src = str(path)
    if overrides:
        params = _merge(params, overrides, "")
    return _validate(dataclasses.replace(params, source=src))
