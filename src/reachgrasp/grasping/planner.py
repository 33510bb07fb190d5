"""Grasp planner: annealing chains (optionally in parallel processes), then autograsp + epsilon.

Entry points: :class:`GraspPlanner` (reusable for one hand/object/scene) and
:func:`plan_grasps` (one call). Frames: the hand pose is searched in the object frame; the
``object_pose_world`` only maps results to the world.

A grasp is *good* when it is in force closure and acceptable: with a ``verifier`` (a truth
check of the final grasps, e.g. collision-aware IK of the arm) when the verifier accepts
it, otherwise when the energy calls its terms admissible (e.g. inside the map's reachable
region). Good grasps are returned first.
"""

from __future__ import annotations

import os
import time
from collections.abc import Callable, Sequence
from concurrent.futures import ThreadPoolExecutor
from dataclasses import asdict, dataclass, field

import numpy as np

from reachgrasp.cancel import CancelToken, current_token
from reachgrasp.errors import InputError
from reachgrasp.geometry.shapes import Shape
from reachgrasp.grasping.annealing import ChainResult, run_chain
from reachgrasp.grasping.best_list import BestList
from reachgrasp.grasping.closing import close_candidate
from reachgrasp.grasping.contacts import hand_mu
from reachgrasp.grasping.energies import Energy, get_energy
from reachgrasp.grasping.hands import Hand, load_hand
from reachgrasp.grasping.limits import LIMITS, check_int, check_min_epsilon
from reachgrasp.grasping.objects import GraspObject, friction, load_object
from reachgrasp.grasping.obstruction import moving_links, obstructed_links
from reachgrasp.grasping.quality import epsilon_6d
from reachgrasp.grasping.results import Grasp, PlanResult, PlanStats
from reachgrasp.grasping.schedule import ANNEAL_DEFAULT, AnnealingSchedule
from reachgrasp.grasping.search_state import PlanningContext, SearchSpace
from reachgrasp.grasping.world import CollisionWorld, table_plane
from reachgrasp.transforms import check_finite

__all__ = ["PlannerConfig", "GraspPlanner", "plan_grasps", "Verifier", "LIMITS"]

#: truth check of final grasps: one flag per grasp (True = acceptable, e.g. reachable by IK)
Verifier = Callable[[Sequence[Grasp]], Sequence[bool]]



