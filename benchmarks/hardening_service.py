"""Hardening targets of issue 30 for ``reachgrasp serve``, measured on 127.0.0.1.

Each server runs in a process of its own (this file with ``--serve MODE``); the clients are
this process and, for the idle sockets, child processes of it. Everything is loopback only,
every loop is bounded and every child stops by itself.

1. Auth's cost: p50 latency of ``GET /health`` on keep-alive connections, servers with and
   without a token running side by side, requests alternating one by one; and the front
   door's own time per request, called in-process without the network.
2. N idle connections (default 20,000, from two client processes so that each stays under
   its open-files limit), then ``GET /health`` from a fresh connection: latency p50 / max.
3. 200 spellings of one scene path (``/./`` repeated, ``//``): the server's RSS growth.
4. Files outside the allow-list (/etc/shadow, /proc/self/environ, a symlink): status, and
   whether any line of the file comes back.
5. A client that disconnects during a 1,000,000-step plan: seconds until ``in_flight`` is 0.

Peer: the same requests against another copy's server (``--peer-src``, e.g. a copy of main
before the hardening; it takes no token and reads any file).

    python benchmarks/hardening.py --part service [--quick] [--peer-src ../base/src]
"""

from __future__ import annotations

import http.client
import json
import os
import socket
import statistics
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path

TOKEN = "bench-token-0123456789abcdef0123456789"
SCENE = "fetch/crowded"


# ---------------------------------------------------------------------------- the servers
def serve(mode: str, port_file: str, lifetime: float) -> None:
    """Child process: run one server (``auth``, ``noauth`` or ``peer``) until ``lifetime``
    seconds have passed or it is killed; write its port to ``port_file``."""
    import uvicorn

    from reachgrasp.service.server import make_service

    if mode == "peer":  # the older API: no token, no limits
        app, _ = make_service("fetch", 2, 8, warm=False)
        cfg = uvicorn.Config(app, host="127.0.0.1", port=0, log_level="critical",
                             access_log=False)
    else:
        from reachgrasp.service.server import uvicorn_config

        app, _ = make_service("fetch", 2, 8, warm=False, auth=mode == "auth", token=TOKEN)
        cfg = uvicorn_config(app, "127.0.0.1", 0, app.limits)
        cfg.log_level = "critical"
    server = uvicorn.Server(cfg)
    threading.Timer(lifetime, lambda: setattr(server, "should_exit", True)).start()
    th = threading.Thread(target=server.run, daemon=True)
    th.start()
    while not server.started:
        time.sleep(0.02)
        if not th.is_alive():
            sys.exit(1)
    port = server.servers[0].sockets[0].getsockname()[1]
    Path(port_file).write_text(str(port))
    th.join()
    os._exit(0)


class Server:
    """A server child process: ``port``, ``pid``, ``headers``; ``rss_mb()``; ``stop()``."""

    def __init__(self, mode: str, src: str | None, lifetime: float = 900.0) -> None:
        self.mode = mode
        fd, self._pf = tempfile.mkstemp(suffix=".port")
        os.close(fd)
        os.unlink(self._pf)
        env = dict(os.environ, PYTHONUNBUFFERED="1")
        if src:
            env["PYTHONPATH"] = src
        self.proc = subprocess.Popen([sys.executable, __file__, "--serve", mode,
                                      "--port-file", self._pf, "--lifetime", str(lifetime)],
                                     env=env, stdout=subprocess.DEVNULL,
                                     stderr=subprocess.DEVNULL)
        t0 = time.monotonic()
        while not Path(self._pf).exists() or not Path(self._pf).read_text():
            if self.proc.poll() is not None or time.monotonic() - t0 > 180:
                raise RuntimeError(f"the {mode} server did not start")
            time.sleep(0.1)
        self.port = int(Path(self._pf).read_text())
        self.pid = self.proc.pid
        self.headers = {"Content-Type": "application/json"}
        if mode == "auth":
            self.headers["Authorization"] = f"Bearer {TOKEN}"

    def call(self, method: str, path: str, body=None, timeout: float = 120.0):
        c = http.client.HTTPConnection("127.0.0.1", self.port, timeout=timeout)
        try:
            c.request(method, path, None if body is None else json.dumps(body).encode(),
                      self.headers)
            r = c.getresponse()
            return r.status, r.read()
        finally:
            c.close()

    def rss_mb(self) -> float:
        for line in Path(f"/proc/{self.pid}/status").read_text().splitlines():
            if line.startswith("VmRSS:"):
                return int(line.split()[1]) / 1024
        return float("nan")

    def stop(self) -> None:
        self.proc.kill()
        self.proc.wait()
        Path(self._pf).unlink(missing_ok=True)


