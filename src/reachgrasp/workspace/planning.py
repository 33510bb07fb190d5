"""Reachability-aware grasp planning in a scene, with the truth check of every grasp.

:func:`plan_scene` runs the grasp planner on a :class:`~reachgrasp.workspace.prepare.
PreparedScene` (its hand and object; the robot's fixtures, the scene's table and obstacles
posed in the object frame as the hand's obstacles), with the
reachability energy bound to the scene's field, and checks every returned grasp by
collision-aware IK in the full scene (:mod:`reachgrasp.workspace.verify`). A grasp is
*useful* when that IK reaches it and it is in 6-D force closure.

Selections (``select``):

* ``"useful"`` (default): the truth IK runs inside the planner, on each force-closure
  candidate as candidates are closed; the planner stops once it has ``best_size`` useful
  grasps and returns the useful ones first, ordered by robust quality
  (:mod:`reachgrasp.grasping.robust_quality`; ties by reachability depth, the SDF value),
  or in the planner's own order when ``robust`` is None. Unless ``config`` is given, the
  planner closes with the retries of :mod:`reachgrasp.grasping.closing` and runs up to
  three restart rounds (:data:`USEFUL_CONFIG`); the reachability energy has the paper's offset 0
  (:data:`USEFUL_OFFSET`) unless ``energy_options`` say otherwise.
* ``"energy"``: the planner's own order (the paper's method): inside the map's reachable
  region first, then force closure, then energy; the IK checks the returned grasps after.
* ``"verified"``: twice as many grasps planned as ``"energy"``, all checked by IK after
  planning, the IK-reachable ones first.
"""

from __future__ import annotations

import dataclasses
import time
from collections.abc import Callable, Sequence
from typing import Any

import numpy as np

from reachgrasp.errors import InputError
from reachgrasp.grasping.energies import Energy, canonical_name, get_energy
from reachgrasp.grasping.planner import GraspPlanner, PlannerConfig
from reachgrasp.grasping.robust_quality import RobustConfig, robust_qualities
from reachgrasp.robots.ik import IKResult
from reachgrasp.transforms import invert
from reachgrasp.workspace.energy import SceneBinding
from reachgrasp.workspace.prepare import PreparedScene
from reachgrasp.workspace.results import ScenePlanResult
from reachgrasp.workspace.verify import check_grasps, verify

__all__ = ["plan_scene", "SELECTIONS", "USEFUL_CONFIG", "USEFUL_OFFSET", "TruthCheck",
           "Acceptance", "selection_defaults", "DEFAULT_ROBUST"]

SELECTIONS = ("useful", "energy", "verified")
#: planner settings of the ``useful`` selection when no ``config`` is given
USEFUL_CONFIG: dict[str, Any] = {"approach_retry": True, "restarts": 3, "clear_fingers": True}


def selection_defaults(select: str) -> dict[str, Any]:
    """Planner settings a selection uses where none are given (:data:`USEFUL_CONFIG` for
    ``"useful"``; PlannerConfig's own defaults otherwise)."""
    return dict(USEFUL_CONFIG) if select == "useful" else {}


#: the robust quality that orders the useful selection when none is given
DEFAULT_ROBUST = RobustConfig()

#: the reachability energy's SDF offset in the ``useful`` selection (the paper's energy)
USEFUL_OFFSET = 0.0


#: ``accept(grasps, q) -> bools``: a further test of grasps the truth IK reaches, given
#: their arm configurations ``q (n, dof)`` (e.g. :class:`reachgrasp.motion.precheck.
#: ApproachCheck`, whether the pre-grasp and the straight approach are clear)
Acceptance = Callable[[Sequence[Any], np.ndarray], Sequence[bool]]


