"""A small Fetch scene (test-coarse map), its motion models and a known good side grasp."""

from __future__ import annotations

import numpy as np
import pytest
import yaml

from reachgrasp.motion import GraspRecord, motion_scene
from reachgrasp.reachability.build import build_map
from reachgrasp.reachability.grid import preset
from reachgrasp.reachability.storage import save
from reachgrasp.workspace.prepare import prepare
from reachgrasp.workspace.scene import load_scene

OBJ_XYZ = np.array([0.65, 0.1, 0.6])  # cylinder r 0.0375 m, h 0.25 m, standing on the table


def scene_dict(reach, **over) -> dict:
    d = {"name": "test/motion", "robot": "fetch", "reachability": str(reach),
         "object": {"spec": "cylinder:0.0375:0.25", "xyz": OBJ_XYZ.tolist()},
         "table": {"type": "box", "size": [0.5, 0.8, 0.6], "xyz": [0.8, 0.1, 0.3]},
         "obstacles": [{"type": "box", "name": "b", "size": [0.06, 0.06, 0.2],
                        "xyz": [0.62, 0.3, 0.7]}]}
    d.update(over)
    return d


def write_scene(tmp_path, reach, **over):
    p = tmp_path / "scene.yaml"
    p.write_text(yaml.safe_dump(scene_dict(reach, **over)))
    return p


@pytest.fixture(scope="session")
def coarse_reach(tmp_path_factory, fetch):
    path = tmp_path_factory.mktemp("maps") / "fetch-coarse.reach"
    save(build_map(fetch, preset("test-coarse"), progress=False), path)
    return path


@pytest.fixture(scope="session")
def prepared(tmp_path_factory, coarse_reach):
    return prepare(load_scene(str(write_scene(tmp_path_factory.mktemp("s"), coarse_reach))),
                   arm_rule=False)


@pytest.fixture(scope="session")
def ms(prepared):
    return motion_scene(prepared)


def side_grasp(dz: float = 0.125, index: int = 0) -> GraspRecord:
    """Gripper (root ``gripper_link``, approach +x) level, palm 5 mm before the cylinder."""
    T = np.eye(4)
    T[:3, 3] = OBJ_XYZ + [-0.0375 - 0.005 + 0.032, 0.0, dz]  # palm face 0.032 m behind root
    return GraspRecord(index, T, None, np.array([0.04]))


@pytest.fixture(scope="session")
def make_grasp():
    return side_grasp


@pytest.fixture(scope="session")
def good():
    return side_grasp()
