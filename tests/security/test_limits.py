"""Limits: budgets, no map builds, rigid poses, ordered scene changes, cancellation on
disconnect and deadline, request timeout, connection cap."""

from __future__ import annotations

import json
import socket
import threading
import time

import numpy as np
import pytest

from reachgrasp.service.limits import ServiceLimits
from reachgrasp.service.server import Background, make_service


@pytest.fixture(scope="module")
def kept(client, data_dir):
    sid = client.call("POST", "/scenes", {"scene": str(data_dir / "scene.yaml"),
                                          "id": "lim"})[1]["id"]
    return sid


def test_rank_length_is_capped(client, kept):
    st, body = client.call("POST", "/rank", {"scene": kept, "grasps": [np.eye(4).tolist()] * 11})
    assert st == 400 and "above this server's limit of 10" in body["error"]


def test_steps_times_restarts_is_capped(client, kept):
    st, body = client.call("POST", "/plan", {"scene": kept, "steps": 1_000_000, "restarts": 5})
    assert st == 400 and "budget of 3,000,000" in body["error"]


def test_planner_limits_come_from_the_one_schema(client, kept):
    from reachgrasp.grasping.limits import LIMITS

    for key, name in [("steps", "steps"), ("seed", "seed"), ("candidates", "candidates"),
                      ("best", "best_size")]:
        hi = LIMITS[name][1]
        st, body = client.call("POST", "/plan", {"scene": kept, key: hi + 1})
        assert st == 400 and f"above the limit {hi:,}" in body["error"], (key, body)


def test_an_unbuilt_map_gets_409_naming_reach_build(client, monkeypatch, tmp_path):
    monkeypatch.setenv("REACHGRASP_CACHE", str(tmp_path))  # an empty cache
    scene = {"robot": "fetch", "reachability": "fetch-dense", "name": "x",
             "object": {"spec": "cylinder:0.03:0.2", "xyz": [0.6, 0.0, 0.7]}}
    t = time.perf_counter()
    st, body = client.call("POST", "/plan", {"scene": scene, "steps": 100})
    assert st == 409 and "reach build" in body["error"] and "--grid fetch-dense" in body["error"]
    assert time.perf_counter() - t < 10 and not any(tmp_path.iterdir())


@pytest.mark.parametrize("pose, msg", [
    (np.diag([2.0, 2.0, 2.0, 1.0]), "not orthonormal"),
    (np.diag([1.0, 0.0, 1.0, 1.0]), "not orthonormal"),
    (np.diag([1.0, 1.0, -1.0, 1.0]), "mirror"),
    ([[1, 0, 0, 1e300], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]], "beyond"),
    ([[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [1, 0, 0, 1]], "bottom row"),
])
def test_put_refuses_non_rigid_poses(client, kept, pose, msg):
    st, body = client.call("PUT", f"/scenes/{kept}/obstacles/b",
                           {"pose": np.asarray(pose).tolist()})
    assert st == 400 and msg in body["error"]
    st, body = client.call("PUT", f"/scenes/{kept}/obstacles/b", {"xyz": [1e300, 0, 0]})
    assert st == 400 and "within" in body["error"]


def test_rank_refuses_non_rigid_poses(client, kept):
    st, body = client.call("POST", "/rank", {"scene": kept,
                                             "grasps": [np.diag([1, 1, -1, 1.0]).tolist()]})
    assert st == 400 and "mirror" in body["error"]


def test_a_reset_during_an_update_is_never_lost(data_dir, coarse_reach):
    """A reset (POST /scenes with an existing id) that arrives while an update runs is
    applied after it: the final scene is the reset one."""
    from reachgrasp.geometry.shapes import Box
    from reachgrasp.service.files import FileAccess
    from reachgrasp.service.state import ServiceState

    st = ServiceState("fetch", FileAccess([data_dir, coarse_reach.parent]))
    path = str(data_dir / "scene.yaml")
    for _ in range(4):
        st.add(path, "x")
        started = threading.Event()

        errors: list[BaseException] = []
        pose = np.eye(4)
        pose[:3, 3] = (0.6, -0.6, 1.5)  # in free space, clear of the robot and the scene

        def slow(ps, started=started, pose=pose):
            started.set()
            time.sleep(0.3)
            return ps.add_obstacle(Box(pose=pose, name="new",
                                       size=np.array([0.05, 0.05, 0.05])))

        def update(errors=errors, slow=slow):
            try:
                st.update("x", slow)
            except BaseException as exc:  # the update itself must succeed
                errors.append(exc)
        up = threading.Thread(target=update)
        up.start()
        started.wait()
        st.add(path, "x")  # the reset, during the update
        up.join()
        assert not errors, errors
        assert [o.name for o in st.get("x")[1].scene.obstacles] == ["b"]


