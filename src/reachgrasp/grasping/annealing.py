"""GraspIt's simulated annealing over hand states (one chain).

* Neighbour: every variable moves by ``y * max_jump`` with ``y`` from Ingber's distribution at
  the neighbour temperature, resampled until inside its bounds (circular ones wrap once).
* Up to ``max_tries`` (11) neighbours are drawn; the first legal (collision-free) one is the
  candidate. If all collide the step fails and ``k`` does not advance.
* Acceptance: always if better, else with ``exp((E_old - E_new) * ERR_ADJ / T_h)``.
* Accepted states are offered to the best list (:mod:`reachgrasp.grasping.best_list`).

Schedule and temperatures: :mod:`reachgrasp.grasping.schedule`. An energy with a compiled
kernel (:meth:`Energy.kernel`) runs the whole chain in one compiled call; any other energy
runs the same loop in Python. Both draw from numba's generator in the same order, so for
equal energies they produce identical chains.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass
from enum import IntEnum
from typing import NamedTuple

import numba as nb
import numpy as np

from reachgrasp.errors import InputError
from reachgrasp.grasping.best_list import BestArrays, BestList, best_offer, copy_into
from reachgrasp.grasping.contacts import VirtualContactGeometry, hand_mu, vc_geometry
from reachgrasp.grasping.energies.base import ENERGY_FUNCTION_TYPE
from reachgrasp.grasping.schedule import ANNEAL_DEFAULT, AnnealingSchedule
from reachgrasp.grasping.search_state import (
    PlanningContext,
    SearchSpace,
    SearchState,
    pose_kernel,
    posture_kernel,
)
from reachgrasp.grasping.world import fk_links, hand_collides
from reachgrasp.jit import njit_nrt_free
from reachgrasp.transforms import invert

__all__ = ["SearchBounds", "PoseFrame", "StateBuffers", "ChainWork", "ChainTrace",
           "ChainResult", "run_chain", "ingber_sample", "seed_numba", "propose"]


class SearchBounds(NamedTuple):
    """Per search variable: bounds ``lo``, ``hi``, ``jump`` (maximum move) and ``circ``
    (wraps around)."""

    lo: np.ndarray
    hi: np.ndarray
    jump: np.ndarray
    circ: np.ndarray


class PoseFrame(NamedTuple):
    """What maps search variables to a hand pose: the object's centre of mass ``com (3,)``
    (m, object frame) and the inverse ``approach_inv (4, 4)`` of the hand's approach frame."""

    com: np.ndarray
    approach_inv: np.ndarray


class StateBuffers(NamedTuple):
    """One realised state beside its variables: hand pose ``T (4, 4)`` (object frame),
    ``dofs``, ``joints``, link ``poses (nl, 4, 4)`` and the virtual contacts' ``distance``,
    ``cos``, ``points (nc, 3)`` and ``normals (nc, 3)``."""

    T: np.ndarray
    dofs: np.ndarray
    joints: np.ndarray
    poses: np.ndarray
    distance: np.ndarray
    cos: np.ndarray
    points: np.ndarray
    normals: np.ndarray


class ChainWork(NamedTuple):
    """Scratch of the compiled chain: current and candidate variables ``cur``, ``v``, the
    candidate's :class:`StateBuffers`, energy ``terms`` and best-list flags ``near``."""

    cur: np.ndarray
    v: np.ndarray
    state: StateBuffers
    terms: np.ndarray
    near: np.ndarray


class Count(IntEnum):
    """Slots of :attr:`ChainTrace.counts`."""

    DONE = 0
    ATTEMPTS = 1
    FAILED = 2
    EVALUATIONS = 3
    BEST = 4


#: the chains read their stop flag once per this many attempts (a power of two)
STOP_EVERY = 1024


class ChainTrace(NamedTuple):
    """Outputs of the compiled chain: per step the ``current`` and ``best`` energy,
    ``counts (5,)`` (:class:`Count`), and the final state's ``final_v`` and ``final_e (1,)``;
    ``stop (1,)`` is an input another thread may set non-zero to end the chain early (read
    every :data:`STOP_EVERY` attempts; :class:`reachgrasp.cancel.CancelToken`)."""

    current: np.ndarray
    best: np.ndarray
    counts: np.ndarray
    final_v: np.ndarray
    final_e: np.ndarray
    stop: np.ndarray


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
def _neighbour(cur, bounds, T, out):
    lo, hi, jump, circ = bounds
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


