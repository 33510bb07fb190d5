"""The view in a real browser: headless Chromium loads it from a server on 127.0.0.1.

One Chromium start: the first grasp's picture, then another grasp's, from the same camera.
"""

from __future__ import annotations

import numpy as np
import pytest

from reachgrasp.viewers.headless import SceneRenderer, find_chromium, write_png
from reachgrasp.viewers.records import read_execution, read_grasps
from reachgrasp.viewers.scene_view import build_view
from reachgrasp.viewers.viser_app import served_nodes
from reachgrasp.workspace.scene import load_scene

pytestmark = pytest.mark.skipif(find_chromium() is None,
                                reason="Chromium not installed (apt-get install chromium; "
                                       ".ci/run installs it)")

W, H = 640, 480


def _ink(img: np.ndarray) -> float:
    """Fraction of pixels that differ clearly from the white background."""
    return float((np.abs(img.astype(int) - 255).max(axis=2) > 24).mean())


def test_chromium_renders_the_scene_and_the_selection(make_grasps, make_execution, tmp_path):
    data = make_grasps(n=4, seed=3)
    view = build_view(load_scene("fetch/crowded"), read_grasps(data),
                      read_execution(make_execution(data, [True])))
    with SceneRenderer(W, H) as r:
        r.show(view, 0)
        nodes = served_nodes(r.app.server)
        assert r.app.url.startswith("http://127.0.0.1:")
        first = r.capture()
        r.show(view, 2)
        second = r.capture()
        assert r.browser.alive()
    write_png(first, tmp_path / "first.png")
    assert first.shape == (H, W, 3) and second.shape == (H, W, 3)
    # not blank: the robot, table and object cover a good part of the picture, in colour
    assert _ink(first) > 0.1 and first.std() > 20
    table = np.all(np.abs(first.astype(int) - [150, 112, 75]) < 60, axis=2).mean()
    assert table > 0.01
    # another grasp selected: the arm moved, the picture changed where the arm is
    diff = np.abs(first.astype(int) - second.astype(int)).max(axis=2) > 40
    assert diff.mean() > 0.003
    # the served scene: robot links, object, table and obstacles, one node per grasp
    assert {p.name for p in view.robot.links} <= set(nodes)
    assert {"/object", "/world/table", "/world/obstacles/box0",
            "/world/obstacles/can1"} <= set(nodes)
    assert sorted(n for n in nodes if n.startswith("/grasps/")) == [
        f"/grasps/{k:03d}" for k in range(4)]
