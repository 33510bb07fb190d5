"""The paper's reachability-aware energy (Algorithm 3, SA-Ours).

The hand root pose in the object frame becomes the reachability link's pose in the robot
base frame, ``T_robot_link = T_robot_object @ T_object_hand @ T_hand_link`` (the object pose
is the planning context's ``object_pose_world``; ``T_hand_link`` comes from the robot model),
whose interpolated SDF value minus ``offset`` is ``R`` (grid-cell units, positive =
reachable; ``offset=0`` is the paper's energy). With the
potential quality energy ``P`` and the contact energy ``C`` (GraspIt units)::

    R > 0 and P < 0:   E = P + a1 * R      (a1 = -0.1)
    R > 0 and P >= 0:  E = C + a2 * R      (a2 = -10)
    R <= 0:            E = C + a3 * R      (a3 = -10)

``R`` is left in ``state.terms["reachability"]``; ``P`` is computed only where ``R > 0``.
The field and ``T_hand_link`` come from the scene (a :class:`SceneBinding` in the planning
context, set by :func:`reachgrasp.workspace.planning.plan_scene`) or are given explicitly.
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import IntEnum

import numba as nb
import numpy as np

from reachgrasp.errors import InputError
from reachgrasp.grasping.energies.base import (
    Energy,
    EnergyKernel,
    energy_kernel,
    register_energy,
)
from reachgrasp.grasping.energies.contact import contact_energy, contact_energy_kernel
from reachgrasp.grasping.energies.potential import potential_energy, potential_energy_kernel
from reachgrasp.reachability.field import FieldArrays, ReachabilityField, query_value

__all__ = ["ReachabilityEnergy", "SceneBinding"]


@dataclass(frozen=True)
class SceneBinding:
    """What a scene gives energies through ``PlanningContext.scene``: the reachability
    ``field`` to plan on and ``hand_to_link``, the reachability link's pose in the hand root
    frame (4x4, m)."""

    field: ReachabilityField
    hand_to_link: np.ndarray


class FP(IntEnum):
    """Offsets into the kernel's ``fp`` array."""

    T_WORLD_OBJECT = 0  # 16: object pose in the robot frame, row-major
    T_HAND_LINK = 16  # 16: reachability link in the hand root frame, row-major
    A1 = 32
    A2 = 33
    A3 = 34
    OFFSET = 35
    CAP = 36  # the field's outside cap
    MINS = 37  # 6: the grid's first nodes
    STEPS = 43  # 6: the grid steps
    SIZE = 49


class IP(IntEnum):
    """Offsets into the kernel's ``ip`` array (``tab`` is the flat float32 SDF)."""

    SHAPE = 0  # 6
    STRIDES = 6  # 6
    PERIODIC = 12  # 6
    SIZE = 18


class Term(IntEnum):
    """Slots of the kernel's ``terms``."""

    CONTACT = 0
    POTENTIAL = 1
    REACHABILITY = 2


TERMS = tuple(t.name.lower() for t in Term)


@nb.njit(cache=True, inline="always")
def _row(W, w, T, i):
    """Row ``i`` (4 scalars) of ``W @ T``, ``W`` a 4x4 rigid transform stored flat at
    ``W[w:w + 16]``."""
    a0, a1, a2, a3 = W[w + 4 * i], W[w + 4 * i + 1], W[w + 4 * i + 2], W[w + 4 * i + 3]
    return (a0 * T[0, 0] + a1 * T[1, 0] + a2 * T[2, 0], a0 * T[0, 1] + a1 * T[1, 1] + a2 * T[2, 1],
            a0 * T[0, 2] + a1 * T[1, 2] + a2 * T[2, 2],
            a0 * T[0, 3] + a1 * T[1, 3] + a2 * T[2, 3] + a3)


