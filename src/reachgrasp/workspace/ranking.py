"""Ranking an existing grasp list by reachability and quality (the paper's contribution 3).

Input grasps are hand root poses in the object frame (4x4, m) with optional DOFs and grasp
quality (epsilon). Each pose becomes the reachability link pose in the robot frame through
the scene's object pose and the hand-to-link transform; its SDF value ``R`` (grid-cell units)
is read from the (obstacle-embedded) field in one batched query.

* fast mode: keep grasps with ``R > threshold``; order them by
  ``score = max(epsilon, 0) + reach_weight * min(R, reach_cap)``; the rest follow, by ``R``.
* robust order (``robust`` given): the kept grasps are ordered by their robust quality
  (:mod:`reachgrasp.grasping.robust_quality`; the hand closed again from each grasp's
  ``pregrasp_dofs``, else its ``dofs``, else the hand open, under sampled object-pose and
  friction noise), ties by ``R``; ``score`` is then the robust score.
* verified mode: additionally run the collision-aware IK in the full scene for every kept
  grasp; grasps the IK cannot reach move behind the reachable ones.
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np

from reachgrasp.errors import InputError
from reachgrasp.grasp_file import GraspFile, parse_grasps
from reachgrasp.grasping.closing import open_dofs
from reachgrasp.grasping.robust_quality import RobustConfig, RobustQuality, robust_qualities
from reachgrasp.workspace.prepare import PreparedScene
from reachgrasp.workspace.verify import verify as verify_ik

__all__ = ["RankedGrasp", "Ranking", "rank_grasps", "grasps_from_json"]


@dataclass
class RankedGrasp:
    """One ranked grasp: its ``index`` in the input list, the hand pose ``pose_object``
    (4x4, object frame), the reachability link's ``pose_robot`` (4x4, robot base frame), its
    SDF value ``sdf`` (grid-cell units), ``epsilon``, ``score``, whether it is ``kept``
    (SDF above the threshold), and in verified mode ``ik_reachable`` and the arm
    configuration ``q``; ``source`` is the input entry; ``robust`` its robust quality (robust
    order only)."""

    index: int
    pose_object: np.ndarray
    pose_robot: np.ndarray
    sdf: float
    epsilon: float
    score: float
    kept: bool
    ik_reachable: bool | None = None
    q: list[float] | None = None
    source: dict | None = None
    robust: RobustQuality | None = None


@dataclass
class Ranking:
    """A ranked grasp list (best first) with its mode and timings (s)."""

    grasps: list[RankedGrasp]
    verified: bool
    threshold: float
    fast_seconds: float
    verify_seconds: float

    @property
    def n(self) -> int:
        return len(self.grasps)

    @property
    def kept(self) -> int:
        return sum(g.kept for g in self.grasps)


def grasps_from_json(data) -> list[dict]:
    """Grasp entries of a reachgrasp grasps.json, or of a plain list of hand poses, read with
    :mod:`reachgrasp.grasp_file` (every field checked): each entry as given, with
    ``pose_object`` as a 4x4 array.

    ``data``: a read :class:`~reachgrasp.grasp_file.GraspFile`, a parsed grasps.json mapping,
    or a plain list of mappings with ``pose_object`` (4x4) and optional ``dofs``/``epsilon``,
    or of bare 4x4 matrices.
    """
    if not isinstance(data, (GraspFile, dict, list)) or (
            isinstance(data, dict) and not isinstance(data.get("grasps"), list)):
        raise InputError("grasp file must hold a list of grasps or a mapping with 'grasps'")
    gf = data if isinstance(data, GraspFile) else parse_grasps(data)
    gf.require("pose_object", " (4x4 hand pose in the object frame)")
    return [dict(g.source or {}, pose_object=g.pose_object) for g in gf.grasps]


def rank_grasps(ps: PreparedScene, grasps: list[dict], verify: bool = False, embed: bool = True,
                threshold: float = 0.0, reach_weight: float = 0.05, reach_cap: float = 3.0,
                seed: int = 0, robust: RobustConfig | None = None) -> Ranking:
    """Rank ``grasps`` in the prepared scene ``ps`` (see the module docstring)."""
    t0 = time.perf_counter()
    n = len(grasps)
    P = np.array([g["pose_object"] for g in grasps], dtype=float).reshape(n, 4, 4)
    link = ps.scene.object_pose @ P @ ps.hand_to_link
    R = ps.field(embed).value(link) if n else np.zeros(0)
    eps = np.array([float(g.get("epsilon", 0.0) or 0.0) for g in grasps])
    score = np.maximum(eps, 0.0) + reach_weight * np.minimum(R, reach_cap)
    kept = R > threshold
    rq: list[RobustQuality | None] = [None] * n
    if robust is not None and kept.any():
        idx = np.nonzero(kept)[0]
        hand = ps.loaded_hand()
        scored = robust_qualities(hand, ps.obj, [P[i] for i in idx],
                                  [_start_dofs(hand, grasps[i], int(i)) for i in idx], robust)
        for i, r in zip(idx, scored, strict=True):
            rq[i] = r
            score[i] = r.score
    t_fast = time.perf_counter() - t0
    ik_ok = np.zeros(n, dtype=bool)
    qs: list = [None] * n
    t_verify = 0.0
    if verify and kept.any():
        t1 = time.perf_counter()
        idx = np.nonzero(kept)[0]
        res = verify_ik(ps, link[idx], seed=seed)
        ik_ok[idx] = res.success
        for j, i in enumerate(idx):
            if res.success[j]:
                qs[i] = [float(v) for v in res.q[j]]
        t_verify = time.perf_counter() - t1
    if verify:
        order = np.lexsort((-R, -score, ~kept, ~ik_ok))
    else:
        order = np.lexsort((-R, -np.where(kept, score, -np.inf), ~kept))
    ranked = [RankedGrasp(int(i), P[i], link[i], float(R[i]), float(eps[i]), float(score[i]),
                          bool(kept[i]), bool(ik_ok[i]) if verify else None, qs[i], grasps[i],
                          rq[i])
              for i in order]
    return Ranking(ranked, bool(verify), float(threshold), t_fast, t_verify)


def _start_dofs(hand, grasp: dict, i: int) -> np.ndarray:
    """The DOFs grasp ``i`` starts closing from: ``pregrasp_dofs``, else ``dofs``, else the
    hand open."""
    for key in ("pregrasp_dofs", "dofs"):
        v = grasp.get(key)
        if v is None:
            continue
        try:
            d = np.asarray(v, dtype=float).reshape(-1)
        except (TypeError, ValueError):
            d = np.zeros(0)
        if d.shape != (hand.n_dofs,) or not np.all(np.isfinite(d)):
            raise InputError(f"grasp {i}: '{key}' must be {hand.n_dofs} finite numbers for "
                             f"hand '{hand.name}'")
        return d
    return open_dofs(hand, hand.dof_default)
