"""GraspIt's simulated annealing (Ingber's very fast re-annealing) over hand states.

* Temperature ``T(k) = T0 exp(-c k^(1/d))``; the neighbour temperature uses (YC, YDIMS) times
  NBR_ADJ, the acceptance temperature (HC, HDIMS). ``k`` starts at K0.
* Neighbour: every variable moves by ``y * max_jump`` with ``y`` from Ingber's distribution at
  the neighbour temperature, resampled until inside its bounds (circular ones wrap once).
* Up to ``max_tries`` (11) neighbours are drawn; the first legal (collision-free) one is the
  candidate. If all collide the step fails and ``k`` does not advance.
* Acceptance: always if better, else with ``exp((E_old - E_new) * ERR_ADJ / T_h)``.
* Best list: up to 20 accepted states with ``E < 1e5`` (list not full) or better than the
  worst; duplicates (``max(d_t, d_r) < 0.2``) keep the lower energy.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field

import numba as nb
import numpy as np

from reachgrasp.errors import InputError
from reachgrasp.grasping.contacts import (
    VirtualContactGeometry,
    fk_links,
    hand_collides,
    hand_mu,
    vc_geometry,
)
from reachgrasp.grasping.search_state import (
    PlanningContext,
    SearchSpace,
    SearchState,
    pose_kernel,
    posture_kernel,
)
from reachgrasp.transforms import invert

__all__ = ["AnnealingSchedule", "ANNEAL_DEFAULT", "ANNEAL_STRICT", "ANNEAL_ONLINE",
           "SCHEDULES", "BestList", "ChainResult", "run_chain", "ingber_sample", "seed_numba"]


@dataclass(frozen=True)
class AnnealingSchedule:
    """GraspIt annealing parameters (YC, HC, YDIMS, HDIMS, NBR_ADJ, ERR_ADJ, T0, K0)."""

    yc: float = 7.0
    hc: float = 7.0
    ydims: float = 8.0
    hdims: float = 8.0
    nbr_adj: float = 1.0
    err_adj: float = 1e-6
    t0: float = 1e6
    k0: int = 30000

    def neighbour_temperature(self, k: float) -> float:
        return self.t0 * np.exp(-self.yc * k ** (1.0 / self.ydims)) * self.nbr_adj

    def acceptance_temperature(self, k: float) -> float:
        return self.t0 * np.exp(-self.hc * k ** (1.0 / self.hdims))


ANNEAL_DEFAULT = AnnealingSchedule()
ANNEAL_STRICT = AnnealingSchedule(0.72, 0.22, 2, 2, 1.0, 1.0, 10.0, 0)
ANNEAL_ONLINE = AnnealingSchedule(0.24, 0.54, 2, 3, 1.0, 1e-2, 10.0, 100)
SCHEDULES = {"default": ANNEAL_DEFAULT, "strict": ANNEAL_STRICT, "online": ANNEAL_ONLINE}


@nb.njit(cache=True)
def seed_numba(seed):
    """Seed numba's internal generator (used by the neighbour kernel)."""
    np.random.seed(seed)


@nb.njit(cache=True, fastmath=True)
def _ingber(T):
    u = np.random.random()
    y = T * ((1.0 + 1.0 / T) ** abs(2.0 * u - 1.0) - 1.0)
    return -y if u < 0.5 else y


@nb.njit(cache=True)
def ingber_sample(T, n):
    """``n`` draws of Ingber's neighbour distribution at temperature ``T`` (in [-1, 1])."""
    out = np.empty(n)
    for i in range(n):
        out[i] = _ingber(T)
    return out


@nb.njit(cache=True, fastmath=True)
def _neighbour(cur, lo, hi, jump, circ, T, out):
    for i in range(cur.shape[0]):
        v = cur[i]
        for _ in range(1000):
            v = cur[i] + _ingber(T) * jump[i]
            if circ[i]:
                if v > hi[i]:
                    v -= hi[i] - lo[i]
                elif v < lo[i]:
                    v += hi[i] - lo[i]
            if lo[i] <= v <= hi[i]:
                break
        out[i] = min(max(v, lo[i]), hi[i])