@dataclass
class PlannerConfig:
    """Planner parameters (GraspIt's defaults). ``chains`` > 1 runs independent chains with
    seeds ``seed + i`` on up to ``processes`` cores (threads for compiled energies, worker
    processes otherwise) and merges their best lists.

    Example::

        import reachgrasp as rg

        cfg = rg.PlannerConfig(steps=2000, seed=1, best_size=5)   # 5 grasps, 2,000 steps
        ps = rg.prepare(rg.load_scene("fetch/crowded"), rg.load_map("fetch", grid="test-coarse"))
        res = rg.plan_scene(ps, config=cfg, select="energy")      # the paper's SA-Ours
        len(res.grasps), res.reachable_fraction
    """

    steps: int = 10000
    seed: int = 0
    schedule: AnnealingSchedule = field(default_factory=lambda: ANNEAL_DEFAULT)
    max_tries: int = 11
    best_size: int = 20
    #: states kept by annealing; they are autograsped in energy order until ``best_size``
    #: force-closure grasps are found, and the returned grasps are the force-closure ones
    #: first, then by energy. ``candidates == best_size`` is GraspIt's rule.
    candidates: int = 80
    #: extra annealing rounds (``chains`` chains each, seeds ``seed + 1000 i + j``) used while
    #: fewer than ``best_size`` grasps are good (0 = never; GraspIt runs one chain). With a
    #: compiled energy and a spare core, rounds run in pairs. Each round adds ``candidates``
    #: states to the list that is closed and scored.
    restarts: int = 1
    chains: int = 1
    processes: int | None = None
    autograsp: bool = True
    n_edges: int = 8
    #: contact points reported per touching link after autograsp (spread over its contact
    #: patch). Two per link resist torsion at a pad and keep the 6-D hull small (qhull's
    #: cost grows steeply with the number of wrenches); more points give a larger epsilon.
    contact_points: int = 2
    #: threads that autograsp and score candidates (None: up to 4, one per core)
    finalize_threads: int | None = None
    #: with ``autograsp``, a candidate not in force closure after autograsp is closed again
    #: after moving in along the approach direction, posture held and then with the hand
    #: open (:mod:`reachgrasp.grasping.closing`); a retry is kept when it is in force closure
    #: and, without a verifier, still admissible (:meth:`Energy.rescore`). Without a
    #: verifier only admissible candidates are retried. Off: GraspIt's rule.
    approach_retry: bool = False
    #: a grasp with a moving link resting on an obstacle (within ``CONTACT_TOL`` at the final
    #: posture, :mod:`reachgrasp.grasping.obstruction`) is not good: the finger holds
    #: nothing. Off: GraspIt's rule (only the object's contacts count).
    clear_fingers: bool = False
    #: a good grasp needs a 6-D epsilon of at least this (0: force closure is enough,
    #: GraspIt's rule; None: the hand's own ``min_epsilon``). Epsilon is the radius of the
    #: largest wrench ball, torques scaled by the object's largest radius, inside the hull
    #: of unit contact forces.
    min_epsilon: float | None = 0.0
    #: also compute each grasp's wrench-hull volume (GraspIt's second quality; the whole 6-D
    #: hull with qhull, many times the cost of epsilon alone). Off: ``Grasp.volume`` is NaN
    #: (null in JSON).
    volume: bool = False

    def __post_init__(self) -> None:
        for name in LIMITS:
            v = getattr(self, name)
            if v is not None or name not in ("processes", "finalize_threads"):
                setattr(self, name, check_int(name, v))
        if not isinstance(self.schedule, AnnealingSchedule):
            raise InputError("schedule must be an AnnealingSchedule")
        if self.min_epsilon is not None:
            self.min_epsilon = check_min_epsilon(self.min_epsilon, none_ok=True)


