"""The planning service on 127.0.0.1: schema, concurrency, saturation, errors, updates."""

from __future__ import annotations

import json
import os
import threading
import urllib.request
from pathlib import Path

import numpy as np
import pytest
from scene_helpers import scene_file

from reachgrasp.cli import main
from reachgrasp.service.client import ServiceError, request
from reachgrasp.service.server import Background, make_service
from reachgrasp.workspace.planning import plan_scene
from reachgrasp.workspace.prepare import prepare
from reachgrasp.workspace.scene import load_scene

STEPS = 400


@pytest.fixture(scope="module")
def scene_path(tmp_path_factory, coarse_reach):
    return str(scene_file(tmp_path_factory.mktemp("svc"), coarse_reach))


@pytest.fixture(scope="module")
def server(tmp_path_factory):
    app, _ = make_service("fetch", workers=2, queue=4, warm=False,
                          data_dirs=[tmp_path_factory.getbasetemp()])
    bg = Background(app)
    with pytest.MonkeyPatch.context() as mp:  # the clients below (and the CLI) send it
        mp.setenv("REACHGRASP_TOKEN", bg.token)
        yield bg.url
    bg.stop()


def _plan(url, scene, seed=0, **kw):
    return request(url, "/plan", {"scene": scene, "steps": STEPS, "seed": seed, "best": 6, **kw})


def test_plan_answers_the_grasps_json_of_a_local_plan(server, scene_path):
    got = _plan(server, scene_path, select="verified")
    local = plan_scene(prepare(load_scene(scene_path)), config=_cfg(),
                       select="verified").to_dict()
    local = json.loads(json.dumps(local))
    assert set(got) == set(local) | {"service"}
    assert got["service"]["scene_id"] == scene_path and got["service"]["queue_seconds"] >= 0
    assert len(got["grasps"]) == len(local["grasps"]) == 6
    for a, b in zip(got["grasps"], local["grasps"], strict=True):
        assert set(a) == set(b)
        np.testing.assert_allclose(a["pose_object"], b["pose_object"])
        assert a["ik_reachable"] == b["ik_reachable"] and a["joint_names"] == b["joint_names"]


def _cfg():
    from reachgrasp.grasping.planner import PlannerConfig

    return PlannerConfig(steps=STEPS, seed=0, best_size=6)


def test_concurrent_clients_get_every_answer_right(server, scene_path):
    want = {s: [g["pose_object"] for g in _plan(server, scene_path, seed=s)["grasps"]]
            for s in range(3)}
    out: list = []
    errors: list = []

    def client(k):
        for i in range(4):
            s = (k + i) % 3
            try:
                out.append((s, [g["pose_object"] for g in _plan(server, scene_path, s)["grasps"]]))
            except ServiceError as exc:  # a full queue is a valid answer, but not here
                errors.append(exc)
    threads = [threading.Thread(target=client, args=(k,)) for k in range(3)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert not errors and len(out) == 12
    for s, poses in out:
        np.testing.assert_allclose(poses, want[s])


def test_a_saturated_server_refuses_with_503(scene_path, monkeypatch):
    app, pool = make_service("fetch", workers=1, queue=0, warm=False,
                             data_dirs=[str(Path(scene_path).parent.parent)])
    bg = Background(app)
    monkeypatch.setenv("REACHGRASP_TOKEN", bg.token)
    try:
        codes: list = []

        def client():
            try:
                request(bg.url, "/plan", {"scene": scene_path, "steps": 3000, "best": 4})
                codes.append(200)
            except ServiceError as exc:
                codes.append(exc.status)
        threads = [threading.Thread(target=client) for _ in range(3)]
        for t in threads:
            t.start()
        for t in threads:
            t.join()
        assert codes.count(503) >= 1 and codes.count(200) >= 1
        assert request(bg.url, "/health")["in_flight"] == 0
    finally:
        bg.stop()


@pytest.mark.parametrize("body, status, msg", [
    (b"{not json", 400, "not JSON"),
    ({"scene": "x", "steps": 0}, 400, "'steps' must be at least 1"),
    ({"scene": "x", "steps": "many"}, 400, "'steps' must be an integer"),
    ({"scene": "fetch/crowded", "colour": 1}, 400, "unknown plan field"),
    ({"steps": 10}, 400, "'scene' is required"),
    ({"scene": "nope"}, 404, "no scene with id 'nope'"),
    ({"scene": "staubli_barrett/crowded"}, 400, "plans for robot 'fetch'"),
])
def test_bad_requests_get_a_4xx_with_one_line(server, body, status, msg):
    data = body if isinstance(body, bytes) else json.dumps(body).encode()
    req = urllib.request.Request(server + "/plan", data=data, method="POST", headers={
        "Content-Type": "application/json",
        "Authorization": f"Bearer {os.environ['REACHGRASP_TOKEN']}"})
    with pytest.raises(urllib.error.HTTPError) as e:
        urllib.request.urlopen(req, timeout=120)
    assert e.value.code == status
    err = json.loads(e.value.read())["error"]
    assert msg in err and "\n" not in err


def test_a_planner_failure_is_a_500_and_the_server_keeps_serving(server, scene_path,
                                                                  monkeypatch):
    import reachgrasp.workspace.planning as planning

    real = planning.plan_scene

    def broken(ps, **kw):
        if kw["config"].seed == 77:
            raise RuntimeError("kernel exploded")
        return real(ps, **kw)
    monkeypatch.setattr(planning, "plan_scene", broken)
    with pytest.raises(ServiceError, match="500: planner failed: RuntimeError: kernel exploded"):
        _plan(server, scene_path, seed=77)
    assert len(_plan(server, scene_path, seed=1)["grasps"]) == 6


def test_scene_updates_and_ranking(server, scene_path):
    sid = request(server, "/scenes", {"scene": scene_path, "id": "mine"})["id"]
    assert sid == "mine" and "mine" in request(server, "/scenes")["scenes"]
    up = request(server, f"/scenes/{sid}/obstacles",
                 {"type": "box", "name": "new", "size": [0.06, 0.06, 0.2],
                  "xyz": [0.5, -0.25, 0.7]})
    assert up["obstacles"] == ["b", "new"] and up["cells_changed"] >= 0
    up = request(server, f"/scenes/{sid}/obstacles/new", {"xyz": [0.5, -0.3, 0.7]}, method="PUT")
    assert up["obstacles"] == ["b", "new"]
    with pytest.raises(ServiceError, match="404: no obstacle named 'zzz'"):
        request(server, f"/scenes/{sid}/obstacles/zzz", {"xyz": [0, 0, 0]}, method="PUT")
    plan = _plan(server, sid)
    request(server, f"/scenes/{sid}/obstacles/new", method="DELETE")
    assert request(server, "/scenes")["scenes"].count("mine") == 1
    ranked = request(server, "/rank", {"scene": sid, "grasps": plan["grasps"], "verify": True})
    assert len(ranked["grasps"]) == len(plan["grasps"]) and ranked["verified"]


def test_cli_plan_through_the_server(server, scene_path, tmp_path):
    out = tmp_path / "g.json"
    assert main(["plan", "--server", server, "--scene", scene_path, "--steps", str(STEPS),
                 "--best", "6", "-o", str(out), "--quiet"]) == 0
    d = json.loads(out.read_text())
    assert len(d["grasps"]) == 6 and "q" in d["grasps"][0]
    assert main(["plan", "--server", "http://127.0.0.1:9", "--scene", scene_path,
                 "-o", str(out)]) == 2
