"""GraspIt's best list: up to ``size`` lowest-energy distinct states.

A state enters when the list is not full and its energy is below ``max_energy`` (1e5), or
when it is better than the worst entry; duplicates (GraspIt's state distance
``max(d_t / rho, d_r) < dup``, ``rho`` the object's maximum radius in m) keep the lower
energy. Two forms with the same rule: :class:`BestList` (Python, states) and
:func:`best_offer` on a :class:`BestArrays` bundle (compiled chains).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import NamedTuple

import numba as nb
import numpy as np

from reachgrasp.grasping.search_state import SearchState

__all__ = ["BestEntry", "BestList", "BestArrays", "BestRule", "pose_distance", "best_offer",
           "copy_into"]


class BestRule(NamedTuple):
    """Duplicate scale ``rho`` (m), duplicate threshold ``dup`` and ``max_energy``."""

    rho: float
    dup: float
    max_energy: float


class BestArrays(NamedTuple):
    """A best list as arrays (entries sorted by energy): ``energy (n,)``, search
    ``variables (n, nv)``, hand ``pose (n, 4, 4)`` (object frame) and energy ``terms
    (n, nt)``."""

    energy: np.ndarray
    variables: np.ndarray
    pose: np.ndarray
    terms: np.ndarray


@nb.njit(cache=True, fastmath=True)
def pose_distance(T0, T1, rho):
    """GraspIt's state distance ``max(d_t / rho, d_r)`` between two 4x4 poses (``d_t`` in m,
    ``d_r`` the rotation angle over 2 pi)."""
    dx = T0[0, 3] - T1[0, 3]
    dy = T0[1, 3] - T1[1, 3]
    dz = T0[2, 3] - T1[2, 3]
    dt = np.sqrt(dx * dx + dy * dy + dz * dz) / rho
    tr = 0.0
    for a in range(3):
        for b in range(3):
            tr += T0[a, b] * T1[a, b]
    c = min(max((tr - 1.0) / 2.0, -1.0), 1.0)
    return max(dt, 0.5 * np.arccos(c) / np.pi)


@nb.njit(cache=True)
def _state_distances(P, T, rho):
    """:func:`pose_distance` from pose ``T`` to each of the poses ``P (n, 4, 4)``."""
    out = np.empty(P.shape[0])
    for i in range(P.shape[0]):
        out[i] = pose_distance(P[i], T, rho)
    return out


@dataclass
class BestEntry:
    energy: float
    state: SearchState


class BestList:
    """Up to ``size`` lowest-energy distinct states (GraspIt's duplicate rule)."""

    def __init__(self, size: int = 20, max_radius: float = 0.1, dup_threshold: float = 0.2,
                 max_energy: float = 1e5):
        self.size = int(size)
        self.rho = float(max_radius)
        self.dup = float(dup_threshold)
        self.max_energy = float(max_energy)
        self.entries: list[BestEntry] = []
        self._P = np.zeros((0, 4, 4))
        self._E = np.zeros(0)

    @property
    def rule(self) -> BestRule:
        return BestRule(self.rho, self.dup, self.max_energy)

    def distances(self, T: np.ndarray) -> np.ndarray:
        """GraspIt's state distance ``max(d_t, d_r)`` from pose ``T`` to every entry."""
        if not self.entries:
            return np.zeros(0)
        return _state_distances(self._P, np.ascontiguousarray(T, dtype=float), self.rho)

    def worst(self) -> float:
        return self.entries[-1].energy if self.entries else np.inf

    def consider(self, energy: float, state: SearchState) -> bool:
        """Offer an accepted state; returns True if it entered the list."""
        full = len(self.entries) >= self.size
        if (not full and energy >= self.max_energy) or (full and energy >= self.worst()):
            return False
        near = self.distances(state.pose_object) < self.dup
        if np.any(near & (self._E <= energy)):
            return False  # a duplicate at least as good is already listed
        keep = [e for e, n in zip(self.entries, near, strict=True) if not n]
        keep.append(BestEntry(float(energy), state))
        keep.sort(key=lambda e: e.energy)
        self.entries = keep[: self.size]
        self._refresh()
        return True

    def load(self, energies: list[float], states: list[SearchState]) -> None:
        """Replace the entries by ``states`` with ``energies`` (already sorted, distinct)."""
        self.entries = [BestEntry(e, s) for e, s in zip(energies, states, strict=True)]
        self._refresh()

    def _refresh(self) -> None:
        self._P = np.ascontiguousarray(
            np.array([e.state.pose_object for e in self.entries], dtype=float).reshape(-1, 4, 4))
        self._E = np.array([e.energy for e in self.entries])

    def merge(self, other: BestList) -> None:
        for e in other.entries:
            if len(self.entries) < self.size or e.energy < self.worst():
                self.consider(e.energy, e.state)


@nb.njit(cache=True)
def copy_into(dst, src):
    """``dst[:len(src)] = src`` for vectors, as a loop (no slice assignment without numba's
    reference counting)."""
    for i in range(src.shape[0]):
        dst[i] = src[i]


@nb.njit(cache=True)
def _put(best, dst, e, v, T, terms):
    """Entry ``dst`` of the array best list set to ``(e, v, T, terms)`` (element loops: the
    chain runs without reference counting, so no array slices are assigned)."""
    best.energy[dst] = e
    copy_into(best.variables[dst], v)
    for a in range(4):
        copy_into(best.pose[dst, a], T[a])
    copy_into(best.terms[dst], terms)


@nb.njit(cache=True)
def best_offer(best, n, rule, near, e, v, T, terms):
    """:meth:`BestList.consider` on ``best`` (a :class:`BestArrays` holding ``n`` entries,
    ``rule`` a :class:`BestRule`, ``near`` scratch flags); returns (n, entered)."""
    bE, bV, bT, bterms = best
    size = bE.shape[0]
    full = n >= size
    if (not full and e >= rule.max_energy) or (full and e >= bE[n - 1]):
        return n, False
    for i in range(n):
        near[i] = pose_distance(bT[i], T, rule.rho) < rule.dup
        if near[i] and bE[i] <= e:
            return n, False  # a duplicate at least as good is already listed
    k = 0
    for i in range(n):  # drop the (worse) duplicates, keep the order
        if near[i]:
            continue
        if k != i:
            _put(best, k, bE[i], bV[i], bT[i], bterms[i])
        k += 1
    if k == size:  # full: the worst entry (worse than e) falls off
        k -= 1
    pos = k
    while pos > 0 and bE[pos - 1] > e:  # after equal energies, as a stable sort
        _put(best, pos, bE[pos - 1], bV[pos - 1], bT[pos - 1], bterms[pos - 1])
        pos -= 1
    _put(best, pos, e, v, T, terms)
    return k + 1, True
