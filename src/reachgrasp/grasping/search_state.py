"""Search variables (GraspIt's axis-angle pose + eigengrasp posture) and the search state.

Variables, in order: ``tx, ty, tz`` (m, relative to the object's centre of mass, object frame),
``theta`` (axis polar angle), ``phi`` (axis azimuth, circular), ``alpha`` (rotation angle), then
one amplitude per eigengrasp. The hand (root link) pose in the object frame is::

    T_hand = Trans(com + t) @ Rot(alpha, axis(theta, phi)) @ Approach^-1

GraspIt's ranges in mm are kept numerically identical in metres: tx, ty in [-0.25, 0.25],
tz in [-0.25, 0.35] (max jump 0.15, tz default 0.35), theta [0, pi] (jump pi/5), phi
[-pi, pi] (jump pi/2), alpha [0, pi] (jump pi/2, default pi/2); eigengrasp amplitudes in the
hand's limits (default [-4, 4], jump 2, default the minimum, i.e. open).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numba as nb
import numpy as np

from reachgrasp.geometry.rigid import axis_rotation
from reachgrasp.grasping.hand_arrays import coupled_joints
from reachgrasp.transforms import invert

if TYPE_CHECKING:
    from reachgrasp.grasping.hands import Hand
    from reachgrasp.grasping.objects import GraspObject
    from reachgrasp.grasping.world import CollisionWorld

__all__ = ["SearchSpace", "SearchState", "PlanningContext", "pose_from_variables",
           "variables_from_pose"]


@dataclass
class SearchSpace:
    """Bounds, maximum jumps, circular flags and defaults of the search variables."""

    names: list[str]
    lo: np.ndarray
    hi: np.ndarray
    max_jump: np.ndarray
    circular: np.ndarray
    default: np.ndarray

    @classmethod
    def for_hand(cls, hand, translation_scale: float = 1.0) -> SearchSpace:
        """GraspIt's axis-angle + eigengrasp space (translations times ``translation_scale``)."""
        s = float(translation_scale)
        names = ["tx", "ty", "tz", "theta", "phi", "alpha"]
        lo = [-0.25 * s, -0.25 * s, -0.25 * s, 0.0, -np.pi, 0.0]
        hi = [0.25 * s, 0.25 * s, 0.35 * s, np.pi, np.pi, np.pi]
        jump = [0.15 * s, 0.15 * s, 0.15 * s, np.pi / 5, np.pi / 2, np.pi / 2]
        circ = [False, False, False, False, True, False]
        default = [0.0, 0.0, 0.35 * s, 0.0, 0.0, np.pi / 2]
        for i in range(hand.n_eigengrasps):
            names.append(f"eg{i}")
            lo.append(hand.eg_limits[i, 0])
            hi.append(hand.eg_limits[i, 1])
            jump.append(hand.eg_max_jump[i])
            circ.append(False)
            default.append(hand.eg_limits[i, 0])
        return cls(names, np.array(lo, float), np.array(hi, float), np.array(jump, float),
                   np.array(circ, dtype=np.bool_), np.array(default, float))

    @property
    def size(self) -> int:
        return len(self.names)


@nb.njit(cache=True, fastmath=True)
def pose_kernel(v, com, A_inv, out):
    """Hand pose ``out (4,4)`` in the object frame from search variables ``v``."""
    st = np.sin(v[3])
    ax = st * np.cos(v[4])
    ay = st * np.sin(v[4])
    az = np.cos(v[3])
    # out = [R t] @ A_inv, R the rotation about (ax, ay, az) by v[5], t = com + v[:3];
    # scalars only (no temporary array: the annealing step runs without allocations)
    r00, r01, r02, r10, r11, r12, r20, r21, r22 = axis_rotation(
        ax, ay, az, np.cos(v[5]), np.sin(v[5]))
    t0, t1, t2 = com[0] + v[0], com[1] + v[1], com[2] + v[2]
    for j in range(4):
        b0, b1, b2 = A_inv[0, j], A_inv[1, j], A_inv[2, j]
        out[0, j] = r00 * b0 + r01 * b1 + r02 * b2
        out[1, j] = r10 * b0 + r11 * b1 + r12 * b2
        out[2, j] = r20 * b0 + r21 * b1 + r22 * b2
    out[0, 3] += t0
    out[1, 3] += t1
    out[2, 3] += t2
    out[3, 0] = 0.0
    out[3, 1] = 0.0
    out[3, 2] = 0.0
    out[3, 3] = 1.0


