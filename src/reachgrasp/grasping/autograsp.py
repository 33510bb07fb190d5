"""Autograsp (close the hand until every moving link touches) and the approach to contact.

Object frame, metres and radians, as :mod:`reachgrasp.grasping.world`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numba as nb
import numpy as np

from reachgrasp.grasping.contacts import CONTACT_TOL, Contact, real_contacts
from reachgrasp.grasping.hand_arrays import coupled_joints
from reachgrasp.grasping.world import (
    CollisionWorld,
    fk_links,
    hand_link_poses,
    is_legal,
    link_collides,
)

__all__ = ["AutograspResult", "autograsp", "autograsp_kernel", "approach_to_contact"]


@nb.njit(cache=True)
def _posture(d, stopped, q, coupling, out):
    """Joint values for DOFs ``d`` (couplings, clamped); stopped joints keep ``q``."""
    coupled_joints(d, coupling, out)
    for j in range(coupling.dof.shape[0]):
        if stopped[j]:
            out[j] = q[j]


@nb.njit(cache=True)
def _penetrating(T_hand, q, hand, world, poses, bad, memo, every):
    """Whether a link collides at joint values ``q``; with ``every``, per-link flags into
    ``bad`` (else it stops at the first colliding link).

    ``memo`` remembers each link's last pose and answer (``known`` flags, ``pose``,
    ``hit``): a link whose pose is bitwise unchanged (the palm, the links of stopped
    joints) keeps its answer, since :func:`link_collides` depends on that pose alone."""
    known, mpose, hit = memo
    fk_links(T_hand, q, hand.joints, poses)
    anyb = False
    for li in range(poses.shape[0]):
        same = known[li]
        if same:
            for a in range(3):
                for b in range(4):
                    if poses[li, a, b] != mpose[li, a, b]:
                        same = False
        if not same:
            hit[li] = link_collides(poses, li, hand.samples, world)
            known[li] = True
            for a in range(3):
                for b in range(4):
                    mpose[li, a, b] = poses[li, a, b]
        bad[li] = hit[li]
        anyb |= hit[li]
        if anyb and not every:
            return True
    return anyb


@nb.njit(cache=True, nogil=True)
def autograsp_kernel(T_hand, d, closing, dstep, hand, world, q):
    """Close the DOFs ``d`` (in place) along ``closing``; final joint values into ``q``
    (``hand`` a :class:`HandArrays`, ``world`` a :class:`WorldArrays`).

    See :func:`autograsp` for the rule (steps, 9 bisections, breakaway per link chain)."""
    coupling = hand.coupling
    dlim = hand.posture.dof_limits
    jdof = coupling.dof
    jparent = hand.joints.parent
    link_joint = hand.link_joint
    nj = jdof.shape[0]
    nd = d.shape[0]
    nl = hand.samples.sphere_radius.shape[0]
    stopped = np.empty(nj, dtype=np.bool_)
    for j in range(nj):
        stopped[j] = not (jdof[j] >= 0 and closing[jdof[j]] != 0)
    coupled_joints(d, coupling, q)
    d_new = np.empty(nd)
    dm = np.empty(nd)
    qt = np.empty(nj)
    qm = np.empty(nj)
    poses = np.empty((nl, 4, 4))
    bad = np.empty(nl, dtype=np.bool_)
    memo = (np.zeros(nl, dtype=np.bool_), np.empty((nl, 4, 4)), np.zeros(nl, dtype=np.bool_))
    live = np.empty(nd, dtype=np.bool_)
    for _ in range(400):
        if stopped.all():
            break
        # a DOF keeps advancing while any joint it drives still moves
        live[:] = False
        for j in range(nj):
            if jdof[j] >= 0 and not stopped[j]:
                live[jdof[j]] = True
        for i in range(nd):
            step = closing[i] * dstep[i] if live[i] else 0.0
            d_new[i] = min(max(d[i] + step, dlim[i, 0]), dlim[i, 1])
        _posture(d_new, stopped, q, coupling, qt)
        same = True
        for j in range(nj):  # np.allclose(qt, q, atol=1e-12)
            if abs(qt[j] - q[j]) > 1e-12 + 1e-5 * abs(q[j]):
                same = False
        if same:
            break
        if not _penetrating(T_hand, qt, hand, world, poses, bad, memo, False):
            q[:] = qt
            d[:] = d_new
            continue
        # bisect the fraction of this step that stays collision-free
        lo_t, hi_t = 0.0, 1.0
        for _ in range(9):
            mid = 0.5 * (lo_t + hi_t)
            for i in range(nd):
                dm[i] = d[i] + mid * (d_new[i] - d[i])
            _posture(dm, stopped, q, coupling, qm)
            if _penetrating(T_hand, qm, hand, world, poses, bad, memo, False):
                hi_t = mid
            else:
                lo_t = mid
        for i in range(nd):
            dm[i] = d[i] + hi_t * (d_new[i] - d[i])
            d[i] = d[i] + lo_t * (d_new[i] - d[i])
        _posture(d, stopped, q, coupling, qm)
        q[:] = qm
        _posture(dm, stopped, q, coupling, qm)
        if _penetrating(T_hand, qm, hand, world, poses, bad, memo, True):
            for li in range(nl):
                if bad[li]:
                    link = li
                    while link != 0:  # stop the joints from the root to this link
                        j = link_joint[link]
                        stopped[j] = True
                        link = jparent[j]
        else:  # numerical corner case: avoid stalling
            q[:] = qt
            d[:] = d_new


@dataclass
class AutograspResult:
    """Hand closed until each link touched: DOF and joint values, the real contacts, and the
    hand ``pose`` (4x4, object frame) after closing: the given pose, moved along the jaw
    axis when a centring DOF re-centred the hand on the object."""

    dofs: np.ndarray
    joints: np.ndarray
    contacts: list[Contact]
    pose: np.ndarray


def autograsp(hand, world: CollisionWorld, T_hand: np.ndarray, dofs: np.ndarray,
              step: float | None = None, contact_tol: float = CONTACT_TOL,
              max_points_per_link: int = 4) -> AutograspResult:
    """Close the DOFs along their ``closing`` directions until every moving link touches.

    Each DOF advances in steps; when a link would penetrate, the step is bisected and the
    still-moving joints on the chain to that link stop (breakaway: a blocked proximal link
    stops only its own joint, so the distal joint keeps closing). A centring DOF (one motor,
    two opposed jaws; :mod:`reachgrasp.grasping.hands`) then gets both jaws at their mean
    value and the hand moved along the jaw axis by half their difference: each jaw stays
    where it stopped in the object frame, the object is centred between them. Should the
    moved hand collide, the grasp has no contacts. Contacts are reported per touching link
    as up to ``max_points_per_link`` spread-out points of its contact patch.
    """
    d = np.clip(np.asarray(dofs, dtype=float).copy(), hand.dof_limits[:, 0], hand.dof_limits[:, 1])
    span = hand.dof_limits[:, 1] - hand.dof_limits[:, 0]
    dstep = span / 25.0 if step is None else np.full(hand.n_dofs, float(step))
    q = np.empty(len(hand.joints))
    T_hand = np.ascontiguousarray(T_hand, dtype=float)
    autograsp_kernel(T_hand, d, np.asarray(hand.dof_closing, float), np.asarray(dstep, float),
                     hand.arrays, world.arrays, q)
    T_out = T_hand.copy()
    for c in hand.centring:
        a, b = q[c.first], q[c.second]
        shift, mean = 0.5 * (a - b), 0.5 * (a + b)
        q[c.first] = q[c.second] = mean
        jt = hand.joints[c.first]
        d[c.dof] = np.clip((mean - jt.offset) / jt.ratio, *hand.dof_limits[c.dof])
        T_out[:3, 3] += T_out[:3, :3] @ (shift * c.axis)
    if hand.centring and not is_legal(hand, world, T_out, q):
        return AutograspResult(d, q, [], T_out)
    contacts = real_contacts(hand, world, hand_link_poses(hand, T_out, q), contact_tol,
                             max_points_per_link)
    return AutograspResult(d, q, contacts, T_out)


def approach_to_contact(hand, world: CollisionWorld, T_hand: np.ndarray, q: np.ndarray,
                        step: float = 0.004, max_distance: float = 0.04) -> tuple[np.ndarray,
                                                                                   float]:
    """Move the hand (joint values ``q`` held) along its approach direction in steps of
    ``step`` (m) while it stays collision-free, up to ``max_distance`` (m).

    Returns the last collision-free pose (4x4, the frame of ``T_hand``) and the distance
    moved (m; 0.0 and ``T_hand`` itself when the first step already collides).
    """
    T0 = np.asarray(T_hand, dtype=float)
    d = T0[:3, :3] @ hand.approach[:3, 2]
    best, moved = T0.copy(), 0.0
    for k in range(1, int(round(max_distance / step)) + 1):
        T = T0.copy()
        T[:3, 3] += d * (k * step)
        if not is_legal(hand, world, T, q):
            break
        best, moved = T, k * step
    return best, moved