@nb.njit(cache=True, inline="always")
def _link_xyzrpy(W, w, T, H, h):
    """x, y, z, ZYX roll, pitch, yaw of ``W @ T @ H`` (``W``, ``H`` flat 4x4 at offsets
    ``w``, ``h``; ``T`` 4x4), in scalars."""
    a0, a1, a2, a3 = _row(W, w, T, 0)
    b0, b1, b2, b3 = _row(W, w, T, 1)
    c0, c1, c2, c3 = _row(W, w, T, 2)
    m00 = a0 * H[h] + a1 * H[h + 4] + a2 * H[h + 8]
    m10 = b0 * H[h] + b1 * H[h + 4] + b2 * H[h + 8]
    m20 = c0 * H[h] + c1 * H[h + 4] + c2 * H[h + 8]
    m21 = c0 * H[h + 1] + c1 * H[h + 5] + c2 * H[h + 9]
    m22 = c0 * H[h + 2] + c1 * H[h + 6] + c2 * H[h + 10]
    return (a0 * H[h + 3] + a1 * H[h + 7] + a2 * H[h + 11] + a3,
            b0 * H[h + 3] + b1 * H[h + 7] + b2 * H[h + 11] + b3,
            c0 * H[h + 3] + c1 * H[h + 7] + c2 * H[h + 11] + c3,
            np.arctan2(m21, m22), np.arctan2(-m20, np.sqrt(m00 * m00 + m10 * m10)),
            np.arctan2(m10, m00))


_EYE16 = np.eye(4).ravel()


@nb.njit(cache=True)
def _link_sdf(Tw, H, f):
    """SDF at the link pose ``Tw @ H`` (``H`` flat, 16) of the field ``f``."""
    x, y, z, r, p, yw = _link_xyzrpy(_EYE16, 0, Tw, H, 0)
    return query_value(x, y, z, r, p, yw, f)


@energy_kernel
def _kernel(fp, tab, ip, T, dofs, dist, cos, points, normals, mu, terms):
    # T_world_object @ T_object_hand @ T_hand_link, then its SDF value; no allocation
    x, y, z, r, p, yw = _link_xyzrpy(fp, FP.T_WORLD_OBJECT, T, fp, FP.T_HAND_LINK)
    f = FieldArrays(tab, ip[IP.SHAPE:IP.SHAPE + 6], ip[IP.STRIDES:IP.STRIDES + 6],
                    fp[FP.MINS:FP.MINS + 6], fp[FP.STEPS:FP.STEPS + 6],
                    ip[IP.PERIODIC:IP.PERIODIC + 6], fp[FP.CAP])
    R = query_value(x, y, z, r, p, yw, f) - fp[FP.OFFSET]
    terms[Term.REACHABILITY] = R
    if R > 0:
        p = potential_energy_kernel(dist, cos, normals, mu)
        terms[Term.POTENTIAL] = p
        if p < 0:
            return p + fp[FP.A1] * R
        c = contact_energy_kernel(dist, cos)
        terms[Term.CONTACT] = c
        return c + fp[FP.A2] * R
    c = contact_energy_kernel(dist, cos)
    terms[Term.CONTACT] = c
    return c + fp[FP.A3] * R