def _raw_plan(client, body: dict) -> socket.socket:
    data = json.dumps(body).encode()
    s = socket.create_connection((client.host, client.port))
    s.sendall(b"POST /plan HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Type: application/json\r\n"
              b"Authorization: Bearer " + client.token.encode() +
              b"\r\nContent-Length: %d\r\n\r\n%s" % (len(data), data))
    return s


def _in_flight(client) -> int:
    return client.call("GET", "/health")[1]["in_flight"]


def test_a_disconnected_client_frees_its_worker_within_a_second(client, kept):
    s = _raw_plan(client, {"scene": kept, "steps": 2_000_000, "restarts": 0,
                           "select": "energy"})
    t0 = time.perf_counter()
    while _in_flight(client) == 0 and time.perf_counter() - t0 < 10:
        time.sleep(0.05)
    time.sleep(0.5)  # planning now
    assert _in_flight(client) == 1
    s.close()
    t = time.perf_counter()
    while _in_flight(client) and time.perf_counter() - t < 10:
        time.sleep(0.02)
    freed = time.perf_counter() - t
    assert _in_flight(client) == 0 and freed < 1.0, freed


def test_a_request_past_its_deadline_gets_504(data_dir, coarse_reach):
    from service_helpers import Client

    app, _ = make_service("fetch", workers=1, queue=1, warm=False,
                          limits=ServiceLimits(deadline_s=0.5),
                          data_dirs=[data_dir, coarse_reach.parent])
    bg = Background(app)
    try:
        c = Client(bg.url, bg.token)
        t = time.perf_counter()
        st, body = c.call("POST", "/plan", {"scene": str(data_dir / "scene.yaml"),
                                            "steps": 1_500_000, "restarts": 0,
                                            "select": "energy"})
        assert st == 504 and "deadline of 0.5 s" in body["error"]
        assert time.perf_counter() - t < 20  # (the scene is prepared first)
        assert c.call("GET", "/health")[1]["in_flight"] == 0
    finally:
        bg.stop()


def test_a_silent_or_slow_client_is_dropped(client):
    t = time.perf_counter()
    s = socket.create_connection((client.host, client.port))
    s.settimeout(10)
    assert s.recv(100) == b""  # closed by the server, nothing sent
    assert 0.8 < time.perf_counter() - t < 3
    s.close()
    s = socket.create_connection((client.host, client.port))  # one byte at a time
    t = time.perf_counter()
    closed = False
    for ch in b"GET /health HTTP/1.1\r\nHost: 127.0.0.1\r\nX-Slow: " + b"a" * 200:
        try:
            s.send(bytes([ch]))
        except OSError:
            closed = True
            break
        time.sleep(0.05)
        if time.perf_counter() - t > 4:
            break
    if not closed:
        s.settimeout(5)
        try:
            closed = s.recv(100) == b""
        except OSError:
            closed = True
    assert closed and time.perf_counter() - t < 4
    s.close()


def test_idle_connections_beyond_the_cap_do_not_block_health(client):
    socks = [socket.create_connection((client.host, client.port)) for _ in range(120)]
    try:
        t = time.perf_counter()
        st, _ = client.call("GET", "/health", timeout=5)
        assert st == 200 and time.perf_counter() - t < 1.0
    finally:
        for s in socks:
            s.close()


def test_a_keep_alive_connection_serves_several_requests(client):
    import http.client

    c = http.client.HTTPConnection(client.host, client.port, timeout=10)
    for _ in range(3):
        c.request("GET", "/health", headers={"Authorization": f"Bearer {client.token}"})
        r = c.getresponse()
        assert r.status == 200
        r.read()
    c.close()
