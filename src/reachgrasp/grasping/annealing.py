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

An energy with a compiled kernel (:meth:`Energy.kernel`) runs the whole chain in one compiled
call; any other energy runs the same loop in Python. Both draw from numba's generator in the
same order, so for equal energies they produce identical chains.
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
from reachgrasp.grasping.energies.base import ENERGY_FUNCTION_TYPE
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


@nb.njit(cache=True)
def uniform():
    """One uniform draw in [0, 1) from numba's generator (the acceptance test's)."""
    return np.random.random()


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


@nb.njit(cache=True)
def _fill(x, value):
    """``x[:] = value`` as a loop (no slice assignment without reference counting)."""
    for i in range(x.shape[0]):
        x[i] = value


@nb.njit(cache=True)
def _copy(dst, src):
    """``dst[:len(src)] = src`` for vectors, as a loop (same reason as :func:`_fill`)."""
    for i in range(src.shape[0]):
        dst[i] = src[i]


@nb.njit(cache=True, fastmath=True, _nrt=False)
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
    arrays) or ``-max_tries`` when every try collided.

    Compiled without numba's reference counting (``_nrt=False``): the step and every kernel it
    calls allocate nothing, and the chain avoids ~60 atomic reference-count updates per call
    (measured; they cost ~15% of a chain). numba refuses an allocation in a callee only when
    the callee is first compiled from here (it inherits the flag); one already compiled with
    reference counting for the same types is reused as it is, so the rule is kept by review.
    """
    for t in range(max_tries):
        if T > 0.0:
            _neighbour(cur, lo, hi, jump, circ, T, out_v)
        else:  # T <= 0: realise ``cur`` itself
            _copy(out_v, cur)
        pose_kernel(out_v, com, A_inv, out_T)
        posture_kernel(out_v, E, eg_origin, dlim, ratio, offset, jdof, jlim, out_dofs, out_q)
        fk_links(out_T, out_q, jtype, jparent, jchild, jorigin, jaxis, poses)
        if not hand_collides(poses, pts, link_cl, cl_start, cl_center, cl_radius, bs_c, bs_r,
                             g_lo, g_pitch, g_vals, g_grad, otype, oinv, oprm, tol):
            vc_geometry(poses, vc_link, vc_point, vc_normal, g_lo, g_pitch, g_vals, g_grad,
                        out_d, out_cos, out_p, out_n)
            return t + 1
    return -max_tries


@nb.njit(cache=True, fastmath=True)
def _pose_distance(T0, T1, rho):
    """GraspIt's state distance ``max(d_t / rho, d_r)`` between two 4x4 poses."""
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
    """:func:`_pose_distance` from pose ``T`` to each of the poses ``P (n, 4, 4)``."""
    out = np.empty(P.shape[0])
    for i in range(P.shape[0]):
        out[i] = _pose_distance(P[i], T, rho)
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


@dataclass
class ChainResult:
    """One annealing chain: best states, energy trace per step (current and best), counts;
    ``seconds`` is wall time, ``extras['cpu_seconds']`` the CPU time of the chain's thread."""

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


@nb.njit(cache=True)
def _put(bE, bV, bT, bterms, dst, e, v, T, terms):
    """Entry ``dst`` of the array best list set to ``(e, v, T, terms)`` (element loops: the
    chain runs without reference counting, so no array slices are assigned)."""
    bE[dst] = e
    _copy(bV[dst], v)
    for a in range(4):
        _copy(bT[dst, a], T[a])
    _copy(bterms[dst], terms)


@nb.njit(cache=True)
def _best_offer(bE, bV, bT, bterms, n, rho, dup, max_energy, near, e, v, T, terms):
    """:meth:`BestList.consider` on arrays holding ``n`` entries; returns (n, entered)."""
    size = bE.shape[0]
    full = n >= size
    if (not full and e >= max_energy) or (full and e >= bE[n - 1]):
        return n, False
    for i in range(n):
        near[i] = _pose_distance(bT[i], T, rho) < dup
        if near[i] and bE[i] <= e:
            return n, False  # a duplicate at least as good is already listed
    k = 0
    for i in range(n):  # drop the (worse) duplicates, keep the order
        if near[i]:
            continue
        if k != i:
            _put(bE, bV, bT, bterms, k, bE[i], bV[i], bT[i], bterms[i])
        k += 1
    if k == size:  # full: the worst entry (worse than e) falls off
        k -= 1
    pos = k
    while pos > 0 and bE[pos - 1] > e:  # after equal energies, as a stable sort
        _put(bE, bV, bT, bterms, pos, bE[pos - 1], bV[pos - 1], bT[pos - 1], bterms[pos - 1])
        pos -= 1
    _put(bE, bV, bT, bterms, pos, e, v, T, terms)
    return k + 1, True