@njit_nrt_free(cache=True, fastmath=True)
def propose(cur, bounds, T, max_tries, frame, hand, world, out_v, out):
    """Draw up to ``max_tries`` neighbours of ``cur`` (``T <= 0``: ``cur`` itself); return the
    1-based try of the first legal one (its variables in ``out_v``, its state in ``out``, a
    :class:`StateBuffers`) or ``-max_tries`` when every try collided. ``hand`` is a
    :class:`HandArrays`, ``world`` a :class:`WorldArrays`.

    Compiled without numba's reference counting (``_nrt=False``): the step and every kernel it
    calls allocate nothing. numba refuses an allocation in a callee only when the callee is
    first compiled from here (it inherits the flag); one already compiled with reference
    counting for the same types is reused as it is, so the rule is kept by review.
    """
    for t in range(max_tries):
        if T > 0.0:
            _neighbour(cur, bounds, T, out_v)
        else:  # T <= 0: realise ``cur`` itself
            copy_into(out_v, cur)
        pose_kernel(out_v, frame.com, frame.approach_inv, out.T)
        posture_kernel(out_v, hand.posture, hand.coupling, out.dofs, out.joints)
        fk_links(out.T, out.joints, hand.joints, out.poses)
        if not hand_collides(out.poses, hand.samples, world):
            vc_geometry(out.poses, hand.contacts, world.grid, out.distance, out.cos,
                        out.points, out.normals)
            return t + 1
    return -max_tries


@njit_nrt_free(cache=True, nogil=True)
def _chain_kernel(cur_v, steps, limit, temps, max_tries, bounds, frame, hand, world, mu, efn,
                  edata, rule, best, trace, seed, work):
    """The whole annealing chain compiled (same rules as the Python loop of :func:`run_chain`).

    Seeds numba's generator of the calling thread with ``seed`` first, and releases the GIL,
    so chains may run in parallel threads. ``temps`` are the :class:`Temperatures`, ``efn``
    the energy kernel and ``edata`` its :class:`EnergyData`, ``rule`` and ``best`` the best
    list's :class:`BestRule` and :class:`BestArrays`, ``trace`` a :class:`ChainTrace` to fill
    and ``work`` a :class:`ChainWork`: the chain allocates nothing and runs without numba's
    reference counting (``_nrt=False``).
    """
    cur, v, st, terms, near = work
    fp, tab, ip = edata
    t_nbrs, t_accs, err_adj = temps
    np.random.seed(seed)
    copy_into(cur, cur_v)
    _fill(terms, np.nan)
    r = propose(cur, bounds, 0.0, 1, frame, hand, world, v, st)
    cur_e = np.inf
    if r > 0:
        cur_e = efn(fp, tab, ip, st.T, st.dofs, st.distance, st.cos, st.points, st.normals, mu,
                    terms)
    best_e = np.inf
    n_best = 0
    done = 0
    attempts = 0
    failed = 0
    evals = 0
    while done < steps and attempts < limit:
        if (attempts & (STOP_EVERY - 1)) == 0 and trace.stop[0] != 0:
            break
        attempts += 1
        r = propose(cur, bounds, t_nbrs[done], max_tries, frame, hand, world, v, st)
        evals += abs(r)
        if r < 0:
            failed += 1
            continue
        _fill(terms, np.nan)
        e_new = efn(fp, tab, ip, st.T, st.dofs, st.distance, st.cos, st.points, st.normals, mu,
                    terms)
        if e_new < cur_e:
            accept = True
        else:
            x = (cur_e - e_new) * err_adj / t_accs[done]
            accept = (np.exp(x) if x > -745.0 else 0.0) > np.random.random()
        if accept:
            cur, v = v, cur
            cur_e = e_new
            n_best, entered = best_offer(best, n_best, rule, near, e_new, cur, st.T, terms)
            if entered and e_new < best_e:
                best_e = e_new
        trace.current[done] = cur_e
        trace.best[done] = best_e
        done += 1  # k = K0 + done advances only here
    trace.counts[Count.DONE] = done
    trace.counts[Count.ATTEMPTS] = attempts
    trace.counts[Count.FAILED] = failed
    trace.counts[Count.EVALUATIONS] = evals
    trace.counts[Count.BEST] = n_best
    copy_into(trace.final_v, cur)
    trace.final_e[0] = cur_e