@nb.njit(cache=True, fastmath=True)
def posture_kernel(v, posture, coupling, out_dofs, out_q):
    """DOF values and coupled joint values from the eigengrasp amplitudes ``v[6:]``
    (``posture`` a :class:`Posture`, ``coupling`` a :class:`Coupling`)."""
    E, eg_origin, dlim = posture
    nd = eg_origin.shape[0]
    for i in range(nd):
        x = eg_origin[i]
        for e in range(E.shape[0]):
            x += v[6 + e] * E[e, i]
        out_dofs[i] = min(max(x, dlim[i, 0]), dlim[i, 1])
    coupled_joints(out_dofs, coupling, out_q)


def pose_from_variables(v: np.ndarray, com: np.ndarray, approach: np.ndarray) -> np.ndarray:
    """Hand pose (4x4, object frame, m) from variables ``v``; ``approach`` in the hand frame."""
    out = np.empty((4, 4))
    pose_kernel(np.ascontiguousarray(v, float), np.asarray(com, float), invert(approach), out)
    return out


def variables_from_pose(T_hand: np.ndarray, com: np.ndarray, approach: np.ndarray) -> np.ndarray:
    """Inverse of :func:`pose_from_variables` for the six pose variables."""
    T = np.asarray(T_hand, float) @ approach
    R = T[:3, :3]
    angle = float(np.arccos(np.clip((np.trace(R) - 1) / 2, -1, 1)))
    if angle < 1e-9:
        axis = np.array([0.0, 0, 1])
    elif np.pi - angle < 1e-6:
        w, V = np.linalg.eigh(R)
        axis = V[:, np.argmax(w)]
    else:
        axis = np.array([R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], R[1, 0] - R[0, 1]])
        axis /= 2 * np.sin(angle)
    theta = float(np.arccos(np.clip(axis[2], -1, 1)))
    phi = float(np.arctan2(axis[1], axis[0]))
    t = T[:3, 3] - np.asarray(com, float)
    return np.array([t[0], t[1], t[2], theta, phi, angle])


@dataclass
class PlanningContext:
    """What energies may need: the hand, object, collision world, the object's world pose
    (4x4, m), the virtual contacts' friction ``mu``, and ``scene``: whatever the layer that
    plans in a scene provides (for example :class:`reachgrasp.workspace.energy.SceneBinding`),
    None for hand-and-object planning."""

    hand: Hand
    obj: GraspObject
    world: CollisionWorld
    object_pose_world: np.ndarray = field(default_factory=lambda: np.eye(4))
    mu: np.ndarray | None = None
    scene: Any = None


@dataclass
class SearchState:
    """One legal hand state and everything energies may reuse.

    ``pose_object``: hand root pose in the object frame (4x4, m); ``dofs``/``joints``: DOF and
    joint values; ``vc``: virtual contact geometry (object frame); ``terms``: energy terms
    computed so far (e.g. ``"contact"``, ``"potential"`` in GraspIt units), memoised.
    """

    variables: np.ndarray
    pose_object: np.ndarray
    dofs: np.ndarray
    joints: np.ndarray
    vc: object
    context: PlanningContext
    terms: dict = field(default_factory=dict)

    @property
    def pose_world(self) -> np.ndarray:
        """Hand root pose in the world frame (4x4, m)."""
        return self.context.object_pose_world @ self.pose_object

    def term(self, name: str, fn) -> float:
        """Memoised energy term: ``fn(self)`` computed once per state."""
        v = self.terms.get(name)
        if v is None:
            v = float(fn(self))
            self.terms[name] = v
        return v