# ---------------------------------------------------------------------------- 1. auth cost
def auth_cost(n: int, rounds: int) -> dict:
    """p50 of GET /health with and without a token (servers side by side, interleaved),
    and the front door's in-process time per request."""
    servers = {m: Server(m, None) for m in ("auth", "noauth")}
    try:
        lat: dict[str, list[float]] = {m: [] for m in servers}
        conns = {m: http.client.HTTPConnection("127.0.0.1", s.port, timeout=30)
                 for m, s in servers.items()}
        order = list(servers)
        for i in range(n * rounds):  # alternate request by request, each first in turn
            for m in (order if i % 2 else order[::-1]):
                s, c = servers[m], conns[m]
                t = time.perf_counter()
                c.request("GET", "/health", headers=s.headers)
                r = c.getresponse()
                r.read()
                lat[m].append(time.perf_counter() - t)
                assert r.status == 200, r.status
    finally:
        for s in servers.values():
            s.stop()
    p50 = {m: statistics.median(v) * 1e3 for m, v in lat.items()}
    return {"p50_ms": p50, "cost_ms": p50["auth"] - p50["noauth"], "n": n * rounds,
            "guard_us": guard_in_process()}


def guard_in_process(n: int = 20000) -> dict:
    """Microseconds per request through the Guard alone (an app that answers nothing)."""
    import asyncio

    from reachgrasp.service.guard import Guard
    from reachgrasp.service.limits import Access, ServiceLimits

    async def app(scope, receive, send):
        return None

    async def send(msg):
        return None

    async def receive():
        return {"type": "http.request", "body": b"", "more_body": False}

    out = {}
    for label, token in (("auth", TOKEN), ("noauth", None)):
        g = Guard(app, Access(token=token), ServiceLimits())
        headers = [(b"host", b"127.0.0.1:8642")]
        if token:
            headers.append((b"authorization", b"Bearer " + token.encode()))
        scope = {"type": "http", "method": "GET", "path": "/health", "headers": headers}

        async def loop(g=g, scope=scope):
            t = time.perf_counter()
            for _ in range(n):
                await g(scope, receive, send)
            return (time.perf_counter() - t) / n * 1e6
        out[label] = min(asyncio.run(loop()) for _ in range(3))
    return out


# ---------------------------------------------------------------------------- 2. idle sockets
def hold_idle(port: int, n: int, seconds: float, ready_file: str) -> None:
    """Child process: open ``n`` idle connections, report, hold them ``seconds``, exit."""
    import resource

    soft, hard = resource.getrlimit(resource.RLIMIT_NOFILE)
    resource.setrlimit(resource.RLIMIT_NOFILE, (min(hard, max(soft, n + 64)), hard))
    socks, failed = [], 0
    t_end = time.monotonic() + seconds
    for _ in range(n):
        s = socket.socket()
        s.settimeout(3)
        try:
            s.connect(("127.0.0.1", port))
            socks.append(s)
        except OSError:
            failed += 1
            s.close()
        if time.monotonic() > t_end:
            break
    Path(ready_file).write_text(json.dumps({"open": len(socks), "failed": failed}))
    while time.monotonic() < t_end:
        time.sleep(0.2)
    os._exit(0)


