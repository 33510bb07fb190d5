"""Bringing a robot: its self-collision matrix, a ready pose, and an audit of disabled pairs.

:func:`derive_setup` is what ``reachgrasp robots init`` computes for a new robot file: the
collision matrix by sampling (:mod:`reachgrasp.robots.collision_matrix`, the hand file's
links included, spheres grown by the robot's collision margin so that the pairs it keeps are
the pairs the robot is checked with), merged with the given SRDF's pairs, the SRDF text to
write, and the ready pose: the SRDF's group_state ``ready`` or ``home`` when it is
collision-free, else the collision-free configuration nearest the middle of the joint
ranges (:mod:`reachgrasp.robots.ready_pose`). :func:`audit` samples a loaded robot and
lists the disabled pairs that come closer than a margin. Metres, radians, base frame.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from reachgrasp.errors import ModelError
from reachgrasp.geometry.shapes import shape_from_dict
from reachgrasp.grasping.hands import load_hand
from reachgrasp.robots.collision import CollisionModel
from reachgrasp.robots.collision_matrix import (
    DEFAULT_SAMPLES,
    CollisionMatrix,
    collision_matrix,
    sample_pair_hits,
    sampling_checker,
    srdf_reasons,
    srdf_text,
)
from reachgrasp.robots.description import RobotSpec, parse_group_states
from reachgrasp.robots.model import RobotModel
from reachgrasp.robots.ready_pose import find_ready_pose
from reachgrasp.workspace.robot_hand import with_hand_links

__all__ = ["RobotSetup", "AuditPair", "derive_setup", "audit", "checked_model"]


@dataclass(frozen=True)
class RobotSetup:
    """``matrix``: the disabled pairs and their reasons; ``srdf``: the SRDF text to write;
    ``ready``: joint name -> value (rad or m); ``ready_how``: one line saying where the
    ready pose came from; ``user_colliding``: pairs the given SRDF disables that collided
    in the samples, with their fraction."""

    matrix: CollisionMatrix
    srdf: str
    ready: dict[str, float]
    ready_how: str
    user_colliding: list[tuple[tuple[str, str], float]]


@dataclass(frozen=True)
class AuditPair:
    """A disabled pair that came closer than the audit margin in ``fraction`` of the
    samples; ``reason`` why it is disabled; ``example`` one such configuration."""

    link1: str
    link2: str
    reason: str
    fraction: float
    example: list[float]


def checked_model(model: RobotModel, spec: RobotSpec) -> RobotModel:
    """``model`` with the hand file's links on their mount when the URDF has no hand."""
    if spec.hand is None:
        return model
    return with_hand_links(model, load_hand(spec.hand.hand), spec.hand.link, spec.hand.pose)


def _model(spec: RobotSpec, srdf: str | None) -> RobotModel:
    p = Path(spec.urdf)
    return RobotModel(name=spec.name, urdf_text=p.read_text(errors="replace"),
                      urdf_dir=p.parent.resolve(), base=spec.base, tip=spec.reach_link,
                      defaults=spec.defaults, srdf_text=srdf)


def derive_setup(spec: RobotSpec, samples: int = DEFAULT_SAMPLES, seed: int = 0,
                 progress: Callable[[int], None] | None = None) -> RobotSetup:
    """The collision matrix, SRDF text and ready pose of ``spec`` (see module docstring);
    ``spec.srdf`` (if any) is the SRDF to merge with."""
    given_text = Path(spec.srdf).read_text(errors="replace") if spec.srdf else None
    given = srdf_reasons(given_text) if given_text else {}
    bare = checked_model(_model(spec, None), spec)
    matrix = collision_matrix(bare, samples, seed, given=given, progress=progress,
                              margin=spec.margin)
    user_hits = sorted(((p, f) for p, f in matrix.fraction.items()
                        if matrix.disabled.get(p) == "User" and f > 0),
                       key=lambda t: -t[1])
    text = srdf_text(spec.name, matrix, given_text)
    model = checked_model(_model(spec, text), spec)
    fixtures = [shape_from_dict(dict(d), spec.base_dir) for d in spec.fixtures]
    col = CollisionModel(model, fixtures, margin=spec.margin)
    names = model.joint_names
    states = parse_group_states(given_text) if given_text else {}
    for key in ("ready", "home"):
        if key in states:
            q = np.clip(np.zeros(model.dof), model.lower, model.upper)
            for i, n in enumerate(names):
                q[i] = states[key].get(n, q[i])
            if model.within_limits(q) and not col.in_collision(q):
                return RobotSetup(matrix, text, dict(zip(names, map(float, q), strict=True)),
                                  f"the SRDF's group_state '{key}' (collision-free)", user_hits)
            what = _pair_text(col, q) if model.within_limits(q) else "outside the limits"
            rp = find_ready_pose(col, seed=seed)
            how = f"the SRDF's group_state '{key}' is {what}; "
            break
    else:
        rp = find_ready_pose(col, seed=seed)
        how = ""
    if rp.q is None:
        raise ModelError(f"robot '{spec.name}': no collision-free configuration with every "
                         f"link above the base plane in {rp.tried} tries near the middle of "
                         "the joint ranges; give 'ready' in the robot file")
    where = ("the middle of the joint ranges" if rp.distance == 0 else
             f"the collision-free configuration nearest the middle of the joint ranges "
             f"({rp.distance:.0%} of the half-range away)")
    return RobotSetup(matrix, text, dict(zip(names, map(float, rp.q), strict=True)),
                      how + where, user_hits)


def _pair_text(col: CollisionModel, q: np.ndarray) -> str:
    pairs = sorted(tuple(sorted(p)) for p in col.colliding_pairs(q))
    return "in collision (" + " with ".join(pairs[0]) + ")" if pairs else "in collision"


def audit(model: RobotModel, reasons: dict[tuple[str, str], str], margin: float,
          samples: int = 2000, seed: int = 1,
          progress: Callable[[int], None] | None = None) -> list[AuditPair]:
    """Disabled pairs of ``model`` (``reasons``: pair -> reason; URDF neighbours left out)
    that come closer than ``margin`` m in ``samples`` random configurations, most often
    first."""
    col = sampling_checker(model, margin)
    rng = np.random.default_rng(seed)
    Q = model.random_configurations(int(samples), rng)
    pairs, hits = sample_pair_hits(col, Q, progress=progress)
    out = []
    for k, p in enumerate(pairs):
        key = (p[0], p[1]) if p[0] <= p[1] else (p[1], p[0])
        if key not in reasons or reasons[key] == "Adjacent" or not hits[:, k].any():
            continue
        i = int(np.argmax(hits[:, k]))
        out.append(AuditPair(key[0], key[1], reasons[key] or "User",
                             float(hits[:, k].mean()), [float(v) for v in Q[i]]))
    return sorted(out, key=lambda a: -a.fraction)
