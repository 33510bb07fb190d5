"""`reachgrasp view` as a user calls it: the server with its URL, a headless PNG, errors."""

from __future__ import annotations

import json
import os
import subprocess
import sys
import time
import urllib.request

import numpy as np
import pytest

from reachgrasp.cli import main
from reachgrasp.grasping.hands import load_hand
from reachgrasp.transforms import pose_from_xyz_rpy
from reachgrasp.viewers.headless import find_chromium


def _bare_grasps(path, n=3):
    """A bare ``plan --object`` result: Barrett hands around a cylinder (object frame)."""
    hand = load_hand("barrett")
    grasps = []
    for i in range(n):
        a = 2 * np.pi * i / n
        T = pose_from_xyz_rpy(np.array([0.12 * np.cos(a), 0.12 * np.sin(a), 0.1]),
                              np.array([0.0, -np.pi / 2, a]))
        grasps.append({"pose_object": T.tolist(), "pose_world": T.tolist(),
                       "joints": hand.joint_values(hand.dof_default + 0.3 * i).tolist(),
                       "epsilon": 0.1 if i else -1.0, "energy": -1.0})
    path.write_text(json.dumps({"hand": "barrett", "object": {"name": "cylinder_r0.04_h0.2"},
                                "grasps": grasps}))
    return path


def test_view_serves_on_localhost_and_prints_the_url(tmp_path):
    g = _bare_grasps(tmp_path / "g.json")
    t0 = time.perf_counter()
    proc = subprocess.Popen([sys.executable, "-m", "reachgrasp", "view", "--grasps", str(g),
                             "--port", "0"], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            text=True, env={**os.environ, "PYTHONUNBUFFERED": "1"})
    try:
        line = proc.stdout.readline()
        ready = time.perf_counter() - t0
        assert "view ready at http://127.0.0.1:" in line, (line, proc.stderr.read()[-500:])
        url = line.split("view ready at ")[1].split()[0]
        page = urllib.request.urlopen(url, timeout=20).read().decode()
        assert "<html" in page.lower()
        assert ready < 60
    finally:
        proc.terminate()
        proc.wait(timeout=20)


@pytest.mark.skipif(find_chromium() is None, reason="Chromium not installed "
                    "(apt-get install chromium; .ci/run installs it)")
def test_screenshot_of_a_bare_result(tmp_path, capsys):
    from PIL import Image

    g = _bare_grasps(tmp_path / "g.json")
    out = tmp_path / "pic.png"
    assert main(["view", "--grasps", str(g), "--select", "1", "--screenshot", str(out),
                 "--width", "400", "--height", "300"]) == 0
    assert "grasp 1 ->" in capsys.readouterr().out
    img = np.asarray(Image.open(out).convert("RGB")).astype(int)
    assert img.shape == (300, 400, 3)
    ink = np.abs(img - 255).max(axis=2) > 24
    assert 0.03 < ink.mean() < 0.9  # the hands and the object, on white
    ys, xs = np.nonzero(ink)
    assert abs(xs.mean() - 200) < 80 and abs(ys.mean() - 150) < 70  # aimed at the object


@pytest.mark.parametrize("extra, message", [
    (["--select", "7"], "--select 7 out of range (the file has 3 grasps)"),
    (["--execution", "run.json"], "--execution and --map need a scene"),
    (["--scene", "fetch/crowded", "--object", "sphere:0.05"], "not with a scene"),
    (["--width", "0", "--screenshot", "x.png"], "--width and --height"),
])
def test_bad_input_is_one_line(tmp_path, capsys, extra, message):
    g = _bare_grasps(tmp_path / "g.json")
    (tmp_path / "run.json").write_text(json.dumps({"tried": []}))
    extra = [str(tmp_path / e) if e.endswith(".json") else e for e in extra]
    assert main(["view", "--grasps", str(g), *extra]) == 2
    err = capsys.readouterr().err.strip()
    assert message in err and len(err.splitlines()) == 1


def test_missing_grasps_file(tmp_path, capsys):
    assert main(["view", "--grasps", str(tmp_path / "nope.json")]) == 2
    assert "grasps file not found" in capsys.readouterr().err