class TruthCheck:
    """The planner's verifier in a scene: collision-aware IK of each grasp's reachability
    link pose (robot base frame) in the full scene, then ``accept`` (if given) on the grasps
    it reaches; answers kept per grasp (``rows`` hold the IK alone)."""

    def __init__(self, ps: PreparedScene, seed: int = 0, accept: Acceptance | None = None):
        self.ps, self.seed, self.accept = ps, int(seed), accept
        self.rows: dict[int, tuple[bool, np.ndarray, float, float, int]] = {}
        self.accepted: dict[int, bool] = {}  # id(grasp) -> accept's answer (IK-reached only)
        self.seconds = 0.0

    def link_poses(self, grasps) -> np.ndarray:
        return np.array([g.pose_world @ self.ps.hand_to_link for g in grasps]).reshape(-1, 4, 4)

    def __call__(self, grasps) -> list[bool]:
        t = time.perf_counter()
        ik = verify(self.ps, self.link_poses(grasps), seed=self.seed)
        for i, g in enumerate(grasps):
            self.rows[id(g)] = (bool(ik.success[i]), ik.q[i].copy(),
                                float(ik.position_error[i]), float(ik.rotation_error[i]),
                                int(ik.attempts[i]))
        ok = [bool(x) for x in ik.success]
        if self.accept is not None and any(ok):
            idx = [i for i, x in enumerate(ok) if x]
            answers = self.accept([grasps[i] for i in idx], ik.q[idx])
            for i, a in zip(idx, answers, strict=True):
                self.accepted[id(grasps[i])] = bool(a)
                ok[i] = bool(a)
        self.seconds += time.perf_counter() - t
        return ok

    def result(self, grasps) -> IKResult:
        """The IK result of ``grasps``: kept answers, the others solved now."""
        self([g for g in grasps if id(g) not in self.rows])
        rows = [self.rows[id(g)] for g in grasps]
        dof = self.ps.robot.model.dof
        return IKResult(np.array([r[0] for r in rows], dtype=bool),
                        np.array([r[1] for r in rows]).reshape(-1, dof),
                        np.array([r[2] for r in rows]), np.array([r[3] for r in rows]),
                        np.array([r[4] for r in rows], dtype=np.int64))