@nb.njit(cache=True, nogil=True, _nrt=False)
def _chain_kernel(cur_v, steps, limit, t_nbrs, t_accs, err_adj, max_tries, lo, hi, jump, circ,
                  com, A_inv, E, eg_origin, dlim, ratio, offset, jdof, jlim, jtype, jparent,
                  jchild, jorigin, jaxis, pts, link_cl, cl_start, cl_center, cl_radius, bs_c,
                  bs_r, g_lo, g_pitch, g_vals, g_grad, otype, oinv, oprm, tol, vc_link,
                  vc_point, vc_normal, mu, efn, fp, tab, ip, rho, dup, max_energy, bE, bV, bT,
                  bterms, e_trace, b_trace, counts, final, seed, work):
    """The whole annealing chain compiled (same rules as the Python loop of :func:`run_chain`).

    Seeds numba's generator of the calling thread with ``seed`` first, and releases the GIL,
    so chains may run in parallel threads.

    ``counts`` receives done, attempts, failed, evaluations, best-list size; ``final`` the
    final state's variables followed by its energy. ``work`` holds the scratch arrays (two
    state-variable vectors, pose, DOFs, joints, link frames, virtual-contact distance, cosine,
    points and normals, energy terms, best-list flags): the chain allocates nothing and runs
    without numba's reference counting (``_nrt=False``), which saved ~90 atomic updates per
    step around the calls below (counted with gdb on 1,000 steps).
    """
    cur, v, T, dofs, q, poses, dist, cs, p, nrm, terms, near = work
    nv = cur_v.shape[0]
    np.random.seed(seed)
    _copy(cur, cur_v)
    _fill(terms, np.nan)
    r = propose(cur, lo, hi, jump, circ, 0.0, 1, com, A_inv, E, eg_origin, dlim, ratio, offset,
                jdof, jlim, jtype, jparent, jchild, jorigin, jaxis, pts, link_cl, cl_start,
                cl_center, cl_radius, bs_c, bs_r, g_lo, g_pitch, g_vals, g_grad, otype, oinv,
                oprm, tol, vc_link, vc_point, vc_normal, v, T, dofs, q, poses, dist, cs, p, nrm)
    cur_e = efn(fp, tab, ip, T, dofs, dist, cs, p, nrm, mu, terms) if r > 0 else np.inf
    best_e = np.inf
    n_best = 0
    done = 0
    attempts = 0
    failed = 0
    evals = 0
    while done < steps and attempts < limit:
        attempts += 1
        r = propose(cur, lo, hi, jump, circ, t_nbrs[done], max_tries, com, A_inv, E,
                    eg_origin, dlim, ratio, offset, jdof, jlim, jtype, jparent, jchild,
                    jorigin, jaxis, pts, link_cl, cl_start, cl_center, cl_radius, bs_c, bs_r,
                    g_lo, g_pitch, g_vals, g_grad, otype, oinv, oprm, tol, vc_link, vc_point,
                    vc_normal, v, T, dofs, q, poses, dist, cs, p, nrm)
        evals += abs(r)
        if r < 0:
            failed += 1
            continue
        _fill(terms, np.nan)
        e_new = efn(fp, tab, ip, T, dofs, dist, cs, p, nrm, mu, terms)
        if e_new < cur_e:
            accept = True
        else:
            x = (cur_e - e_new) * err_adj / t_accs[done]
            accept = (np.exp(x) if x > -745.0 else 0.0) > np.random.random()
        if accept:
            cur, v = v, cur
            cur_e = e_new
            n_best, entered = _best_offer(bE, bV, bT, bterms, n_best, rho, dup, max_energy,
                                          near, e_new, cur, T, terms)
            if entered and e_new < best_e:
                best_e = e_new
        e_trace[done] = cur_e
        b_trace[done] = best_e
        done += 1  # k = K0 + done advances only here
    counts[0] = done
    counts[1] = attempts
    counts[2] = failed
    counts[3] = evals
    counts[4] = n_best
    _copy(final, cur)
    final[nv] = cur_e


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

    def fresh():
        return (np.empty(nv), np.empty((4, 4)), np.empty(nd), np.empty(nj), np.empty((nl, 4, 4)),
                np.empty(nc), np.empty(nc), np.empty((nc, 3)), np.empty((nc, 3)))

    def make_state(buf):
        v, T, d, q, _, dist, cs, p, n = buf
        return SearchState(v, T, d, q, VirtualContactGeometry(dist, cs, p, n, mu), context)

    # initial state: the given start or the space default (GraspIt starts from the hand's pose)
    cur_v = np.array(space.default if start is None else start, dtype=float)
    geo = (com, A_inv, hand.eigengrasps, hand.eg_origin, hand.dof_limits, A["ratio"],
           A["offset"], A["jdof"], A["jlim"], A["jtype"], A["jparent"], A["jchild"],
           A["jorigin"], A["jaxis"], A["pts"], A["link_cl"], A["cl_start"], A["cl_center"],
           A["cl_radius"], A["bs_center"], A["bs_radius"], g.lo, g.pitch, g.values, g.grad,
           otype, oinv, oprm, world.collision_tol, A["vc_link"], A["vc_point"], A["vc_normal"])
    ks = schedule.k0 + np.arange(steps + 1, dtype=float)
    t_nbrs = schedule.t0 * np.exp(-schedule.yc * ks ** (1.0 / schedule.ydims)) * schedule.nbr_adj
    t_accs = schedule.t0 * np.exp(-schedule.hc * ks ** (1.0 / schedule.hdims))
    limit = 3 * steps + 100 if max_attempts is None else int(max_attempts)

    def realise(v):
        """The legal state of variables ``v`` (None if it collides)."""
        buf = fresh()
        if propose(np.ascontiguousarray(v, float), lo, hi, jump, circ, 0.0, 1, *geo, *buf) < 0:
            return None
        return make_state(buf)

    kern = energy.kernel()
    t0 = time.perf_counter()
    c0 = time.thread_time()
    if kern is not None:
        nt = len(kern.terms)
        bE = np.empty(best_size)
        bV = np.empty((best_size, nv))
        bT = np.empty((best_size, 4, 4))
        bterms = np.empty((best_size, nt))
        e_trace = np.empty(steps)
        b_trace = np.empty(steps)
        counts = np.zeros(5, dtype=np.int64)
        final = np.empty(nv + 1)
        best = BestList(best_size, obj.max_radius)
        args = (cur_v, int(steps), int(limit), t_nbrs, t_accs, float(schedule.err_adj),
                int(max_tries), lo, hi, jump, circ, *geo, mu, kern.fn, kern.fp, kern.tab,
                kern.ip, best.rho, best.dup, best.max_energy, bE, bV, bT, bterms, e_trace,
                b_trace, counts, final, int(seed) % (2**32),
                (np.empty(nv), *fresh(), np.empty(nt), np.empty(best_size, dtype=np.bool_)))
        _compiled_chain(args, kern.fn)(*args)
        done, attempts, failed, evals, n_best = (int(c) for c in counts)
        states = []
        for i in range(n_best):
            st = realise(bV[i])
            st.terms = {k: float(x) for k, x in zip(kern.terms, bterms[i], strict=True)
                        if np.isfinite(x)}
            states.append(st)
        best.load([float(e) for e in bE[:n_best]], states)
        cur_e = float(final[nv])
        cur_state = realise(final[:nv])
        e_trace, b_trace = e_trace[:done], b_trace[:done]
    else:
        seed_numba(int(seed) % (2**32))
        best, e_trace, b_trace, done, attempts, failed, evals, cur_e, cur_state = _python_chain(
            context, energy, space, steps, max_tries, best_size, cur_v, geo, fresh, make_state,
            t_nbrs.tolist(), t_accs.tolist(), float(schedule.err_adj), limit)
    seconds = time.perf_counter() - t0
    cpu = time.thread_time() - c0
    return ChainResult(best, e_trace, b_trace, done, attempts, failed, evals, seconds,
                       int(seed), {"final_state": cur_state, "final_energy": cur_e,
                                   "cpu_seconds": cpu, "compiled": kern is not None})