@nb.njit(cache=True, fastmath=True)
def propose(cur, lo, hi, jump, circ, T, max_tries, com, A_inv,
            E, eg_origin, dlim, ratio, offset, jdof, jlim,
            jtype, jparent, jchild, jorigin, jaxis,
            pts, link_cl, cl_start, cl_center, cl_radius, bs_c, bs_r,
            g_lo, g_pitch, g_vals, g_grad,
            otype, oinv, oprm, tol, vc_link, vc_point, vc_normal,
            out_v, out_T, out_dofs, out_q, poses, out_d, out_cos, out_p, out_n):
    """Draw up to ``max_tries`` neighbours (``T <= 0``: ``cur`` itself); return the 1-based
    try of the first legal one
    (its variables, pose, DOFs, joints and virtual-contact geometry in the ``out_*``
    arrays) or ``-max_tries`` when every try collided."""
    for t in range(max_tries):
        if T > 0.0:
            _neighbour(cur, lo, hi, jump, circ, T, out_v)
        else:  # T <= 0: realise ``cur`` itself
            out_v[:] = cur
        pose_kernel(out_v, com, A_inv, out_T)
        posture_kernel(out_v, E, eg_origin, dlim, ratio, offset, jdof, jlim, out_dofs, out_q)
        fk_links(out_T, out_q, jtype, jparent, jchild, jorigin, jaxis, poses)
        if not hand_collides(poses, pts, link_cl, cl_start, cl_center, cl_radius, bs_c, bs_r,
                             g_lo, g_pitch, g_vals, g_grad, otype, oinv, oprm, tol):
            vc_geometry(poses, vc_link, vc_point, vc_normal, g_lo, g_pitch, g_vals, g_grad,
                        out_d, out_cos, out_p, out_n)
            return t + 1
    return -max_tries


@nb.njit(cache=True)
def _state_distances(t, R, T, rho):
    n = t.shape[0]
    out = np.empty(n)
    for i in range(n):
        dx = t[i, 0] - T[0, 3]
        dy = t[i, 1] - T[1, 3]
        dz = t[i, 2] - T[2, 3]
        dt = np.sqrt(dx * dx + dy * dy + dz * dz) / rho
        tr = 0.0
        for a in range(3):
            for b in range(3):
                tr += R[i, a, b] * T[a, b]
        c = min(max((tr - 1.0) / 2.0, -1.0), 1.0)
        dr = 0.5 * np.arccos(c) / np.pi
        out[i] = max(dt, dr)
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
        self._t = np.zeros((0, 3))
        self._R = np.zeros((0, 3, 3))
        self._E = np.zeros(0)

    def distances(self, T: np.ndarray) -> np.ndarray:
        """GraspIt's state distance ``max(d_t, d_r)`` from pose ``T`` to every entry."""
        if not self.entries:
            return np.zeros(0)
        return _state_distances(self._t, self._R, np.asarray(T, dtype=float), self.rho)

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
        self._t = np.ascontiguousarray(
            np.array([e.state.pose_object[:3, 3] for e in self.entries]).reshape(-1, 3))
        self._R = np.ascontiguousarray(
            np.array([e.state.pose_object[:3, :3] for e in self.entries]).reshape(-1, 3, 3))
        self._E = np.array([e.energy for e in self.entries])
        return True

    def merge(self, other: BestList) -> None:
        for e in other.entries:
            if len(self.entries) < self.size or e.energy < self.worst():
                self.consider(e.energy, e.state)


@dataclass
class ChainResult:
    """One annealing chain: best states, energy trace per step (current and best), counts;
    ``seconds`` is wall time, ``extras['cpu_seconds']`` the process CPU time."""

    best: BestList
    energy_trace: np.ndarray
    best_trace: np.ndarray
    steps: int
    attempts: int
    failed_steps: int
    evaluations: int
    seconds: float
    seed: int
    extras: dict = field(default_factory=dict)


