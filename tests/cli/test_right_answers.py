"""The silent wrong results of issue 15 now give the right answer (or a clean error)."""

from __future__ import annotations

import json
import time

import numpy as np
import pytest
from map_helpers import shell_map

from reachgrasp.cli import main
from reachgrasp.errors import InputError
from reachgrasp.grasping.planner import PlannerConfig
from reachgrasp.reachability.grid import preset
from reachgrasp.reachability.storage import ReachabilityMap, load, save


@pytest.fixture(scope="module")
def reach(tmp_path_factory):
    spec = preset("test-coarse")
    m = ReachabilityMap(spec, shell_map(spec), robot="fetch", model_hash="f00d").with_sdf()
    return save(m, tmp_path_factory.mktemp("maps") / "m.reach"), m


def _strict_json(text: str):
    def refuse(c):
        raise AssertionError(f"not JSON: {c}")
    return json.loads(text, parse_constant=refuse)


def test_negative_numbers_in_scientific_notation_are_values(capsys, reach):
    path, m = reach
    assert main(["reach", "query", str(path), "--xyz", "-1e-2", "0", "5e-1", "--rpy",
                 "-1E-1", "0", "0", "--json"]) == 0
    d = _strict_json(capsys.readouterr().out)
    assert d["sdf"] == pytest.approx(float(m.field().value(np.array([-0.01, 0, 0.5, -0.1,
                                                                     0, 0]))))
    assert main(["ik", "--robot", "fetch", "--xyz", "-1e-2", "-1.5e-1", "9e-1", "--rpy",
                 "-3e-1", "-.5", "-1", "--json"]) == 0
    assert "reachable" in _strict_json(capsys.readouterr().out)


def test_far_query_is_finite_json(capsys, reach):
    path, m = reach
    for xyz in (["1e5", "0", "0"], ["-9e5", "9e5", "1e5"]):
        assert main(["reach", "query", str(path), "--xyz", *xyz, "--rpy", "0", "0", "0",
                     "--json"]) == 0
        d = _strict_json(capsys.readouterr().out)
        assert d["reachable"] is False and np.isfinite(d["sdf"]) and d["sdf"] < -1e5


def test_large_angles_answer_as_their_wrapped_pose(capsys, reach):
    path, m = reach
    rng = np.random.default_rng(3)
    for _ in range(8):
        rpy = rng.uniform(-1e5, 1e5, 3)
        wrapped = np.arctan2(np.sin(rpy), np.cos(rpy))
        xyz = rng.uniform([0.2, -0.4, 0.2], [0.9, 0.4, 0.8])
        answers = []
        for angles in (rpy, wrapped):
            assert main(["reach", "query", str(path), "--xyz", *map(str, xyz), "--rpy",
                         *(repr(float(a)) for a in angles), "--json"]) == 0
            answers.append(_strict_json(capsys.readouterr().out))
        assert answers[0]["reachable"] == answers[1]["reachable"]
        assert answers[0]["sdf"] == pytest.approx(answers[1]["sdf"], abs=1e-6)


def test_batch_output_has_exactly_the_given_name(capsys, reach, tmp_path):
    path, m = reach
    idx = np.arange(0, m.spec.n_cells, 7)
    np.save(tmp_path / "p.npy", m.spec.poses_of(idx))
    assert main(["reach", "query", str(path), "--poses", str(tmp_path / "p.npy"), "-o",
                 str(tmp_path / "out.bin")]) == 0
    assert "-> " + str(tmp_path / "out.bin") in capsys.readouterr().out
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out.bin", "p.npy"]
    with np.load(tmp_path / "out.bin") as d:
        assert np.array_equal(d["reachable"], m.reachable.ravel()[idx])


def test_sdf_output_keeps_its_name(capsys, reach, tmp_path):
    path, m = reach
    assert main(["reach", "sdf", str(path), "--ratio", "2", "-o",
                 str(tmp_path / "out.bin")]) == 0
    assert np.array_equal(load(tmp_path / "out.bin").reachable, m.reachable)


@pytest.mark.parametrize("field,value", [("restarts", -3), ("steps", 10**12),
                                         ("best_size", 10**9), ("chains", 0),
                                         ("seed", -1), ("steps", 1.5), ("restarts", True)])
def test_planner_config_refuses_what_the_cli_refuses(field, value):
    with pytest.raises(InputError, match=field):
        PlannerConfig(**{field: value})


def test_outputs_fail_in_the_first_second(capsys, tmp_path):
    """An unwritable -o fails before any build or plan work (issue target: < 1 s)."""
    (tmp_path / "file").write_text("x")
    bad = [str(tmp_path / "missing" / "x.reach"), str(tmp_path), str(tmp_path / "file" / "x"),
           "/proc/x.reach"]
    for out in bad:
        for argv in (["reach", "build", "--grid", "fetch-paper", "-o", out],
                     ["plan", "--scene", "fetch/crowded", "-o", out],
                     ["reach", "sdf", str(tmp_path / "nope.reach"), "-o", out]):
            t0 = time.perf_counter()
            assert main(argv) == 2
            assert time.perf_counter() - t0 < 1.0
            err = capsys.readouterr().err
            assert err.count("\n") == 1 and out.split("/")[1] in err, err
