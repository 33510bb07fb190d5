"""A small Fetch scene (test-coarse map, cylinder on a table, one box) and hand-made grasps of
its cylinder for the execution tests: a centred side grasp that plans and holds, the same
grasp 5 cm back along its approach (plans, cannot hold) and one inside the table (no path)."""

from __future__ import annotations

import pytest
from execution_helpers import grasp_entry, side_pose
from scene_helpers import scene_file

from reachgrasp.workspace.prepare import prepare
from reachgrasp.workspace.scene import load_scene


@pytest.fixture(scope="session")
def exec_scene(tmp_path_factory, coarse_reach):
    """The scene file of the execution tests."""
    return scene_file(tmp_path_factory.mktemp("exec"), coarse_reach)


@pytest.fixture(scope="session")
def exec_prepared(exec_scene):
    return prepare(load_scene(str(exec_scene)), arm_rule=False)


@pytest.fixture(scope="session")
def good_entry(exec_prepared):
    return grasp_entry(exec_prepared, side_pose())


@pytest.fixture(scope="session")
def back_entry(exec_prepared):
    return grasp_entry(exec_prepared, side_pose(dx=-0.05))


@pytest.fixture(scope="session")
def table_entry(exec_prepared):
    return grasp_entry(exec_prepared, side_pose(dz=-0.08))
