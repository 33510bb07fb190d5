"""Typed results of the lift tests (metres, seconds, radians)."""

from __future__ import annotations

from dataclasses import asdict, dataclass

__all__ = ["PhaseInfo", "LiftResult"]


@dataclass(frozen=True)
class PhaseInfo:
    """One phase of a lift test.

    ``object_shift_m``: how far the object's centre of mass moved in the hand root frame
    during the phase; ``object_world_shift_m``: how far it moved in the world;
    ``object_rotation_rad``: its rotation in the hand frame; ``hand_links_in_contact``: hand
    links touching the object at the end of the phase.
    """

    name: str
    seconds: float
    object_shift_m: float
    object_world_shift_m: float
    object_rotation_rad: float
    hand_links_in_contact: tuple[str, ...]


@dataclass(frozen=True)
class LiftResult:
    """Outcome of one lift test.

    ``success``: the object stayed within ``success_drop_m`` of its grip; ``object_drop_m``:
    displacement of the object's centre of mass in the hand root frame from the start of the
    lift to the end of the hold (or to the early stop, once it exceeds ``early_stop_m``);
    ``object_lift_m``: how far the object rose in the world; ``placement_shift_m``: how far
    the object moved (world) while the hand was placed and held still, before closing;
    ``level``: ``hand`` (floating hand) or ``arm`` (robot follows a path);
    ``sim_seconds``/``wall_seconds``/``cpu_seconds``: simulated, wall-clock and process CPU
    time of the run;
    ``unstable``: MuJoCo reported a numerical failure (the result is then a failure);
    ``supported``: the object started on a support (table); ``convex_parts``: parts of its
    collision shape (``decomposition`` the method); at the arm level, the hand's position and
    rotation error at the end of the path (m, rad), the lift's IK error (m) and the path's
    duration (s).
    """

    success: bool
    object_drop_m: float
    object_rotation_rad: float
    object_lift_m: float
    placement_shift_m: float
    contact_model: str
    friction: float
    condim: int
    level: str
    sim_seconds: float
    wall_seconds: float
    cpu_seconds: float
    object_mass_kg: float
    phases: tuple[PhaseInfo, ...]
    early_stop: bool = False
    unstable: bool = False
    supported: bool = False
    convex_parts: int = 0
    decomposition: str = ""
    hand_position_error_m: float | None = None
    hand_rotation_error_rad: float | None = None
    lift_ik_error: float | None = None
    path_seconds: float | None = None

    def phase(self, name: str) -> PhaseInfo:
        for p in self.phases:
            if p.name == name:
                return p
        raise KeyError(name)

    def to_dict(self) -> dict:
        d = asdict(self)
        d["phases"] = [asdict(p) | {"hand_links_in_contact": list(p.hand_links_in_contact)}
                       for p in self.phases]
        return d
