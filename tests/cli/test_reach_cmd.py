import json

import numpy as np
import pytest
from map_helpers import shell_map

from reachgrasp.cli import main
from reachgrasp.reachability.grid import preset
from reachgrasp.reachability.storage import ReachabilityMap, load, save


@pytest.fixture(scope="module")
def spec():
    return preset("test-coarse")


@pytest.fixture(scope="module")
def shell(spec):
    return shell_map(spec)


@pytest.fixture()
def reach_file(tmp_path, spec, shell):
    idx = np.flatnonzero(shell)[:10]
    m = ReachabilityMap(spec, shell, joint_indices=idx,
                        joint_values=np.arange(20, dtype=np.float32).reshape(10, 2),
                        joint_names=["a", "b"], robot="fetch", model_hash="f00d",
                        timings={"build_seconds": 4.0}).with_sdf()
    return save(m, tmp_path / "m.reach"), m


def run(capsys, *argv):
    rc = main([str(a) for a in argv])
    out, err = capsys.readouterr()
    return rc, out, err


def test_info_json(capsys, reach_file):
    path, m = reach_file
    rc, out, _ = run(capsys, "reach", "info", path, "--json")
    d = json.loads(out)
    assert rc == 0
    assert d["shape"] == list(m.spec.shape) and d["cells"] == m.spec.n_cells
    assert d["reachable"] == int(m.reachable.sum()) and d["robot"] == "fetch"
    assert d["build_seconds"] == 4.0 and d["sdf_method"] == "edt" and d["format_version"] == 2
    assert d["model_hash"] == "f00d" and d["sdf_seconds"] > 0


def test_query_single_with_joint_solution(capsys, reach_file):
    path, m = reach_file
    i = int(m.joint_indices[2])
    p = m.spec.poses_of([i])[0]
    rc, out, _ = run(capsys, "reach", "query", path, "--xyz", *p[:3], "--rpy", *p[3:], "--json")
    d = json.loads(out)
    assert rc == 0 and d["reachable"] is True
    assert d["sdf"] == pytest.approx(float(m.sdf.ravel()[i]), abs=1e-5)
    assert d["q"] == [4.0, 5.0]
    j = int(np.flatnonzero(~m.reachable.ravel())[0])
    p = m.spec.poses_of([j])[0]
    _, out, _ = run(capsys, "reach", "query", path, "--xyz", *p[:3], "--rpy", *p[3:], "--json")
    d = json.loads(out)
    assert d["reachable"] is False and d["sdf"] < 0 and "q" not in d


def test_query_batch(capsys, reach_file, tmp_path):
    path, m = reach_file
    idx = np.arange(0, m.spec.n_cells, 11)
    np.save(tmp_path / "p.npy", m.spec.poses_of(idx))
    rc, _, _ = run(capsys, "reach", "query", path, "--poses", tmp_path / "p.npy",
                   "-o", tmp_path / "out.npz")
    assert rc == 0
    with np.load(tmp_path / "out.npz") as d:
        assert np.array_equal(d["reachable"], m.reachable.ravel()[idx])
        np.testing.assert_allclose(d["sdf"], m.sdf.ravel()[idx], atol=1e-5)


def test_sdf_and_embed_commands(capsys, reach_file, tmp_path):
    path, m = reach_file
    rc, _, _ = run(capsys, "reach", "sdf", path, "--method", "edt", "--ratio", "2",
                   "-o", tmp_path / "r2.reach")
    m2 = load(tmp_path / "r2.reach")
    assert rc == 0 and m2.sdf_info["ratio"] == 2.0 and not np.array_equal(m2.sdf, m.sdf)
    (tmp_path / "obs.yaml").write_text(
        "obstacles:\n  - {type: box, size: [0.4, 0.4, 0.4], xyz: [0.5, 0.0, 0.4]}\n")
    rc, _, _ = run(capsys, "reach", "embed", path, "--obstacles", tmp_path / "obs.yaml",
                   "--margin", "0.05", "-o", tmp_path / "e.reach")
    e = load(tmp_path / "e.reach")
    assert rc == 0 and e.n_reachable < m.n_reachable
    assert e.build["embedded_obstacles"][0]["margin"] == 0.05


def test_plot_command_writes_a_nonblank_png(capsys, reach_file, tmp_path):
    import matplotlib.image as mpimg

    path, _ = reach_file
    rc, _, _ = run(capsys, "reach", "plot", path, "--z", "0.4", "-o", tmp_path / "s.png")
    assert rc == 0
    img = mpimg.imread(tmp_path / "s.png")
    assert img.shape[0] > 300 and img.shape[1] > 300 and img[..., :3].std() > 0.05
    rc, _, err = run(capsys, "reach", "plot", path, "--z", "7", "-o", tmp_path / "t.png")
    assert rc == 2 and "outside the grid" in err


def test_errors_are_one_line_exit_2(capsys, tmp_path):
    rc, _, err = run(capsys, "reach", "info", tmp_path / "missing.reach")
    assert rc == 2 and err.count("\n") == 1 and "not found" in err
    bad = tmp_path / "bad.reach"
    bad.write_text("nope")
    rc, _, err = run(capsys, "reach", "query", bad, "--xyz", 0, 0, 0, "--rpy", 0, 0, 0)
    assert rc == 2 and "not a reachgrasp" in err
