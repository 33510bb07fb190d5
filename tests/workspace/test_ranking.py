"""Ranking an existing grasp list by reachability and quality."""

from __future__ import annotations

import numpy as np

from reachgrasp.transforms import pose_from_xyz_rpy
from reachgrasp.workspace.ranking import rank_grasps


def test_ranking_fast_and_verified(prepared):
    rng = np.random.default_rng(0)
    P = pose_from_xyz_rpy(rng.uniform(-0.2, 0.2, (500, 3)) + [0, 0, 0.12],
                          rng.uniform(-3, 3, (500, 3)))
    grasps = [{"pose_object": p, "epsilon": float(e)} for p, e in
              zip(P, rng.uniform(-1, 0.3, 500), strict=True)]
    ranking = rank_grasps(prepared, grasps)
    ranked = ranking.grasps
    kept = [r.kept for r in ranked]
    assert kept == sorted(kept, reverse=True) and ranking.kept == sum(kept)
    assert all(r.sdf > 0 for r in ranked if r.kept)
    scores = [r.score for r in ranked if r.kept]
    assert scores == sorted(scores, reverse=True)
    assert sorted(r.index for r in ranked) == list(range(500))
    ranked_v = rank_grasps(prepared, grasps[:60], verify=True).grasps
    flags = [bool(r.ik_reachable) for r in ranked_v]
    assert flags == sorted(flags, reverse=True)


