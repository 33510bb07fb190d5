"""A guarded service on 127.0.0.1 with small limits, and raw HTTP helpers."""

from __future__ import annotations

import pytest
from scene_helpers import scene_file
from service_helpers import Client

from reachgrasp.service.limits import ServiceLimits
from reachgrasp.service.server import Background, make_service

LIMITS = ServiceLimits(max_body_bytes=200_000, max_json_depth=32, max_rank_grasps=10,
                       max_step_budget=3_000_000, request_timeout_s=1.0, max_connections=40,
                       deadline_s=900.0)  # a cold first request compiles kernels


@pytest.fixture(scope="session")
def data_dir(tmp_path_factory, coarse_reach):
    """The allowed folder: a scene file next to its map's folder."""
    d = tmp_path_factory.mktemp("allowed")
    scene_file(d, coarse_reach)
    return d


@pytest.fixture(scope="session")
def service(data_dir, coarse_reach):
    app, pool = make_service("fetch", workers=2, queue=4, warm=False, limits=LIMITS,
                             data_dirs=[data_dir, coarse_reach.parent])
    bg = Background(app)
    yield Client(bg.url, bg.token), app, pool
    bg.stop()


@pytest.fixture(scope="session")
def client(service) -> Client:
    return service[0]
