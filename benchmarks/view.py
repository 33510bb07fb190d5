"""Benchmark: the scene view's start-up and its responsiveness with many grasps on screen.

Peer: the same scene with a single grasp (the cost a grasp adds is the difference). Grasps
come from the planner in ``--scene`` (``--best`` of them, IK-checked), repeated to reach 100.

* ``reachgrasp view`` as a user runs it: seconds from the process start to the URL line
  (median and largest of ``--repeats`` runs; warm caches: the second run onwards);
* in-process: building the view data, loading it into the server, one grasp selection
  (server side: arm pose, 100 grasp opacities, approach line);
* in headless Chromium (software WebGL, SwiftShader, 1024 x 768 window): the page's frame
  rate over 3 s (requestAnimationFrame, read through the DevTools protocol), and selection
  to a finished 1024 x 768 picture of the new state (median of ``--repeats``; includes the
  renderer's 0.3 s settle wait).

    python benchmarks/view.py [--scene fetch/crowded] [--repeats 5]
"""

from __future__ import annotations

import argparse
import json
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path


def _grasps(scene_name: str, n: int, best: int) -> dict:
    from reachgrasp.grasping.planner import PlannerConfig
    from reachgrasp.workspace.planning import plan_scene
    from reachgrasp.workspace.prepare import prepare
    from reachgrasp.workspace.scene import load_scene

    ps = prepare(load_scene(scene_name))
    cfg = PlannerConfig(steps=5000, seed=0, best_size=best)
    d = plan_scene(ps, config=cfg, select="verified").to_dict()
    base = d["grasps"]
    d["grasps"] = [dict(base[i % len(base)]) for i in range(n)]
    return d


def _cli_ready(path: Path, repeats: int) -> list[float]:
    out = []
    for _ in range(repeats + 1):  # the first run warms the file caches
        t0 = time.perf_counter()
        p = subprocess.Popen([sys.executable, "-m", "reachgrasp", "view", "--grasps", str(path),
                              "--port", "0"], stdout=subprocess.PIPE, text=True)
        line = p.stdout.readline()
        out.append(time.perf_counter() - t0)
        p.terminate()
        p.wait()
        if "view ready" not in line:
            raise SystemExit(f"view did not start: {line!r}")
    return out[1:]


FPS_JS = ("new Promise(r => { let n = 0; const t0 = performance.now(); function f() { n++; "
          "if (performance.now() - t0 < 3000) requestAnimationFrame(f); else "
          "r(n / ((performance.now() - t0) / 1000)); } requestAnimationFrame(f); })")


def _page_fps(browser) -> float:
    """Frames per second of the page, evaluated in it over the DevTools protocol."""
    import urllib.request

    from websockets.sync.client import connect

    port = None
    for _ in range(100):
        text = (Path(browser._profile) / "DevToolsActivePort")
        if text.is_file() and text.read_text().strip():
            port = int(text.read_text().split()[0])
            break
        time.sleep(0.1)
    pages = json.loads(urllib.request.urlopen(f"http://127.0.0.1:{port}/json", timeout=10).read())
    ws = next(p["webSocketDebuggerUrl"] for p in pages if p.get("type") == "page")
    with connect(ws, max_size=None) as c:
        c.send(json.dumps({"id": 1, "method": "Runtime.evaluate",
                           "params": {"expression": FPS_JS, "awaitPromise": True}}))
        while True:
            msg = json.loads(c.recv(timeout=30))
            if msg.get("id") == 1:
                return float(msg["result"]["result"]["value"])


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scene", default="fetch/crowded")
    ap.add_argument("--best", type=int, default=20, help="grasps planned (then repeated)")
    ap.add_argument("--repeats", type=int, default=5)
    args = ap.parse_args(argv)

    from reachgrasp.viewers.headless import SceneRenderer, find_chromium
    from reachgrasp.viewers.records import read_grasps
    from reachgrasp.viewers.scene_view import build_view
    from reachgrasp.viewers.viser_app import ViewApp
    from reachgrasp.workspace.scene import load_scene

    scene = load_scene(args.scene)
    full = _grasps(args.scene, 100, args.best)
    tmp = Path(tempfile.mkdtemp(prefix="view-bench-"))
    rows = []
    for n in (1, 20, 100):
        d = dict(full, grasps=full["grasps"][:n])
        path = tmp / f"g{n}.json"
        path.write_text(json.dumps(d))
        ready = _cli_ready(path, args.repeats)
        t = time.perf_counter()
        view = build_view(scene, read_grasps(path))
        t_build = time.perf_counter() - t
        t = time.perf_counter()
        app = ViewApp(view, port=0)
        t_load = time.perf_counter() - t
        sel = []
        for k in range(args.repeats * 4):
            t = time.perf_counter()
            app.select((k + 1) % n if n > 1 else 0)
            sel.append(time.perf_counter() - t)
        app.close()
        shot = fps = float("nan")
        if find_chromium() is not None:
            with SceneRenderer(1024, 768, extra_flags=("--remote-debugging-port=0",)) as r:
                r.show(view, 0)
                r.capture()
                fps = _page_fps(r.browser)
                ts = []
                for k in range(args.repeats):
                    t = time.perf_counter()
                    r.app.select((k + 1) % n if n > 1 else None)
                    r.capture()
                    ts.append(time.perf_counter() - t)
                shot = statistics.median(ts)
        rows.append((n, statistics.median(ready), max(ready), t_build, t_load,
                     1000 * statistics.median(sel), fps, shot))
    print(f"scene {args.scene}; peer: the same scene with 1 grasp\n")
    print("| grasps | view ready (process start to URL), median / max s | build view s "
          "| load into server s | select ms (server) | page frames/s | select + picture s |")
    print("|---|---|---|---|---|---|---|")
    for n, rm, rx, b, lo, s, f, sh in rows:
        print(f"| {n} | {rm:.2f} / {rx:.2f} | {b:.3f} | {lo:.3f} | {s:.1f} | {f:.1f} | "
              f"{sh:.2f} |")


if __name__ == "__main__":
    main()