@dataclass
class ChainResult:
    """One annealing chain: best states, energy trace per step (current and best), counts.

    ``seconds`` is wall time, ``cpu_seconds`` the CPU time of the chain's thread;
    ``final_state``/``final_energy`` the chain's last state; ``compiled`` whether the
    compiled chain ran.
    """

    best: BestList
    energy_trace: np.ndarray
    best_trace: np.ndarray
    steps: int
    attempts: int
    failed_steps: int
    evaluations: int
    seconds: float
    seed: int
    cpu_seconds: float = 0.0
    final_state: SearchState | None = None
    final_energy: float = float("inf")
    compiled: bool = False


def _state_buffers(nd: int, nj: int, nl: int, nc: int) -> StateBuffers:
    return StateBuffers(np.empty((4, 4)), np.empty(nd), np.empty(nj), np.empty((nl, 4, 4)),
                        np.empty(nc), np.empty(nc), np.empty((nc, 3)), np.empty((nc, 3)))


def run_chain(context: PlanningContext, energy, space: SearchSpace, steps: int,
              schedule: AnnealingSchedule = ANNEAL_DEFAULT, seed: int = 0,
              max_tries: int = 11, best_size: int = 20, start: np.ndarray | None = None,
              max_attempts: int | None = None, stop: np.ndarray | None = None
              ) -> ChainResult:
    """Run one annealing chain of ``steps`` successful steps (k advances) from ``start``.

    ``max_attempts`` (default 3 x steps + 100) bounds the total steps including failed ones.
    ``stop`` (int64 ``(1,)``, e.g. a :class:`~reachgrasp.cancel.CancelToken`'s flag) ends the
    chain early once another thread sets it non-zero (fewer ``steps`` done).
    """
    if steps < 0:
        raise InputError("steps must be non-negative")
    hand, obj, world = context.hand, context.obj, context.world
    bounds = SearchBounds(space.lo, space.hi, space.max_jump, space.circular)
    frame = PoseFrame(np.asarray(obj.center_of_mass, float), invert(hand.approach))
    nv = space.size
    sizes = (hand.n_dofs, len(hand.joints), len(hand.links), len(hand.vc_link))
    mu = context.mu if context.mu is not None else hand_mu(hand, obj)
    energy.bind(context)

    def make_state(v, buf: StateBuffers) -> SearchState:
        vc = VirtualContactGeometry(buf.distance, buf.cos, buf.points, buf.normals, mu)
        return SearchState(v, buf.T, buf.dofs, buf.joints, vc, context)

    def realise(v):
        """The legal state of variables ``v`` (None if it collides)."""
        out_v, buf = np.empty(nv), _state_buffers(*sizes)
        if propose(np.ascontiguousarray(v, float), bounds, 0.0, 1, frame, hand.arrays,
                   world.arrays, out_v, buf) < 0:
            return None
        return make_state(out_v, buf)

    # initial state: the given start or the space default (GraspIt starts from the hand's pose)
    cur_v = np.array(space.default if start is None else start, dtype=float)
    temps = schedule.temperatures(steps)
    limit = 3 * steps + 100 if max_attempts is None else int(max_attempts)
    stop = np.zeros(1, dtype=np.int64) if stop is None else stop
    kern = energy.kernel()
    t0 = time.perf_counter()
    c0 = time.thread_time()
    best = BestList(best_size, obj.max_radius)
    if kern is not None:
        nt = len(kern.terms)
        arrays = BestArrays(np.empty(best_size), np.empty((best_size, nv)),
                            np.empty((best_size, 4, 4)), np.empty((best_size, nt)))
        trace = ChainTrace(np.empty(steps), np.empty(steps), np.zeros(5, dtype=np.int64),
                           np.empty(nv), np.empty(1), stop)
        work = ChainWork(np.empty(nv), np.empty(nv), _state_buffers(*sizes), np.empty(nt),
                         np.empty(best_size, dtype=np.bool_))
        args = (cur_v, int(steps), int(limit), temps, int(max_tries), bounds, frame,
                hand.arrays, world.arrays, mu, kern.fn, kern.data, best.rule, arrays, trace,
                int(seed) % (2**32), work)
        _compiled_chain(args, kern.fn)(*args)
        done, attempts, failed, evals, n_best = (int(c) for c in trace.counts)
        states = []
        for i in range(n_best):
            st = realise(arrays.variables[i])
            st.terms = {k: float(x) for k, x in zip(kern.terms, arrays.terms[i], strict=True)
                        if np.isfinite(x)}
            states.append(st)
        best.load([float(e) for e in arrays.energy[:n_best]], states)
        cur_e = float(trace.final_e[0])
        cur_state = realise(trace.final_v)
        e_trace, b_trace = trace.current[:done], trace.best[:done]
    else:
        seed_numba(int(seed) % (2**32))
        best, e_trace, b_trace, done, attempts, failed, evals, cur_e, cur_state = _python_chain(
            context, energy, steps, max_tries, best_size, cur_v, bounds, frame, sizes,
            make_state, temps, limit, stop)
    seconds = time.perf_counter() - t0
    cpu = time.thread_time() - c0
    return ChainResult(best, e_trace, b_trace, done, attempts, failed, evals, seconds,
                       int(seed), cpu_seconds=cpu, final_state=cur_state, final_energy=cur_e,
                       compiled=kern is not None)


