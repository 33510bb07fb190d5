"""Shared fixtures: bundled robots and the third-party Panda (pybullet_data), loaded once."""

from __future__ import annotations

import os

import pytest
from scene_helpers import scene_file

from reachgrasp.robots.collision import CollisionModel
from reachgrasp.robots.model import RobotModel
from reachgrasp.robots.registry import load_robot


@pytest.fixture(scope="session")
def fetch():
    return load_robot("fetch")


@pytest.fixture(scope="session")
def staubli():
    return load_robot("staubli_barrett")


@pytest.fixture(scope="session")
def panda_path():
    pybullet_data = pytest.importorskip("pybullet_data")
    return os.path.join(pybullet_data.getDataPath(), "franka_panda", "panda.urdf")


@pytest.fixture(scope="session")
def panda(panda_path):
    model = RobotModel.from_urdf(panda_path, base="panda_link0", tip="panda_hand", name="panda")
    return model, CollisionModel(model, margin=0.01)


@pytest.fixture(scope="session")
def coarse_reach(tmp_path_factory, fetch):
    """A Fetch map on the small test-coarse grid, saved once per session."""
    from reachgrasp.reachability.build import build_map
    from reachgrasp.reachability.grid import preset
    from reachgrasp.reachability.storage import save

    path = tmp_path_factory.mktemp("maps") / "fetch-coarse.reach"
    save(build_map(fetch, preset("test-coarse"), progress=False), path)
    return path


@pytest.fixture(scope="session")
def prepared(tmp_path_factory, coarse_reach):
    """That scene, prepared (embedded map with the arm rule)."""
    from reachgrasp.workspace.prepare import prepare
    from reachgrasp.workspace.scene import load_scene

    return prepare(load_scene(str(scene_file(tmp_path_factory.mktemp("s"), coarse_reach))))


@pytest.fixture(scope="module")
def ray_cluster():
    """A local Ray head on 127.0.0.1 with two CPUs, connected in this process for one test
    module (short-lived temp dir, no dashboard); yields its GCS address (HOST:PORT)."""
    ray = pytest.importorskip("ray")
    import shutil
    import tempfile

    tmp = tempfile.mkdtemp(prefix="rgt-ray-", dir="/tmp")
    ctx = ray.init(address="local", num_cpus=2, _node_ip_address="127.0.0.1",
                   include_dashboard=False, _temp_dir=tmp, log_to_driver=False,
                   logging_level="WARNING")
    try:
        yield ctx.address_info["gcs_address"]
    finally:
        ray.shutdown()
        shutil.rmtree(tmp, ignore_errors=True)
