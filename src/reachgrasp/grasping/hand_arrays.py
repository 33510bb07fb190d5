"""A hand as typed arrays for the compiled kernels (immutable bundles, no string keys).

Everything is in link frames (metres, radians). Joints are in topological order (parents
before children); link 0 is the hand root. Collision samples of each link are contiguous and
grouped in small clusters (bounding spheres) for a two-level broadphase.
"""

from __future__ import annotations

from typing import NamedTuple

import numba as nb
import numpy as np

__all__ = ["HandJoints", "Coupling", "Posture", "LinkSamples", "VirtualContactArrays",
           "HandArrays", "pack_hand", "cluster_points", "coupled_joints", "JOINT_TYPES",
           "CLUSTER_CELL"]

#: joint type codes of :attr:`HandJoints.kind`
JOINT_TYPES = {"fixed": 0, "revolute": 1, "prismatic": 2}
CLUSTER_CELL = 0.02  # m: collision samples are grouped in cells of this size


class HandJoints(NamedTuple):
    """Per joint: ``kind (nj,)`` (:data:`JOINT_TYPES`), ``parent`` and ``child`` link
    indices, ``origin (nj, 4, 4)`` (child frame at zero motion in the parent frame) and unit
    ``axis (nj, 3)``."""

    kind: np.ndarray
    parent: np.ndarray
    child: np.ndarray
    origin: np.ndarray
    axis: np.ndarray


class Coupling(NamedTuple):
    """Joint value ``ratio * dofs[dof] + offset`` clamped to ``limits (nj, 2)``; ``dof``
    is -1 for joints driven by no DOF (value 0)."""

    dof: np.ndarray
    ratio: np.ndarray
    offset: np.ndarray
    limits: np.ndarray


class Posture(NamedTuple):
    """DOF values ``origin + E^T a`` from eigengrasp amplitudes ``a``, clamped to
    ``dof_limits (nd, 2)``; ``eigengrasps (ne, nd)`` are the unit rows ``E``."""

    eigengrasps: np.ndarray
    origin: np.ndarray
    dof_limits: np.ndarray


class LinkSamples(NamedTuple):
    """Collision samples: ``points (n, 3)`` in their link frames; link ``l`` owns clusters
    ``link_clusters[l]:link_clusters[l + 1]``, cluster ``c`` the points
    ``cluster_start[c]:cluster_start[c + 1]`` within ``cluster_radius[c]`` of
    ``cluster_center[c]``; each link's points lie within ``sphere_radius[l]`` of
    ``sphere_center[l]``."""

    points: np.ndarray
    link_clusters: np.ndarray
    cluster_start: np.ndarray
    cluster_center: np.ndarray
    cluster_radius: np.ndarray
    sphere_center: np.ndarray
    sphere_radius: np.ndarray


class VirtualContactArrays(NamedTuple):
    """Virtual contacts: owning ``link (nc,)``, ``point (nc, 3)`` and unit outward
    ``normal (nc, 3)`` in the link frame."""

    link: np.ndarray
    point: np.ndarray
    normal: np.ndarray


class HandArrays(NamedTuple):
    """Everything the kernels need of a hand; ``link_joint (nl,)`` is the joint whose child
    a link is (-1 for the root), ``points_start (nl + 1,)`` each link's first sample,
    ``dof_safe`` the coupling DOF with -1 replaced by 0 (for vectorised NumPy use)."""

    joints: HandJoints
    coupling: Coupling
    posture: Posture
    samples: LinkSamples
    contacts: VirtualContactArrays
    link_joint: np.ndarray
    points_start: np.ndarray
    dof_safe: np.ndarray