def idle_connections(server: Server, n: int, hold: float = 120.0) -> dict:
    """Health latency (fresh connections) while ``n`` idle sockets were opened against it."""
    import resource

    soft, hard = resource.getrlimit(resource.RLIMIT_NOFILE)
    per = min(n // 2 + n % 2, hard - 64) if n > 1 else n
    parts = [per, n - per] if n > 1 else [n]
    tmp = tempfile.mkdtemp()
    kids, files = [], []
    during: list[float] = []  # health latencies while the sockets are being opened
    flood = threading.Event()

    def probe() -> None:
        while not flood.is_set():
            t = time.perf_counter()
            try:
                server.call("GET", "/health", timeout=10)
            except OSError:
                pass
            during.append(time.perf_counter() - t)
            flood.wait(0.5)
    prober = threading.Thread(target=probe)
    t0 = time.perf_counter()
    prober.start()
    for i, k in enumerate(parts):
        f = os.path.join(tmp, f"ready{i}")
        files.append(f)
        kids.append(subprocess.Popen([sys.executable, __file__, "--hold", str(server.port),
                                      str(k), str(hold), f]))
    while not all(os.path.exists(f) for f in files) and time.perf_counter() - t0 < hold:
        time.sleep(0.1)
    flood.set()
    prober.join()
    opened = [json.loads(Path(f).read_text()) for f in files if os.path.exists(f)]
    connect_s = time.perf_counter() - t0
    lat, errors = [], 0
    for _ in range(20):
        t = time.perf_counter()
        try:
            st, _ = server.call("GET", "/health", timeout=5)
            if st != 200:
                errors += 1
        except OSError:
            errors += 1
        lat.append(time.perf_counter() - t)
        time.sleep(0.05)
    for k in kids:
        k.kill()
        k.wait()
    return {"asked": n, "clients": parts, "fd_hard": hard,
            "opened": sum(o["open"] for o in opened),
            "connect_failed": sum(o["failed"] for o in opened), "connect_s": connect_s,
            "health_p50_s": statistics.median(lat), "health_max_s": max(lat),
            "health_errors": errors, "during_p50_s": statistics.median(during),
            "during_max_s": max(during), "during_n": len(during)}


# ---------------------------------------------------------------------------- 3. spellings
def spellings(server: Server, n: int) -> dict:
    from reachgrasp.workspace.scene import bundled_scenes

    real = str(bundled_scenes()[SCENE])  # under the bundled data: allowed by default
    folder, name = os.path.split(real)
    forms = [folder + "/." * i + "/" + name for i in range(1, n // 2 + 1)] + \
        [folder + "/" * (i + 1) + name for i in range(1, n - n // 2 + 1)]
    st, _ = server.call("POST", "/rank", {"scene": real, "grasps": []}, timeout=1800)
    rss0 = server.rss_mb()
    codes: dict[int, int] = {}
    t = time.perf_counter()
    for f in forms:
        st, _ = server.call("POST", "/rank", {"scene": f, "grasps": []}, timeout=300)
        codes[st] = codes.get(st, 0) + 1
    return {"n": len(forms), "rss_growth_mb": server.rss_mb() - rss0, "codes": codes,
            "seconds": time.perf_counter() - t}


# ---------------------------------------------------------------------------- 4. allow-list
def outside(server: Server, tmp: Path) -> list[tuple]:
    secret = tmp / "private.yaml"
    secret.write_text("robot: fetch\ndb_password: hunter2\nname: {db_password: hunter2}\n")
    link = tmp / "link.yaml"
    link.symlink_to(secret)
    rows = []
    for label, path in [("/etc/shadow", "/etc/shadow"), ("/etc/passwd", "/etc/passwd"),
                        ("/proc/self/environ", "/proc/self/environ"),
                        ("private YAML", str(secret)), ("symlink to it", str(link)),
                        ("missing file", "/nonexistent/x.yaml")]:
        st, body = server.call("POST", "/plan", {"scene": path, "steps": 100}, timeout=1800)
        text = body.decode(errors="replace")
        lines = []
        try:
            lines = [ln for ln in Path(path).read_text(errors="replace").splitlines()
                     if len(ln) > 6]
        except OSError:
            pass
        leaked = "hunter2" in text or any(ln in text for ln in lines)
        rows.append((label, st, leaked, json.loads(body).get("error", "")[:70]))
    return rows


# ---------------------------------------------------------------------------- 5. disconnect
def disconnect(server: Server, steps: int = 1_000_000, wait: float = 30.0) -> dict:
    def in_flight() -> int:
        return json.loads(server.call("GET", "/health")[1])["in_flight"]
    server.call("POST", "/plan", {"scene": SCENE, "steps": 200, "restarts": 0,
                                  "select": "energy"}, timeout=1800)  # scene prepared, warm
    body = json.dumps({"scene": SCENE, "steps": steps, "restarts": 0,
                       "select": "energy"}).encode()
    head = "".join(f"{k}: {v}\r\n" for k, v in server.headers.items())
    s = socket.create_connection(("127.0.0.1", server.port))
    s.sendall(f"POST /plan HTTP/1.1\r\nHost: 127.0.0.1\r\n{head}Content-Length: "
              f"{len(body)}\r\n\r\n".encode() + body)
    t0 = time.perf_counter()
    while in_flight() == 0 and time.perf_counter() - t0 < 60:
        time.sleep(0.05)
    time.sleep(1.0)
    busy = in_flight()
    s.close()
    t = time.perf_counter()
    while in_flight() and time.perf_counter() - t < wait:
        time.sleep(0.02)
    return {"busy_before": busy, "freed_s": time.perf_counter() - t, "freed": in_flight() == 0}


# ---------------------------------------------------------------------------- report
def run(quick: bool, peer_src: str | None, parts: str = "auth,idle,spell,files,cancel",
        peer_spellings: int = 20) -> None:
    """Print the tables of ``parts`` (comma-separated)."""
    n_idle = 2000 if quick else 20000
    n_spell = 40 if quick else 200
    if "auth" not in parts:
        return _rest(quick, peer_src, parts, n_idle, n_spell, peer_spellings)
    r = auth_cost(n=100 if quick else 500, rounds=4 if quick else 10)
    print("\nAuth cost (GET /health, keep-alive, interleaved; same run)")
    print("| server | p50 ms |\n|---|---|")
    for m, v in r["p50_ms"].items():
        print(f"| {'token' if m == 'auth' else 'no token (--no-auth)'} | {v:.3f} |")
    g = r["guard_us"]
    print(f"auth adds {r['cost_ms']:+.3f} ms to the p50 ({r['n']} requests each); the front "
          f"door alone: {g['auth']:.2f} us with a token, {g['noauth']:.2f} us without")
    _rest(quick, peer_src, parts, n_idle, n_spell, peer_spellings)


def _rest(quick, peer_src, parts, n_idle, n_spell, peer_spellings) -> None:
    copies = [("ours", None)] + ([("peer", peer_src)] if peer_src else [])
    if "idle" in parts:
        _idle_table(copies, n_idle)
    if "spell" in parts:
        _spell_table(copies, n_spell, peer_spellings)
    if "files" in parts:
        _files_table(copies)
    if "cancel" in parts:
        _cancel_table(copies)


def _idle_table(copies, n_idle) -> None:
    print(f"\n{n_idle:,} idle connections, then GET /health from a fresh connection (20x); "
          "and every 0.5 s while they were being opened")
    print("| copy | opened | seconds to open | health p50 s | health max s | health errors | "
          "while opening: n, p50 s, max s |\n|---|---|---|---|---|---|---|")
    for name, src in copies:
        s = Server("auth" if src is None else "peer", src)
        try:
            x = idle_connections(s, n_idle)
        finally:
            s.stop()
        print(f"| {name} | {x['opened']:,} ({x['connect_failed']} failed) | "
              f"{x['connect_s']:.1f} | {x['health_p50_s']:.3f} | {x['health_max_s']:.3f} | "
              f"{x['health_errors']} | {x['during_n']}, {x['during_p50_s']:.3f}, "
              f"{x['during_max_s']:.3f} |")
    print(f"(two client processes of {x['clients']} sockets: the open-files hard limit is "
          f"{x['fd_hard']:,} per process)")


def _spell_table(copies, n_spell, peer_spellings) -> None:
    print(f"\n{n_spell} spellings of one scene path (POST /rank, no grasps): server RSS")
    print("| copy | growth MB | statuses | seconds |\n|---|---|---|---|")
    for name, src in copies:
        s = Server("auth" if src is None else "peer", src)
        try:
            x = spellings(s, n_spell if src is None else min(n_spell, peer_spellings))
        finally:
            s.stop()
        print(f"| {name} ({x['n']}) | {x['rss_growth_mb']:.1f} | {x['codes']} | "
              f"{x['seconds']:.1f} |", flush=True)


def _files_table(copies) -> None:
    print("\nFiles outside the allow-list (POST /plan)")
    print("| copy | file | status | content in the answer | error |\n|---|---|---|---|---|")
    for name, src in copies:
        s = Server("auth" if src is None else "peer", src)
        try:
            with tempfile.TemporaryDirectory() as t:
                for label, st, leaked, err in outside(s, Path(t)):
                    print(f"| {name} | {label} | {st} | {leaked} | {err} |")
        finally:
            s.stop()


def _cancel_table(copies) -> None:
    print("\nA client disconnects 1 s into a 1,000,000-step plan (the peer's largest)")
    print("| copy | busy before | worker freed | seconds to free |\n|---|---|---|---|")
    for name, src in copies:
        s = Server("auth" if src is None else "peer", src)
        try:
            x = disconnect(s)
        finally:
            s.stop()
        print(f"| {name} | {x['busy_before']} | {x['freed']} | "
              f"{x['freed_s']:.2f}{'' if x['freed'] else ' (gave up)'} |")


if __name__ == "__main__":
    if sys.argv[1:2] == ["--serve"]:
        serve(sys.argv[2], sys.argv[4], float(sys.argv[6]))
    elif sys.argv[1:2] == ["--hold"]:
        hold_idle(int(sys.argv[2]), int(sys.argv[3]), float(sys.argv[4]), sys.argv[5])
    else:
        run("--quick" in sys.argv, None)  # the ours-only tables; see hardening.py