def run_chain(context: PlanningContext, energy, space: SearchSpace, steps: int,
              schedule: AnnealingSchedule = ANNEAL_DEFAULT, seed: int = 0,
              max_tries: int = 11, best_size: int = 20, start: np.ndarray | None = None,
              max_attempts: int | None = None) -> ChainResult:
    """Run one annealing chain of ``steps`` successful steps (k advances) from ``start``.

    ``max_attempts`` (default 3 x steps) bounds the total steps including failed ones.
    """
    if steps < 0:
        raise InputError("steps must be non-negative")
    hand, obj, world = context.hand, context.obj, context.world
    A = hand.arrays
    g = obj.sdf
    otype, oinv, oprm = world.prims
    com = np.asarray(obj.center_of_mass, float)
    A_inv = invert(hand.approach)
    lo, hi, jump, circ = space.lo, space.hi, space.max_jump, space.circular
    nv = space.size
    nj = len(hand.joints)
    nd = hand.n_dofs
    nl = len(hand.links)
    nc = len(hand.vc_link)
    mu = context.mu if context.mu is not None else hand_mu(hand, obj)
    energy.bind(context)
    seed_numba(int(seed) % (2**32))

    def fresh():
        return (np.empty(nv), np.empty((4, 4)), np.empty(nd), np.empty(nj), np.empty((nl, 4, 4)),
                np.empty(nc), np.empty(nc), np.empty((nc, 3)), np.empty((nc, 3)))

    def make_state(buf):
        v, T, d, q, _, dist, cs, p, n = buf
        return SearchState(v, T, d, q, VirtualContactGeometry(dist, cs, p, n, mu), context)

    # initial state: the given start or the space default (GraspIt starts from the hand's pose)
    cur_v = np.array(space.default if start is None else start, dtype=float)
    buf = fresh()
    geo = (com, A_inv, hand.eigengrasps, hand.eg_origin, hand.dof_limits, A["ratio"],
           A["offset"], A["jdof"], A["jlim"], A["jtype"], A["jparent"], A["jchild"],
           A["jorigin"], A["jaxis"], A["pts"], A["link_cl"], A["cl_start"], A["cl_center"],
           A["cl_radius"], A["bs_center"], A["bs_radius"], g.lo, g.pitch, g.values, g.grad,
           otype, oinv, oprm, world.collision_tol, A["vc_link"], A["vc_point"], A["vc_normal"])
    # realise the start itself (temperature 0 means "no move")
    r = propose(cur_v, lo, hi, jump, circ, 0.0, 1, *geo, *buf)
    cur_state = make_state(buf)
    cur_e = float(energy.evaluate(cur_state)) if r > 0 else np.inf
    best = BestList(best_size, obj.max_radius)
    e_trace = np.empty(steps)
    b_trace = np.empty(steps)
    done = attempts = failed = evals = 0
    limit = 3 * steps + 100 if max_attempts is None else int(max_attempts)
    best_e = np.inf
    kept = True  # the start state holds the first buffer
    t0 = time.perf_counter()
    c0 = time.process_time()
    rand = np.random.default_rng(seed).random
    # temperatures of every k this chain can reach (k advances only on successful steps)
    ks = schedule.k0 + np.arange(steps + 1, dtype=float)
    t_nbrs = (schedule.t0 * np.exp(-schedule.yc * ks ** (1.0 / schedule.ydims))
              * schedule.nbr_adj).tolist()
    t_accs = (schedule.t0 * np.exp(-schedule.hc * ks ** (1.0 / schedule.hdims))).tolist()
    err_adj = float(schedule.err_adj)
    exp = math.exp
    while done < steps and attempts < limit:
        attempts += 1
        t_nbr = t_nbrs[done]
        t_acc = t_accs[done]
        if kept:
            buf = fresh()
            kept = False
        r = propose(cur_v, lo, hi, jump, circ, t_nbr, max_tries, *geo, *buf)
        evals += abs(r)
        if r < 0:
            failed += 1
            continue
        state = make_state(buf)
        e_new = float(energy.evaluate(state))
        if e_new < cur_e:
            accept = True
        else:
            x = (cur_e - e_new) * err_adj / t_acc
            accept = (exp(x) if x > -745.0 else 0.0) > rand()
        if accept:
            cur_v, cur_e, cur_state = buf[0], e_new, state
            kept = True
            if best.consider(e_new, state) and e_new < best_e:
                best_e = e_new
        e_trace[done] = cur_e
        b_trace[done] = best_e
        done += 1  # k = K0 + done advances only here
    seconds = time.perf_counter() - t0
    cpu = time.process_time() - c0
    return ChainResult(best, e_trace[:done], b_trace[:done], done, attempts, failed, evals,
                       seconds, int(seed), {"final_state": cur_state, "final_energy": cur_e,
                                            "cpu_seconds": cpu})
