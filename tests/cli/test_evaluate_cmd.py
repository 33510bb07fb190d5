"""`reachgrasp evaluate paper` with a tiny configuration: one Fetch scene, few steps, one
crowded trial; the report's tables, plots and raw JSON agree with each other."""

from __future__ import annotations

import json

import pytest

from reachgrasp.cli import main


@pytest.fixture(scope="module")
def report(tmp_path_factory):
    out = tmp_path_factory.mktemp("report")
    rc = main(["evaluate", "paper", "--robots", "fetch", "--scenes", "1", "--steps", "300",
               "--pick-steps", "300", "--crowded-steps", "300", "600", "--trials", "1",
               "--fig4-methods", "SA-C&P", "SA-Ours+obstacles", "--no-pictures",
               "--grid", "test-coarse", "--no-progress", "-o", str(out)])
    assert rc == 0
    return out


def test_report_files_and_tables(report):
    text = (report / "report.md").read_text()
    for head in ("## Fig. 4", "## Section V-B", "## Tables II/III"):
        assert head in text
    assert (report / "fig4.png").stat().st_size > 1000
    assert (report / "picks.png").stat().st_size > 1000
    d = json.loads((report / "paper.json").read_text())
    assert d["format"] == "reachgrasp-paper-study" and d["format_version"] == 1
    assert {r["method"] for r in d["fig4"]} == {"SA-C&P", "SA-Ours+obstacles"}
    assert {r["steps"] for r in d["fig4"]} == {300}
    assert len(d["picks"]) == 3 and len(d["crowded"]) == 4
    assert {r["scene"] for r in d["crowded"]} == {"fetch/crowded"}
    assert {(r["method"], r["steps"]) for r in d["crowded"]} == {
        ("SA-Ours+obstacles", 300), ("SA-C&P", 300), ("SA-C&P", 600),
        ("SA-Ours+obst pickable", 300)}
    # the paper's figures sit beside ours
    assert "(2.75)" in text and "(0.95)" in text and "(1.00)" in text
    assert "`test-coarse` (not the paper's grids)" in text and d["config"]["grid"] == \
        "test-coarse"


def test_rows_are_consistent(report):
    d = json.loads((report / "paper.json").read_text())
    for r in d["picks"] + d["crowded"]:
        assert 1 <= r["attempts"] <= r["grasps"]
        assert len(r["attempt_seconds"]) == len(r["outcomes"]) == r["attempts"]
        assert r["planned"] == ("planned" in r["outcomes"])
        assert 0 <= r["proofs_failed"] <= r["proofs"] <= 8
        assert (r["proofs"] > 0) == (r["method"] == "SA-Ours+obst pickable")
        if r["planned"]:
            assert r["outcomes"][-1] == "planned"
            # grasps that failed their proof are passed over without a plan attempt
            assert r["first_valid"] >= r["attempts"] - 1
            if r["proofs_failed"] == 0:
                assert r["first_valid"] == r["attempts"] - 1
            assert isinstance(r["lift_hand"], bool) and isinstance(r["lift_arm"], bool)
            assert (r["drop_hand_m"] < 0.02) == r["lift_hand"]
            assert len(r["lift_wall_seconds"]) == 2
        else:
            assert r["first_valid"] is None and r["attempts"] == r["grasps"]
            assert r["lift_hand"] is None and r["lift_arm"] is None
    for c in d["summary"]["picks"]:
        rows = [r for r in d["picks"] if r["method"] == c["method"]]
        ok = [r for r in rows if r["planned"]]
        assert c["success"] == pytest.approx(len(ok) / len(rows))
        if ok:
            assert c["attempts"] == pytest.approx(sum(r["attempts"] for r in ok) / len(ok))
            assert c["lift_hand"] == pytest.approx(sum(r["lift_hand"] for r in ok) / len(ok))
    for c in d["summary"]["crowded"]:
        rows = [r for r in d["crowded"] if (r["method"], r["steps"]) == (c["method"],
                                                                         c["steps"])]
        assert c["trials"] == len(rows) == 1
        assert c["success"] == float(bool(rows[0]["lift_arm"]))
    for c in d["summary"]["fig4"]:
        rows = [r for r in d["fig4"] if r["method"] == c["method"]]
        assert c["reachable"] == pytest.approx(sum(r["reachable"] for r in rows) / len(rows))


def test_bad_options_are_one_line_errors(tmp_path, capsys):
    f = tmp_path / "file"
    f.write_text("x")
    assert main(["evaluate", "paper", "-o", str(f)]) == 2
    assert "not a directory" in capsys.readouterr().err
    assert main(["evaluate", "paper", "--fig4-methods", "nope", "-o", str(tmp_path)]) == 2
    err = capsys.readouterr().err
    assert "unknown method 'nope'" in err and err.count("\n") == 1
    assert main(["evaluate", "paper", "--workers", "2", "-o", str(tmp_path)]) == 2
    assert "only apply with --executor ray" in capsys.readouterr().err


def test_options_shape_the_study():
    from reachgrasp.cli import build_parser
    from reachgrasp.cli.evaluate_cmd import _config

    parse = build_parser().parse_args
    cfg = _config(parse(["evaluate", "paper", "--studies", "picks", "crowded", "--crowded-steps",
                         "100", "200", "--trials", "4"]))
    assert cfg.fig4_scenes == 0 and cfg.vb_scenes == 36
    assert dict(cfg.crowded_runs) == {"SA-Ours+obstacles": 100, "SA-C&P": 200,
                                      "SA-Ours+obst pickable": 100}
    assert ("SA-C&P", 100) in cfg.crowded_runs and cfg.trials("fetch") == 4
    quick = _config(parse(["evaluate", "paper", "--quick", "--robots", "fetch",
                           "--studies", "fig4", "crowded"]))
    assert quick.quick and quick.robots == ("fetch",) and quick.vb_scenes == 0
    assert quick.fig4_scenes == 2 and quick.trials("fetch") == 2
