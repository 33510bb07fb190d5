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
"""

from __future__ import annotations

import numba as nb
import numpy as np

from reachgrasp.errors import InputError
from reachgrasp.grasping.energies.base import Energy, EnergyKernel, energy_kernel, register_energy
from reachgrasp.grasping.energies.contact import contact_energy, contact_energy_kernel
from reachgrasp.grasping.energies.potential import potential_energy, potential_energy_kernel
from reachgrasp.reachability.field import ReachabilityField, query_value

__all__ = ["ReachabilityEnergy"]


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
def _link_sdf(Tw, H, flat, shape, strides, mins, steps, periodic, cap):
    """SDF at the link pose ``Tw @ H`` (``H`` flat, 16)."""
    x, y, z, r, p, yw = _link_xyzrpy(_EYE16, 0, Tw, H, 0)
    return query_value(x, y, z, r, p, yw, flat, shape, strides, mins, steps, periodic, cap)


# kernel data layout: fp = [T_world_object (16), T_hand_link (16), a1, a2, a3, offset,
# outside_cap, grid mins (6), grid steps (6)]; ip = [shape (6), strides (6), periodic (6)];
# tab = the flat float32 SDF.
_MINS = 37
_STEPS = 43


@energy_kernel
def _kernel(fp, tab, ip, T, dofs, dist, cos, points, normals, mu, terms):
    # T_world_object @ T_object_hand @ T_hand_link, then its SDF value; no allocation
    x, y, z, r, p, yw = _link_xyzrpy(fp, 0, T, fp, 16)
    R = query_value(x, y, z, r, p, yw, tab, ip[0:6], ip[6:12], fp[_MINS:_MINS + 6],
                    fp[_STEPS:_STEPS + 6], ip[12:18], fp[36]) - fp[35]
    terms[2] = R
    if R > 0:
        p = potential_energy_kernel(dist, cos, normals, mu)
        terms[1] = p
        if p < 0:
            return p + fp[32] * R
        c = contact_energy_kernel(dist, cos)
        terms[0] = c
        return c + fp[33] * R
    c = contact_energy_kernel(dist, cos)
    terms[0] = c
    return c + fp[34] * R


@register_energy("reachability", "sa_ours")
class ReachabilityEnergy(Energy):
    """SA-Ours: contacts + potential quality, biased by the reachability SDF.

    Parameters
    ----------
    field: reachability SDF of the robot (plain or obstacle-embedded).
    hand_to_link: 4x4 pose of the reachability link in the hand root frame (m).
    a1, a2, a3: the paper's weights.
    offset: SDF units subtracted from ``R`` before the rule (0 = the paper's energy). The
        default 0.5 asks for poses half a cell inside the reachable region: on the paper's
        10 cm / 45 deg grid the zero level set sits between nodes, and the margin raised the
        truly-reachable fraction in our scenes (benchmarks/reachable_fraction.py).
    """

    uses_potential = True

    def __init__(self, field: ReachabilityField | None = None,
                 hand_to_link: np.ndarray | None = None, a1: float = -0.1, a2: float = -10.0,
                 a3: float = -10.0, offset: float = 0.5) -> None:
        if field is None:
            raise InputError("the reachability energy needs a reachability field (a scene)")
        self.field = field
        self.hand_to_link = np.eye(4) if hand_to_link is None else np.asarray(hand_to_link,
                                                                              float)
        self.a1, self.a2, self.a3 = float(a1), float(a2), float(a3)
        self.offset = float(offset)
        self._H = np.ascontiguousarray(self.hand_to_link)
        self._Hf = self._H.ravel()
        self._kargs = field.kernel_args()
        self._T_world_object = np.eye(4)

    def bind(self, context) -> None:
        self._T_world_object = np.asarray(context.object_pose_world, float)

    def kernel(self) -> EnergyKernel:
        flat, shape, strides, mins, steps, periodic, cap = self._kargs
        fp = np.concatenate([self._T_world_object.ravel(), self._Hf,
                             [self.a1, self.a2, self.a3, self.offset, cap], mins, steps])
        ip = np.concatenate([shape, strides, np.asarray(periodic, dtype=np.int64)])
        return EnergyKernel(_kernel, ("contact", "potential", "reachability"), fp, flat, ip)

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
        return float(_link_sdf(T_world_hand, H, *self._kargs)) - self.offset

    def evaluate(self, state) -> float:
        R = state.term("reachability",
                       lambda s: self._sdf(np.ascontiguousarray(s.pose_world), self._Hf))
        if R > 0:
            P = potential_energy(state)
            if P < 0:
                return P + self.a1 * R
            return contact_energy(state) + self.a2 * R
        return contact_energy(state) + self.a3 * R
