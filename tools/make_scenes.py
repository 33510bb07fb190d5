"""Write the bundled evaluation scenes (src/reachgrasp/workspace/scenes/ROBOT/*.yaml).

For each robot: 4 objects x 9 hard poses (at the edge of the workspace or very close to the
robot), each with 2 runtime obstacles near the target, plus one crowded scene. Deterministic;
rerun after changing the layout: ``python tools/make_scenes.py``.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import yaml

OUT = Path(__file__).resolve().parents[1] / "src" / "reachgrasp" / "workspace" / "scenes"
# Two YCB objects and the paper's two: a Pringles can and a shaving-cream bottle (stand-ins
# from robots-and-objects.md). A mug (9.5 cm tall) was tried and dropped: on the Staubli
# table, level with the arm's base, even IK-checked selection found <= 45% reachable grasps
# for it, so it measured the cell, not the planners.
OBJECTS = {"mustard": "ycb:006_mustard_bottle", "bleach": "ycb:021_bleach_cleanser",
           "pringles": "cylinder:0.0375:0.25", "shaving": "cylinder:0.03:0.18"}

# Fetch: (x, y, table height) of the object, base_link frame. Close, far, sides, low, high.
FETCH_POSES = [(0.42, 0.00, 0.75), (0.86, 0.00, 0.75), (0.76, 0.40, 0.75), (0.76, -0.40, 0.75),
               (0.50, 0.55, 0.55), (0.50, -0.55, 0.55), (0.70, 0.00, 1.05), (0.80, 0.25, 0.50),
               (0.42, -0.30, 0.95)]
# Staubli cell: (x, y) on the table top (z = 0 in base_link); walls at x -0.45 / 1.05, y +-0.65.
STAUBLI_POSES = [(0.25, 0.25), (0.25, -0.30), (0.80, 0.00), (0.75, 0.40), (0.75, -0.40),
                 (0.50, 0.50), (0.50, -0.50), (0.35, 0.00), (0.62, 0.28)]


def _r(v):
    return [round(float(x), 4) for x in v]


def obstacles_near(rng, x, y, z, k=2, spread=0.16):
    out = []
    angles = rng.uniform(0, 2 * np.pi) + np.arange(k) * 2 * np.pi / k + rng.uniform(-0.4, 0.4, k)
    for i, a in enumerate(angles):
        d = spread + rng.uniform(-0.02, 0.03)
        ox, oy = x + d * np.cos(a), y + d * np.sin(a)
        if i % 2 == 0:
            h = rng.uniform(0.15, 0.28)
            out.append({"type": "box", "name": f"box{i}", "size": _r([0.07, 0.07, h]),
                        "xyz": _r([ox, oy, z + h / 2]), "rpy": _r([0, 0, rng.uniform(0, 1.5)])})
        else:
            h = rng.uniform(0.12, 0.22)
            out.append({"type": "cylinder", "name": f"can{i}", "radius": 0.035,
                        "length": _r([h])[0],
                        "xyz": _r([ox, oy, z + h / 2])})
    return out


def fetch_scene(name, spec, x, y, zt, rng, k=2):
    near, far = x - 0.12, x + 0.45
    table = {"type": "box", "name": "table", "size": _r([far - near, 1.0, zt]),
             "xyz": _r([(near + far) / 2, y, zt / 2])}
    return {"name": f"fetch/{name}", "robot": "fetch", "reachability": "fetch-paper",
            "hand": "fetch_gripper",
            "object": {"spec": spec, "xyz": _r([x, y, zt]), "rpy": _r([0, 0, rng.uniform(-3, 3)])},
            "table": table, "obstacles": obstacles_near(rng, x, y, zt, k)}


def staubli_scene(name, spec, x, y, rng, k=2):
    return {"name": f"staubli_barrett/{name}", "robot": "staubli_barrett",
            "reachability": "staubli-barrett-paper", "hand": "barrett",
            "object": {"spec": spec, "xyz": _r([x, y, 0.0]), "rpy": _r([0, 0, rng.uniform(-3, 3)])},
            "obstacles": obstacles_near(rng, x, y, 0.0, k)}


def main():
    rng = np.random.default_rng(2018)
    for robot in ("fetch", "staubli_barrett"):
        d = OUT / robot
        d.mkdir(parents=True, exist_ok=True)
        for f in d.glob("*.yaml"):
            f.unlink()
        poses = FETCH_POSES if robot == "fetch" else STAUBLI_POSES
        for oname, spec in OBJECTS.items():
            for i, p in enumerate(poses):
                name = f"{oname}_{i}"
                sc = fetch_scene(name, spec, *p, rng) if robot == "fetch" else \
                    staubli_scene(name, spec, *p, rng)
                (d / f"{name}.yaml").write_text(yaml.safe_dump(sc, sort_keys=False))
        crowded = fetch_scene("crowded", OBJECTS["pringles"], 0.75, 0.1, 0.75, rng, k=6) \
            if robot == "fetch" else staubli_scene("crowded", OBJECTS["pringles"], 0.55, 0.15,
                                                   rng, k=6)
        (d / "crowded.yaml").write_text(yaml.safe_dump(crowded, sort_keys=False))
        print(f"{robot}: {len(list(d.glob('*.yaml')))} scenes in {d}")


if __name__ == "__main__":
    main()
