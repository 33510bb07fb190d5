"""The useful selection ordered by robust quality; the paper's order untouched; ``rank`` and
``plan`` report it."""

from __future__ import annotations

import json

import numpy as np
from scene_helpers import scene_file

from reachgrasp.cli import main
from reachgrasp.grasping.robust_quality import RobustConfig, robust_qualities
from reachgrasp.workspace.planning import plan_scene
from reachgrasp.workspace.ranking import rank_grasps

FAST = RobustConfig(samples=4, seed=1)


def test_useful_grasps_are_ordered_by_robust_quality_ties_by_depth(prepared):
    res = plan_scene(prepared, steps=1500, seed=3, robust=FAST)
    plain = plan_scene(prepared, steps=1500, seed=3, robust=False)
    n_useful = sum(res.useful)
    assert n_useful >= 2 and res.robust is not None
    # the same grasps as the planner's order, permuted (planner_rank says from where)
    assert sorted(res.planner_rank) == list(range(len(res.grasps)))
    assert plain.planner_rank == list(range(len(plain.grasps)))
    for g, k in zip(res.grasps, res.planner_rank, strict=True):
        np.testing.assert_array_equal(g.pose_object, plain.grasps[k].pose_object)
    assert res.useful == sorted(res.useful, reverse=True)  # useful grasps stay first
    keys = [(-r.score, -c.sdf) for r, c, u in zip(res.robust, res.checks, res.useful,
                                                   strict=True) if u]
    assert keys == sorted(keys)
    # the reported robust quality is the grasp's own (recomputed alone: same samples)
    again = robust_qualities(prepared.loaded_hand(), prepared.obj,
                             [res.grasps[0].pose_object], [res.grasps[0].pregrasp_dofs], FAST)
    assert again[0] == res.robust[0]
    d = res.to_dict()
    assert d["grasps"][0]["robust_quality"]["score"] == res.robust[0].score
    assert d["robust_config"]["samples"] == 4
    assert [g["planner_rank"] for g in d["grasps"]] == res.planner_rank


def test_the_papers_energy_order_is_unchanged(prepared):
    a = plan_scene(prepared, steps=1200, seed=2, select="energy", robust=FAST)
    b = plan_scene(prepared, steps=1200, seed=2, select="energy")  # default: not computed
    assert a.planner_rank == list(range(len(a.grasps)))
    assert [g.energy for g in a.grasps] == [g.energy for g in b.grasps]
    assert a.robust is not None and b.robust is None
    assert b.to_dict()["grasps"][0]["robust_quality"] is None


def test_rank_orders_kept_grasps_by_robust_quality(prepared):
    res = plan_scene(prepared, steps=1200, seed=5, robust=False)
    entries = [g.to_dict() for g in res.grasps]
    ranking = rank_grasps(prepared, entries, robust=FAST)
    kept = [r for r in ranking.grasps if r.kept]
    assert kept and all(r.robust is not None for r in kept)
    keys = [(-r.robust.score, -r.sdf) for r in kept]
    assert keys == sorted(keys)
    assert all(r.score == r.robust.score for r in kept)


def test_plan_and_rank_cli_report_robust_quality(tmp_path, coarse_reach, capsys):
    scene = scene_file(tmp_path, coarse_reach)
    out = tmp_path / "grasps.json"
    assert main(["plan", "--scene", str(scene), "--steps", "1200", "--robust-samples", "3",
                 "--robust-contact", "point", "-o", str(out)]) == 0
    line = capsys.readouterr().out
    assert "robust quality" in line and "P(force closure)" in line
    d = json.loads(out.read_text())
    assert d["robust_config"]["contact"] == "point" and d["robust_config"]["samples"] == 3
    rq = d["grasps"][0]["robust_quality"]
    assert 0.0 <= rq["force_closure_probability"] <= 1.0 and rq["samples"] == 3
    ranked = tmp_path / "ranked.json"
    assert main(["rank", str(out), "--scene", str(scene), "--order", "robust",
                 "--robust-samples", "2", "-o", str(ranked), "--quiet"]) == 0
    r = json.loads(ranked.read_text())
    assert r["order"] == "robust"
    assert all(g["robust_quality"] is not None for g in r["grasps"] if g["kept"])
    off = tmp_path / "off.json"
    assert main(["plan", "--scene", str(scene), "--steps", "300", "--robust-samples", "0",
                 "-o", str(off), "--quiet"]) == 0
    assert json.loads(off.read_text())["grasps"][0]["robust_quality"] is None
    assert main(["plan", "--scene", str(scene), "--robust-samples", "-1"]) == 2
    assert main(["rank", str(out), "--scene", str(scene), "--order", "robust",
                 "--robust-samples", "0"]) == 2
    assert "--robust-samples" in capsys.readouterr().err