@register_energy("reachability")
class ReachabilityEnergy(Energy):
    """SA-Ours: contacts + potential quality, biased by the reachability SDF.

    Parameters
    ----------
    field: reachability SDF of the robot (plain or obstacle-embedded); default: the scene's.
    hand_to_link: 4x4 pose of the reachability link in the hand root frame (m); default:
        the scene's.
    a1, a2, a3: the paper's weights.
    offset: SDF units subtracted from ``R`` before the rule (0 = the paper's energy). The
        default 0.5 asks for poses half a cell inside the reachable region: on the paper's
        10 cm / 45 deg grid the zero level set sits between nodes.
    """

    def __init__(self, field: ReachabilityField | None = None,
                 hand_to_link: np.ndarray | None = None, a1: float = -0.1, a2: float = -10.0,
                 a3: float = -10.0, offset: float = 0.5) -> None:
        self.a1, self.a2, self.a3 = float(a1), float(a2), float(a3)
        self.offset = float(offset)
        self.field: ReachabilityField | None = None
        self.hand_to_link = np.eye(4)
        self._T_world_object = np.eye(4)
        if field is not None:
            self._set_field(field, np.eye(4) if hand_to_link is None else hand_to_link)

    def _set_field(self, field: ReachabilityField, hand_to_link: np.ndarray) -> None:
        self.field = field
        self.hand_to_link = np.asarray(hand_to_link, float)
        self._Hf = np.ascontiguousarray(self.hand_to_link).ravel()
        self._f = field.arrays

    def bind(self, context) -> None:
        """Take the object pose, and the field and hand-to-link transform of the context's
        :class:`SceneBinding` unless given at construction."""
        self._T_world_object = np.asarray(context.object_pose_world, float)
        scene = getattr(context, "scene", None)
        if self.field is None:
            if not isinstance(scene, SceneBinding):
                raise InputError("the reachability energy needs a scene (its reachability "
                                 "field); plan with --scene or give the energy a field")
            self._set_field(scene.field, scene.hand_to_link)

    def _need_field(self) -> FieldArrays:
        if self.field is None:
            raise InputError("the reachability energy has no field yet: bind it to a scene")
        return self._f

    def kernel(self) -> EnergyKernel:
        f = self._need_field()
        fp = np.zeros(int(FP.SIZE))
        fp[FP.T_WORLD_OBJECT:FP.T_WORLD_OBJECT + 16] = self._T_world_object.ravel()
        fp[FP.T_HAND_LINK:FP.T_HAND_LINK + 16] = self._Hf
        fp[FP.A1], fp[FP.A2], fp[FP.A3] = self.a1, self.a2, self.a3
        fp[FP.OFFSET], fp[FP.CAP] = self.offset, f.cap
        fp[FP.MINS:FP.MINS + 6] = f.mins
        fp[FP.STEPS:FP.STEPS + 6] = f.steps
        ip = np.zeros(int(IP.SIZE), dtype=np.int64)
        ip[IP.SHAPE:IP.SHAPE + 6] = f.shape
        ip[IP.STRIDES:IP.STRIDES + 6] = f.strides
        ip[IP.PERIODIC:IP.PERIODIC + 6] = np.asarray(f.periodic, dtype=np.int64)
        return EnergyKernel(_kernel, TERMS, fp, f.sdf, ip)

    def admissible(self, terms: dict) -> bool:
        """Inside the reachable region by the map: ``R > 0`` (SDF above ``offset``)."""
        return terms.get("reachability", 0.0) > 0.0

    def rescore(self, terms: dict, T_object_hand: np.ndarray) -> dict:
        """``terms`` with ``reachability`` recomputed at the moved hand pose."""
        out = dict(terms)
        T = np.ascontiguousarray(self._T_world_object @ np.asarray(T_object_hand, float))
        out["reachability"] = self._sdf(T, self._Hf)
        return out

    def link_pose(self, state) -> np.ndarray:
        """Reachability link pose in the robot base frame (4x4, m) for ``state``."""
        return state.pose_world @ self.hand_to_link

    def reachability(self, T_link: np.ndarray) -> float:
        """Interpolated SDF value (grid-cell units) at a link pose (4x4, robot frame)."""
        return self._sdf(np.ascontiguousarray(T_link, float), _EYE16)

    def _sdf(self, T_world_hand: np.ndarray, H: np.ndarray) -> float:
        """``H`` flat (16,)."""
        return float(_link_sdf(T_world_hand, H, self._need_field())) - self.offset

    def evaluate(self, state) -> float:
        R = state.term("reachability",
                       lambda s: self._sdf(np.ascontiguousarray(s.pose_world), self._Hf))
        if R > 0:
            P = potential_energy(state)
            if P < 0:
                return P + self.a1 * R
            return contact_energy(state) + self.a2 * R
        return contact_energy(state) + self.a3 * R
