"""The front door: token, Host (DNS rebinding), Origin, content type, body size, JSON depth."""

from __future__ import annotations

import http.client
import json

import pytest

from reachgrasp.service.guard import host_name


def test_health_needs_the_token(client):
    assert client.call("GET", "/health")[0] == 200
    st, body = client.call("GET", "/health", token=False)
    assert st == 401 and "Bearer" in body["error"]
    st, _ = client.call("GET", "/health", token=False,
                        headers={"Authorization": "Bearer " + "x" * len(client.token)})
    assert st == 401
    st, _ = client.call("GET", "/health", token=False,
                        headers={"Authorization": f"Basic {client.token}"})
    assert st == 401
    # a prefix of the token is not the token
    st, _ = client.call("GET", "/health", token=False,
                        headers={"Authorization": f"Bearer {client.token[:-1]}"})
    assert st == 401


def test_every_route_needs_the_token(client):
    for method, path in [("POST", "/plan"), ("POST", "/rank"), ("POST", "/scenes"),
                         ("GET", "/scenes"), ("DELETE", "/scenes/x"),
                         ("POST", "/scenes/x/obstacles"), ("PUT", "/scenes/x/obstacles/b")]:
        st, _ = client.call(method, path, {"scene": "fetch/crowded"}, token=False)
        assert st == 401, (method, path)


@pytest.mark.parametrize("host", ["evil.example", "evil.example:8642", "127.0.0.2",
                                  "localhost.evil.example", ""])
def test_a_foreign_host_header_is_refused(client, host):
    st, body = client.call("GET", "/health", headers={"Host": host})
    assert st == 403 and "host" in body["error"]


def test_loopback_names_are_accepted(client):
    for host in ["localhost", f"localhost:{client.port}", f"127.0.0.1:{client.port}",
                 f"[::1]:{client.port}"]:
        assert client.call("GET", "/health", headers={"Host": host})[0] == 200


@pytest.mark.parametrize("origin", ["http://evil.example", "null", "http://localhost:1"])
def test_a_foreign_origin_is_refused(client, origin):
    st, body = client.call("POST", "/plan", {"scene": "fetch/crowded"},
                           headers={"Origin": origin})
    assert st == 403 and "cross-origin" in body["error"]


def test_the_own_origin_is_accepted(client):
    st, _ = client.call("GET", "/health",
                        headers={"Origin": f"http://127.0.0.1:{client.port}"})
    assert st == 200


@pytest.mark.parametrize("ctype", ["text/plain", "application/x-www-form-urlencoded",
                                   "multipart/form-data; boundary=x", ""])
def test_only_json_bodies_are_accepted(client, ctype):
    st, body = client.call("POST", "/plan", b'{"scene": "fetch/crowded"}',
                           headers={"Content-Type": ctype})
    assert st == 415 and "application/json" in body["error"]


def test_a_body_above_the_limit_is_refused_before_it_is_read(client):
    big = json.dumps({"scene": "x", "pad": "a" * 300_000}).encode()
    st, body = client.call("POST", "/plan", big)
    assert st == 413 and "above the limit" in body["error"]


def test_a_chunked_body_above_the_limit_is_refused(client):
    c = http.client.HTTPConnection(client.host, client.port, timeout=30)
    c.putrequest("POST", "/plan")
    c.putheader("Authorization", f"Bearer {client.token}")
    c.putheader("Content-Type", "application/json")
    c.putheader("Transfer-Encoding", "chunked")
    c.endheaders()
    try:
        for _ in range(30):
            chunk = b"[" * 10_000
            c.send(b"%x\r\n%s\r\n" % (len(chunk), chunk))
        c.send(b"0\r\n\r\n")
    except OSError:  # the server may close as soon as it has answered
        pass
    r = c.getresponse()
    assert r.status == 413
    c.close()


@pytest.mark.parametrize("depth", [33, 1000, 100_000])
def test_deep_json_is_a_400_not_a_500(client, depth):
    st, body = client.call("POST", "/plan", b"[" * depth + b"]" * depth)
    assert st == 400 and "nests deeper than 32" in body["error"]


def test_json_at_the_depth_limit_is_parsed(client):
    nested: list = []
    for _ in range(30):  # the body object, then 31 lists: 32 levels
        nested = [nested]
    st, ans = client.call("POST", "/plan", {"scene": "nope", "select": nested})
    assert st == 400 and "'select' must be one of" in ans["error"]


def test_no_auth_serves_without_a_token():
    from reachgrasp.service.server import Background, make_service

    app, _ = make_service("fetch", workers=1, queue=0, warm=False, auth=False)
    bg = Background(app)
    try:
        from service_helpers import Client

        st, body = Client(bg.url, None).call("GET", "/health")
        assert st == 200 and body["status"] == "ok"
    finally:
        bg.stop()


@pytest.mark.parametrize("value, name", [("127.0.0.1:80", "127.0.0.1"), ("[::1]:8", "::1"),
                                         ("LOCALHOST", "localhost"), ("::1", "::1")])
def test_host_names(value, name):
    assert host_name(value) == name