def cluster_points(P: np.ndarray) -> tuple[np.ndarray, list[np.ndarray], list[float], list[int]]:
    """Samples ``P (n, 3)`` sorted by cluster (cells of :data:`CLUSTER_CELL`), with each
    cluster's centre, radius and size. Idempotent: sorted input keeps its order."""
    if not len(P):
        return P, [], [], []
    key = np.floor((P - P.min(axis=0)) / CLUSTER_CELL).astype(np.int64)
    _, inv = np.unique(key, axis=0, return_inverse=True)
    inv = inv.ravel()
    order = np.argsort(inv, kind="stable")
    P = np.ascontiguousarray(P[order])
    inv = inv[order]
    centers, radii, sizes = [], [], []
    for c in range(inv.max() + 1):
        Q = P[inv == c]
        ctr = 0.5 * (Q.min(axis=0) + Q.max(axis=0))
        centers.append(ctr)
        radii.append(float(np.linalg.norm(Q - ctr, axis=1).max()) + 1e-4)
        sizes.append(len(Q))
    return P, centers, radii, sizes


def pack_hand(hand) -> HandArrays:
    """The :class:`HandArrays` of a :class:`~reachgrasp.grasping.hands.Hand` whose link
    points are already in cluster order (:func:`cluster_points`)."""
    nj = len(hand.joints)
    nl = len(hand.links)
    link_joint = -np.ones(nl, dtype=np.int64)
    for j, jt in enumerate(hand.joints):
        link_joint[jt.child] = j
    cl_start, cl_center, cl_radius, link_cl, counts = [0], [], [], [0], []
    for lk in hand.links:
        P, centers, radii, sizes = cluster_points(lk.points)
        if not np.array_equal(P, lk.points):
            raise ValueError(f"link {lk.name}: points are not in cluster order")
        for c, r, n in zip(centers, radii, sizes, strict=True):
            cl_center.append(c)
            cl_radius.append(r)
            cl_start.append(cl_start[-1] + n)
        link_cl.append(len(cl_center))
        counts.append(len(P))
    jdof = np.array([jt.dof for jt in hand.joints], dtype=np.int64)
    joints = HandJoints(
        np.array([JOINT_TYPES[jt.type] for jt in hand.joints], dtype=np.int64),
        np.array([jt.parent for jt in hand.joints], dtype=np.int64),
        np.array([jt.child for jt in hand.joints], dtype=np.int64),
        np.ascontiguousarray(np.array([jt.origin for jt in hand.joints]).reshape(nj, 4, 4)),
        np.ascontiguousarray(np.array([jt.axis for jt in hand.joints]).reshape(nj, 3)))
    coupling = Coupling(
        jdof, np.array([jt.ratio for jt in hand.joints], dtype=float),
        np.array([jt.offset for jt in hand.joints], dtype=float),
        np.array([jt.limits for jt in hand.joints], dtype=float).reshape(nj, 2))
    posture = Posture(hand.eigengrasps, hand.eg_origin, hand.dof_limits)
    samples = LinkSamples(
        np.ascontiguousarray(np.vstack([lk.points for lk in hand.links])),
        np.array(link_cl, dtype=np.int64), np.array(cl_start, dtype=np.int64),
        np.ascontiguousarray(np.array(cl_center, dtype=float).reshape(-1, 3)),
        np.array(cl_radius, dtype=float),
        np.ascontiguousarray(np.array([lk.sphere_center for lk in hand.links])),
        np.array([lk.sphere_radius for lk in hand.links], dtype=float))
    contacts = VirtualContactArrays(hand.vc_link, np.ascontiguousarray(hand.vc_point),
                                    np.ascontiguousarray(hand.vc_normal))
    start = np.concatenate([[0], np.cumsum(counts)]).astype(np.int64)
    return HandArrays(joints, coupling, posture, samples, contacts, link_joint, start,
                      np.maximum(jdof, 0))


@nb.njit(cache=True, fastmath=True)
def coupled_joints(dofs, coupling, out_q):
    """Joint values ``out_q`` from DOF values: ``ratio * dof + offset`` clamped to the joint
    limits, 0 for joints driven by no DOF (as :meth:`Hand.joint_values`)."""
    jdof, ratio, offset, jlim = coupling
    for j in range(jdof.shape[0]):
        if jdof[j] < 0:
            out_q[j] = 0.0
        else:
            x = ratio[j] * dofs[jdof[j]] + offset[j]
            out_q[j] = min(max(x, jlim[j, 0]), jlim[j, 1])