_CHAIN_ENTRIES: dict = {}


def _compiled_chain(args, efn):
    """The compiled chain's entry point for these argument types, the energy function
    ``efn`` typed as a function pointer (one cached compilation serves every energy)."""
    sig = tuple(ENERGY_FUNCTION_TYPE if a is efn else nb.typeof(a) for a in args)
    ep = _CHAIN_ENTRIES.get(sig)
    if ep is None:
        ep = _CHAIN_ENTRIES[sig] = _chain_kernel.compile(sig)
    return ep


def _python_chain(context, energy, steps, max_tries, best_size, cur_v, bounds, frame, sizes,
                  make_state, temps, limit, stop):
    """The annealing loop in Python, for energies without a compiled kernel."""
    hand, world = context.hand.arrays, context.world.arrays
    t_nbrs, t_accs = temps.neighbour.tolist(), temps.acceptance.tolist()
    err_adj = temps.err_adj
    nv = len(cur_v)
    out_v, buf = np.empty(nv), _state_buffers(*sizes)
    r = propose(cur_v, bounds, 0.0, 1, frame, hand, world, out_v, buf)  # realise the start
    cur_state = make_state(out_v, buf)
    cur_e = float(energy.evaluate(cur_state)) if r > 0 else np.inf
    best = BestList(best_size, context.obj.max_radius)
    e_trace = np.empty(steps)
    b_trace = np.empty(steps)
    done = attempts = failed = evals = 0
    best_e = np.inf
    kept = True  # the start state holds the first buffers
    rand = uniform  # numba's stream, as the compiled chain: both loops draw the same numbers
    exp = math.exp
    while done < steps and attempts < limit:
        if (attempts & (STOP_EVERY - 1)) == 0 and stop[0] != 0:
            break
        attempts += 1
        if kept:
            out_v, buf = np.empty(nv), _state_buffers(*sizes)
            kept = False
        r = propose(cur_v, bounds, t_nbrs[done], max_tries, frame, hand, world, out_v, buf)
        evals += abs(r)
        if r < 0:
            failed += 1
            continue
        state = make_state(out_v, buf)
        e_new = float(energy.evaluate(state))
        if e_new < cur_e:
            accept = True
        else:
            x = (cur_e - e_new) * err_adj / t_accs[done]
            accept = (exp(x) if x > -745.0 else 0.0) > rand()
        if accept:
            cur_v, cur_e, cur_state = out_v, e_new, state
            kept = True
            if best.consider(e_new, state) and e_new < best_e:
                best_e = e_new
        e_trace[done] = cur_e
        b_trace[done] = best_e
        done += 1  # k = K0 + done advances only here
    return (best, e_trace[:done], b_trace[:done], done, attempts, failed, evals, cur_e,
            cur_state)