def plan_scene(ps: PreparedScene, energy: str | Energy = "reachability", embed: bool = True,
               config: PlannerConfig | None = None, select: str = "useful",
               energy_options: dict | None = None, steps: int | None = None,
               seed: int | None = None, accept: Acceptance | None = None,
               robust: RobustConfig | bool | None = None) -> ScenePlanResult:
    """Plan grasps in the scene and attach the truth check to each grasp.

    ``config`` gives every planner setting (default: :class:`PlannerConfig`'s, with
    :data:`USEFUL_CONFIG` for ``select="useful"``); ``steps`` and ``seed``, when given,
    override its fields (default: 10,000 steps, seed 0). ``energy`` is a registered name or
    alias (``reachability``/SA-Ours by default, ``contact_potential``/SA-C&P) or an instance;
    the reachability energy is bound to the scene's field (embedded unless ``embed`` is
    False). ``select`` is one of :data:`SELECTIONS` (see the module docstring).
    ``accept`` (``useful`` only): a further test of IK-reached candidates (see
    :data:`Acceptance`); the useful grasps it rejects are returned after those it accepts.
    ``robust``: the settings of the robust quality of every returned grasp (reported with
    each grasp; with ``select="useful"`` it orders the useful grasps, ties by SDF); None:
    :data:`DEFAULT_ROBUST` for the useful selection, none for the others (their order does
    not use it); False: none.

    Example::

        import reachgrasp as rg

        ps = rg.prepare(rg.load_scene("fetch/crowded"), rg.load_map("fetch", grid="test-coarse"))
        res = rg.plan_scene(ps, steps=2000, seed=0)      # the useful selection
        res.useful_fraction, res.first_useful_rank       # IK-reachable and force closure
        res.grasps[0].pose_world, res.checks[0].q        # hand pose (base frame), arm q (rad)
        res.write_json("grasps.json")
    """
    if select not in SELECTIONS:
        raise InputError(f"unknown selection '{select}' ({', '.join(SELECTIONS)})")
    if accept is not None and select != "useful":
        raise InputError(f"an acceptance test needs the 'useful' selection, not '{select}'")
    opts = dict(energy_options or {})
    if isinstance(energy, str):
        if select == "useful" and canonical_name(energy) == "reachability":
            opts.setdefault("offset", USEFUL_OFFSET)
        en = get_energy(energy, **opts)
    else:
        en = energy
    field = ps.field(embed)
    Tinv = invert(ps.scene.object_pose)
    # the hand must miss the robot's own fixtures (a cell's table and walls, a floor) as well
    # as the scene's table and obstacles; all posed in the object frame for the planner
    shapes = list(ps.robot.fixtures) + ps.scene.world_shapes()
    obstacles = [dataclasses.replace(s, pose=Tinv @ s.pose) for s in shapes]
    if config is None:
        config = PlannerConfig(**selection_defaults(select))
    cfg = config
    if steps is not None:
        cfg = dataclasses.replace(cfg, steps=int(steps))
    if seed is not None:
        cfg = dataclasses.replace(cfg, seed=int(seed))
    want = cfg.best_size
    if select == "verified":
        cfg = dataclasses.replace(cfg, best_size=2 * want,
                                  candidates=max(cfg.candidates, 2 * want))
    truth = TruthCheck(ps, seed=cfg.seed, accept=accept) if select == "useful" else None
    planner = GraspPlanner(ps.loaded_hand(), ps.obj, en, obstacles=obstacles,
                           object_pose_world=ps.scene.object_pose, config=cfg,
                           scene=SceneBinding(field, ps.hand_to_link), verifier=truth)
    res = planner.plan()
    t = time.perf_counter()
    link = np.array([g.pose_world @ ps.hand_to_link for g in res.grasps]).reshape(-1, 4, 4)
    ik = truth.result(res.grasps) if truth is not None else verify(ps, link, seed=cfg.seed)
    if select == "verified":
        order = sorted(range(len(res.grasps)), key=lambda i: (
            not ik.success[i], not res.grasps[i].force_closure, res.grasps[i].energy))[:want]
        res.grasps = [res.grasps[i] for i in order]
        link = link[order]
        ik = IKResult(ik.success[order], ik.q[order], ik.position_error[order],
                      ik.rotation_error[order], ik.attempts[order])
    checks = check_grasps(link, ik, field)
    verify_s = time.perf_counter() - t
    rq = None
    order = list(range(len(res.grasps)))  # each grasp's position in the planner's order
    t = time.perf_counter()
    if robust is None and select == "useful":
        robust = DEFAULT_ROBUST
    if robust is True:
        robust = DEFAULT_ROBUST
    if not isinstance(robust, RobustConfig):
        robust = None
    if robust is not None:
        scored = robust_qualities(planner.hand, ps.obj, [g.pose_object for g in res.grasps],
                                  [g.pregrasp_dofs for g in res.grasps], robust,
                                  cfg.contact_points)
        rq = scored
        if select == "useful":
            # useful grasps (good to the planner: reached by the IK, accepted) first, by robust
            # score, then by reachability depth; the others keep the planner's order
            good = [planner.good(g) for g in res.grasps]
            order = sorted(order, key=lambda i: (0, -scored[i].score, -checks[i].sdf, i)
                           if good[i] else (1, 0.0, 0.0, i))
            res.grasps = [res.grasps[i] for i in order]
            checks = [checks[i] for i in order]
            rq = [scored[i] for i in order]
    robust_s = time.perf_counter() - t
    model = ps.robot.model
    return ScenePlanResult(
        plan=res, checks=checks, scene=ps.scene.name, robot=ps.robot.name,
        reachability_link=model.tip, joint_names=list(model.joint_names),
        object_pose_robot=ps.scene.object_pose.copy(), selection=select, embedded=bool(embed),
        arm_rule=bool(embed and ps.arm_rule), verify_seconds=verify_s,
        embed_seconds=ps.embed_seconds, robust=rq, robust_seconds=robust_s,
        robust_config=robust, planner_rank=order)