class GraspPlanner:
    """Plans grasps of ``obj`` with ``hand`` among ``obstacles`` (shapes in the object frame).

    ``energy`` is an :class:`Energy` instance or a registered name (default SA-C&P);
    ``table=True`` adds a table top at the object's lowest point; ``scene`` is passed to the
    energy through :attr:`PlanningContext.scene` (the workspace layer's binding);
    ``verifier`` is the truth check of final grasps (see the module docstring), called on
    the force-closure grasps a few at a time while candidates are closed.
    """

    def __init__(self, hand: Hand | str, obj: GraspObject | str, energy: Energy | str =
                 "contact_potential", obstacles: list[Shape] | None = None, table: bool = False,
                 object_pose_world: np.ndarray | None = None,
                 config: PlannerConfig | None = None, energy_options: dict | None = None,
                 scene: object | None = None, verifier: Verifier | None = None):
        self.hand = load_hand(hand) if isinstance(hand, str) else hand
        self.obj = load_object(obj) if isinstance(obj, str) else obj
        self.energy = (get_energy(energy, **(energy_options or {})) if isinstance(energy, str)
                       else energy)
        if not isinstance(self.energy, Energy):
            raise InputError("energy must be an Energy instance or a registered energy name")
        obstacles = list(obstacles or [])
        if table:
            obstacles.append(table_plane(self.obj))
        self.world = CollisionWorld(self.obj, obstacles)
        self._moving = moving_links(self.hand)
        Tw = np.eye(4) if object_pose_world is None else check_finite(
            "object pose", object_pose_world)
        if Tw.shape != (4, 4):
            raise InputError("object pose must be a 4x4 matrix")
        self.context = PlanningContext(self.hand, self.obj, self.world, Tw,
                                       mu=hand_mu(self.hand, self.obj), scene=scene)
        self.space = SearchSpace.for_hand(self.hand)
        self.config = config or PlannerConfig()
        me = self.config.min_epsilon
        self.min_epsilon = float(self.hand.min_epsilon if me is None else me)
        self.verifier = verifier
        self._verified: dict[int, bool] = {}  # id(grasp) -> verifier's answer
        self._token: CancelToken | None = None  # the running plan's (reachgrasp.cancel)
        self.energy.bind(self.context)

    # ------------------------------------------------------------------ running
    def plan(self, steps: int | None = None, seed: int | None = None) -> PlanResult:
        """Anneal, merge chains, autograsp the best states and score them (6-D epsilon).

        Raises :class:`~reachgrasp.cancel.Cancelled` soon after the calling thread's
        :func:`~reachgrasp.cancel.current_token` is cancelled (chains read it every 1024
        attempts; it is also checked between rounds and candidate chunks)."""
        cfg = self.config
        self._token = current_token()
        steps = cfg.steps if steps is None else check_int("steps", steps)
        seed = cfg.seed if seed is None else check_int("seed", seed)
        t0 = time.perf_counter()
        self._verified = {}
        chains: list[ChainResult] = []
        finalized: dict[int, Grasp] = {}  # id(state) -> grasp, reused across restarts
        plain: list[Grasp] = []
        anneal_s = 0.0
        rounds = [[seed + 1000 * r + i for i in range(cfg.chains)]
                  for r in range(cfg.restarts + 1)]
        # with a compiled energy and a spare core, rounds run in pairs (threads): round r + 1
        # alongside round r, used only if round r falls short
        speculative = (cfg.restarts >= 1 and self.energy.kernel() is not None
                       and (cfg.processes or os.cpu_count() or 1) >= 2 * cfg.chains)
        ready: dict[int, list[ChainResult]] = {}
        ran = 0  # chains run, including a speculative round left unused
        for r in range(cfg.restarts + 1):
            if r in ready:
                new = ready.pop(r)
            elif speculative and r < cfg.restarts:
                t = time.perf_counter()
                both = self._run_chains(steps, rounds[r] + rounds[r + 1])
                anneal_s += time.perf_counter() - t
                new, ready[r + 1] = both[:cfg.chains], both[cfg.chains:]
                ran += len(both)
            else:
                t = time.perf_counter()
                new = self._run_chains(steps, rounds[r])
                anneal_s += time.perf_counter() - t
                ran += len(new)
            self._check()
            chains += new
            merged = BestList(max(cfg.candidates, cfg.best_size) * (r + 1), self.obj.max_radius)
            for c in chains:
                merged.merge(c.best)
            cands = self._finalize_until(merged, finalized)
            if r == 0:
                plain = cands[: cfg.best_size]  # GraspIt: the lowest-energy states
            if sum(self._good(g) for g in cands) >= cfg.best_size:
                break
        fc_plain = float(np.mean([g.force_closure for g in plain])) if plain else 0.0
        adm = self.energy.admissible
        grasps = sorted(cands, key=lambda g: (not self._good(g), not adm(g.terms),
                                              not g.force_closure, g.energy))[: cfg.best_size]
        seconds = time.perf_counter() - t0
        first = chains[0]
        return PlanResult(
            grasps=grasps, hand=self.hand.name, object=self.obj.summary(), seed=seed,
            steps=steps, attempts=sum(c.attempts for c in chains),
            failed_steps=sum(c.failed_steps for c in chains),
            evaluations=sum(c.evaluations for c in chains), seconds=seconds,
            anneal_seconds=anneal_s, chains=len(chains), energy=self.energy.name,
            schedule=asdict(cfg.schedule), energy_trace=first.energy_trace,
            best_trace=first.best_trace,
            stats=PlanStats(steps_per_second=len(chains) * steps / max(anneal_s, 1e-9),
                            restarts_used=len(chains) // cfg.chains - 1, chains_run=ran,
                            # CPU time per chain slot (exact for chains=1)
                            anneal_cpu_seconds=sum(c.cpu_seconds for c in chains) / cfg.chains,
                            candidates=len(cands),
                            force_closure_fraction_lowest_energy=fc_plain),
            hand_joint_names=self.hand.joint_names, hand_dof_names=list(self.hand.dof_names),
            friction={lk.name: friction(lk.material, self.obj.material)
                      for lk in self.hand.links})

    def good(self, g: Grasp) -> bool:
        """Whether a grasp of the last plan is good (see the module docstring)."""
        return self._good(g)

    def _good(self, g: Grasp) -> bool:
        """In force closure and accepted by the verifier, or without one admissible to the
        energy (e.g. inside the map's reachable region)."""
        if not self._strong(g):
            return False
        if self.verifier is not None:
            return self._verified.get(id(g), False)
        return bool(self.energy.admissible(g.terms))

    def _strong(self, g: Grasp) -> bool:
        """In force closure with at least ``min_epsilon``, no moving link obstructed."""
        return bool(g.force_closure and not g.obstructed
                    and g.epsilon >= self.min_epsilon)

    def verified(self, g: Grasp) -> bool | None:
        """The verifier's answer for a grasp of the last plan (None: not asked)."""
        return self._verified.get(id(g))

    def _verify(self, grasps: list[Grasp]) -> None:
        """Ask the verifier about the force-closure grasps not asked yet."""
        todo = [g for g in grasps if self._strong(g) and id(g) not in self._verified]
        if self.verifier is None or not todo:
            return
        for g, ok in zip(todo, self.verifier(todo), strict=True):
            self._verified[id(g)] = bool(ok)

    def _finalize_until(self, merged: BestList, cache: dict) -> list[Grasp]:
        """Autograsp candidates in energy order until ``best_size`` are good (force closure,
        admissible; at least ``best_size`` are always processed).

        Candidates are finalised a few at a time in threads (the autograsp kernel and qhull
        release the GIL); the returned list is exactly the sequential one."""
        out: list[Grasp] = []
        n_fc = 0
        entries = merged.entries
        workers = max(1, self.config.finalize_threads or min(4, os.cpu_count() or 1))
        pool = ThreadPoolExecutor(workers) if workers > 1 else None
        step = 2 * workers  # candidates finalised per round
        try:
            for i in range(0, len(entries), step):
                chunk = entries[i:i + step]
                todo = [e for e in chunk if id(e.state) not in cache]
                if pool is not None and len(todo) > 1:
                    done = list(pool.map(lambda e: self.finalize(e.energy, e.state), todo))
                else:
                    done = [self.finalize(e.energy, e.state) for e in todo]
                for e, g in zip(todo, done, strict=True):
                    cache[id(e.state)] = g
                self._check()
                self._verify(done)
                for e in chunk:
                    g = cache[id(e.state)]
                    out.append(g)
                    n_fc += self._good(g)
                    if n_fc >= self.config.best_size and len(out) >= self.config.best_size:
                        return out
        finally:
            if pool is not None:
                pool.shutdown()
        return out

    def _check(self) -> None:
        """A cancel point: raise if the running plan's token was cancelled."""
        if self._token is not None:
            self._token.check()

    def run_chain(self, steps: int, seed: int) -> ChainResult:
        """One annealing chain in this process (stops early once the plan is cancelled)."""
        cfg = self.config
        stop = None if self._token is None else self._token.flag
        return run_chain(self.context, self.energy, self.space, steps, cfg.schedule, seed,
                         cfg.max_tries, max(cfg.candidates, cfg.best_size), stop=stop)

    def _run_chains(self, steps: int, seeds: list[int]) -> list[ChainResult]:
        """Chains for ``seeds``: in threads when the energy is compiled (the chain kernel
        releases the GIL), else in worker processes."""
        nproc = self.config.processes or min(len(seeds), os.cpu_count() or 1)
        if len(seeds) == 1 or nproc <= 1:
            return [self.run_chain(steps, s) for s in seeds]
        if self.energy.kernel() is not None:
            with ThreadPoolExecutor(nproc) as ex:
                return list(ex.map(lambda s: self.run_chain(steps, s), seeds))
        import multiprocessing as mp
        from concurrent.futures import ProcessPoolExecutor

        global _WORKER_PLANNER
        _WORKER_PLANNER = self
        ctx = mp.get_context("fork") if "fork" in mp.get_all_start_methods() else None
        with ProcessPoolExecutor(max_workers=nproc, mp_context=ctx) as ex:
            chains = list(ex.map(_worker_chain, [steps] * len(seeds), seeds))
        for c in chains:  # re-attach the (unpickled-away) context
            for e in c.best.entries:
                e.state.context = self.context
        return chains

    def finalize(self, energy: float, state) -> Grasp:
        """Autograsp an annealed state (with the retries of ``approach_retry``) and score
        its real contacts."""
        cfg = self.config
        terms = dict(state.terms)
        if not cfg.autograsp:
            T = state.pose_object.copy()
            eps, vol = self._epsilon([])
            return Grasp(pose_object=T, pose_world=self.context.object_pose_world @ T,
                         pregrasp_dofs=state.dofs.copy(), dofs=state.dofs.copy(),
                         joints=state.joints.copy(), energy=float(energy), epsilon=eps,
                         volume=vol, contacts=[], terms=terms, surface=self.obj.surface)
        checked = self.verifier is not None
        retry = cfg.approach_retry and (checked or self.energy.admissible(terms))

        def keep(T2: np.ndarray) -> bool:
            return checked or self.energy.admissible(self.energy.rescore(terms, T2))

        c = close_candidate(self.hand, self.world, state.pose_object, state.dofs,
                            state.joints, self._epsilon, cfg.contact_points, retry, keep)
        if not np.array_equal(c.pose, state.pose_object):  # moved in, or re-centred
            terms = self.energy.rescore(terms, c.pose)
        if c.closing != "annealed":
            terms["approach_m"] = c.approach_m
        blocked = (obstructed_links(self.hand, self.world, c.pose, c.joints,
                                    moving=self._moving)
                   if cfg.clear_fingers and c.epsilon > 0 else ())
        return Grasp(pose_object=c.pose, pose_world=self.context.object_pose_world @ c.pose,
                     pregrasp_dofs=state.dofs.copy(), dofs=c.dofs, joints=c.joints,
                     energy=float(energy), epsilon=float(c.epsilon), volume=float(c.volume),
                     contacts=c.contacts, terms=terms, closing=c.closing,
                     surface=self.obj.surface, obstructed=blocked)

    def _epsilon(self, contacts) -> tuple[float, float]:
        """6-D epsilon and volume of real contacts (-1, 0 without contacts)."""
        if not contacts:
            return -1.0, 0.0
        q = epsilon_6d(np.array([c.point for c in contacts]),
                       np.array([c.normal for c in contacts]),
                       np.array([c.mu for c in contacts]), self.obj.center_of_mass,
                       self.obj.max_radius, self.config.n_edges, volume=self.config.volume)
        return q.epsilon, q.volume