_CHAIN_ENTRIES: dict = {}


def _compiled_chain(args, efn):
    """The compiled chain's entry point for these argument types, the energy function
    ``efn`` typed as a function pointer (one cached compilation serves every energy)."""
    sig = tuple(ENERGY_FUNCTION_TYPE if a is efn else nb.typeof(a) for a in args)
    ep = _CHAIN_ENTRIES.get(sig)
    if ep is None:
        ep = _CHAIN_ENTRIES[sig] = _chain_kernel.compile(sig)
    return ep


def _python_chain(context, energy, space, steps, max_tries, best_size, cur_v, geo, fresh,
                  make_state, t_nbrs, t_accs, err_adj, limit):
    """The annealing loop in Python, for energies without a compiled kernel."""
    lo, hi, jump, circ = space.lo, space.hi, space.max_jump, space.circular
    buf = fresh()
    r = propose(cur_v, lo, hi, jump, circ, 0.0, 1, *geo, *buf)  # realise the start itself
    cur_state = make_state(buf)
    cur_e = float(energy.evaluate(cur_state)) if r > 0 else np.inf
    best = BestList(best_size, context.obj.max_radius)
    e_trace = np.empty(steps)
    b_trace = np.empty(steps)
    done = attempts = failed = evals = 0
    best_e = np.inf
    kept = True  # the start state holds the first buffer
    rand = uniform  # numba's stream, as the compiled chain: both loops draw the same numbers
    exp = math.exp
    while done < steps and attempts < limit:
        attempts += 1
        if kept:
            buf = fresh()
            kept = False
        r = propose(cur_v, lo, hi, jump, circ, t_nbrs[done], max_tries, *geo, *buf)
        evals += abs(r)
        if r < 0:
            failed += 1
            continue
        state = make_state(buf)
        e_new = float(energy.evaluate(state))
        if e_new < cur_e:
            accept = True
        else:
            x = (cur_e - e_new) * err_adj / t_accs[done]
            accept = (exp(x) if x > -745.0 else 0.0) > rand()
        if accept:
            cur_v, cur_e, cur_state = buf[0], e_new, state
            kept = True
            if best.consider(e_new, state) and e_new < best_e:
                best_e = e_new
        e_trace[done] = cur_e
        b_trace[done] = best_e
        done += 1  # k = K0 + done advances only here
    return (best, e_trace[:done], b_trace[:done], done, attempts, failed, evals, cur_e,
            cur_state)