_WORKER_PLANNER: GraspPlanner | None = None


def _worker_chain(steps: int, seed: int) -> ChainResult:
    planner = _WORKER_PLANNER
    assert planner is not None
    res = planner.run_chain(steps, seed)
    for e in res.best.entries:  # keep the return small: drop the shared context
        e.state.context = None  # type: ignore[assignment]
    res.final_state = None
    return res


def plan_grasps(hand: Hand | str, obj: GraspObject | str, steps: int = 10000, seed: int = 0,
                energy: Energy | str = "contact_potential", obstacles: list[Shape] | None = None,
                table: bool = False, chains: int = 1, **config) -> PlanResult:
    """Plan grasps of ``hand`` on ``obj`` alone (no robot) in one call: ``hand`` a
    :class:`Hand` or hand name, ``obj`` a :class:`GraspObject` or object spec; the other
    keywords are :class:`PlannerConfig` fields (see :class:`GraspPlanner`).

    Example::

        import reachgrasp as rg

        res = rg.plan_grasps("fetch_gripper", "cylinder:0.0375:0.25", steps=2000, seed=0)
        g = res.grasps[0]
        g.pose_object, g.dofs, g.epsilon    # hand root in the object frame (m), DOFs, quality
        res.write_json("grasps.json")
    """
    cfg = PlannerConfig(steps=steps, seed=seed, chains=chains, **config)
    return GraspPlanner(hand, obj, energy, obstacles, table, config=cfg).plan()
