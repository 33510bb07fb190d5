"""Base placement for the Fetch in rooms made from the bundled scenes, against two baselines.

A room: a bundled Fetch scene's table, obstacles and object moved by a random floor pose
(x, y in [-1, 1] m, yaw free), four walls 1.3 m beyond the table on every side, and a chair
(0.45 x 0.45 x 0.9 m box) beside one end of the table. The base may stand anywhere in the
room, any yaw. Per room and method, success is: the first useful grasp's arm configuration
``q`` reaches its link pose from its base pose (FK of the full robot within 2 mm / 0.01 rad),
the robot at ``q`` and in its ready pose is clear of the room (its own collision model:
base, torso, head, arm against table, obstacles, walls and chair), and the grasp holds in
the hand lift test (MuJoCo, the project's default contact). Methods:

* ``ours``: :func:`reachgrasp.workspace.base_placement.place_base` (inverse reachability
  from the map, footprint, the fixed-base pipeline at the best base poses);
* ``naive``: random base poses in the room (uniform x, y, yaw; those whose footprint or
  ready pose collides drawn again, not planned), each planned with the fixed-base planner
  until one gives a useful grasp (at most ``--naive-tries`` poses, a pose whose object lies
  outside the map's workspace counted, and ``--naive-seconds`` per room);
* ``standoff``: stand 0.45 m from the table edge nearest the object, on the line through
  the object normal to that edge, facing the object; one fixed-base plan.

Times are warm, in process (after one warm-up room), wall seconds for the base pose and 20
useful grasps; ``CPU s`` is the process's CPU time (all threads) of the method and its
success check together. The CLI time is ``reachgrasp plan --scene ROOM`` as a new process,
per room, for a few rooms.

    nice python benchmarks/base_placement.py                   # 20 rooms
    nice python benchmarks/base_placement.py --quick           # 3 rooms, no CLI runs
"""

from __future__ import annotations

import argparse
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
import yaml

from reachgrasp.picking.execution import ExecutionConfig, Picker
from reachgrasp.robots.kinematics import frame_poses
from reachgrasp.transforms import invert, pose_to_xyz_rpy, rotation_angle
from reachgrasp.workspace import resources
from reachgrasp.workspace.base_placement import (
    base_pose,
    footprint_free,
    footprint_of,
    place_base,
    scene_at,
)
from reachgrasp.workspace.planning import plan_scene
from reachgrasp.workspace.prepare import prepare
from reachgrasp.workspace.scene import bundled_scenes, scene_from_dict


def _moved(d: dict, P: np.ndarray) -> dict:
    """A shape or object mapping moved by the floor pose ``P`` (4x4)."""
    from reachgrasp.transforms import pose_from_xyz_rpy

    T = P @ pose_from_xyz_rpy(d.get("xyz", [0, 0, 0]), d.get("rpy", [0, 0, 0]))
    v = pose_to_xyz_rpy(T)
    return {**d, "xyz": [round(float(x), 6) for x in v[:3]],
            "rpy": [round(float(x), 6) for x in v[3:]]}


def make_room(name: str, rng: np.random.Generator) -> dict:
    """A room scene mapping (world frame, free base) from bundled scene ``name``."""
    d = yaml.safe_load(bundled_scenes()[name].read_text())
    P = base_pose(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-np.pi, np.pi))
    table = d["table"]
    tx, ty, tz = table["xyz"]
    sx, sy, _ = table["size"]
    side = 1 if rng.random() < 0.5 else -1
    chair = {"type": "box", "name": "chair", "size": [0.45, 0.45, 0.9],
             "xyz": [tx, ty + side * (sy / 2 + 0.3), 0.45]}
    m = 1.3  # wall distance from the table's edges (m)
    x0, x1, y0, y1 = tx - sx / 2 - m, tx + sx / 2 + m, ty - sy / 2 - m, ty + sy / 2 + m
    cx, cy, w, h = 0.5 * (x0 + x1), 0.5 * (y0 + y1), x1 - x0, y1 - y0
    def wall(name, size, xy):
        return {"type": "box", "name": name, "size": size, "xyz": [*xy, 0.6]}

    walls = [wall("wall_n", [w + 0.2, 0.1, 1.2], (cx, y1 + 0.05)),
             wall("wall_s", [w + 0.2, 0.1, 1.2], (cx, y0 - 0.05)),
             wall("wall_e", [0.1, h, 1.2], (x1 + 0.05, cy)),
             wall("wall_w", [0.1, h, 1.2], (x0 - 0.05, cy))]
    corners = np.array([[x, y, 0.0, 1.0] for x in (x0, x1) for y in (y0, y1)]) @ P.T
    lo, hi = corners[:, :2].min(axis=0), corners[:, :2].max(axis=0)
    return {"name": f"room/{name.split('/')[1]}", "robot": "fetch",
            "reachability": d.get("reachability", "fetch-paper"), "hand": d["hand"],
            "frame": "world",
            "base": {"region": {"x": [round(float(lo[0]), 4), round(float(hi[0]), 4)],
                                "y": [round(float(lo[1]), 4), round(float(hi[1]), 4)]},
                     "yaw": "free"},
            "object": _moved(d["object"], P), "table": _moved(table, P),
            "obstacles": [_moved(o, P) for o in d.get("obstacles") or []]
            + [_moved(o, P) for o in walls + [chair]]}


def standoff_pose(scene) -> np.ndarray:
    """0.45 m from the table edge nearest the object, facing the object (world, 4x4)."""
    T = scene.table.pose
    half = 0.5 * np.asarray(scene.table.size)
    o = (invert(T) @ np.append(scene.object_pose[:3, 3], 1.0))[:3]
    gaps = {(0, 1): half[0] - o[0], (0, -1): half[0] + o[0], (1, 1): half[1] - o[1],
            (1, -1): half[1] + o[1]}
    (ax, sgn), _ = min(gaps.items(), key=lambda kv: kv[1])
    p = o.copy()
    p[ax] = sgn * (half[ax] + 0.45)
    p[2] = 0.0
    w = (T @ np.append(p, 1.0))[:2]
    ow = scene.object_pose[:2, 3]
    return base_pose(w[0], w[1], float(np.arctan2(ow[1] - w[1], ow[0] - w[0])))


def check(scene, B: np.ndarray, res, ps, picker_cache: dict) -> dict:
    """The success criteria of the module docstring for the first useful grasp of ``res``
    (a ScenePlanResult planned at base ``B``, prepared scene ``ps``)."""
    robot = resources.robot("fetch")
    m = robot.model
    idx = [i for i, u in enumerate(res.useful) if u]
    if not idx:
        return {"success": False, "why": "no useful grasp"}
    i = idx[0]
    c = res.checks[i]
    q = np.asarray(c.q)
    tip = frame_poses(m, q[None])[0, m.n_frames - 1] @ m.tip_offset
    link_world = B @ res.grasps[i].pose_world @ ps.hand_to_link
    tip_world = B @ tip
    fk_ok = (np.linalg.norm(tip_world[:3, 3] - link_world[:3, 3]) < 2e-3
             and float(rotation_angle(tip_world[:3, :3], link_world[:3, :3])) < 0.01)
    room = scene_at(scene, B).world_shapes()
    col = robot.collision.with_fixtures(room)
    clear = not bool(col.in_collision(q)) and not bool(
        col.in_collision(robot.ready_configuration()))
    key = id(ps)
    if key not in picker_cache:
        picker_cache.clear()
        picker_cache[key] = Picker(ps, ExecutionConfig(lift="hand", prove=False))
    lift = picker_cache[key].lift_test("hand").run(res.grasps[i])
    ok = bool(fk_ok and clear and lift.success)
    return {"success": ok, "fk": bool(fk_ok), "clear": bool(clear),
            "lift": bool(lift.success), "why": "" if ok else "criteria"}


def run_ours(scene, steps: int) -> tuple[dict, float]:
    t, c = time.perf_counter(), time.process_time()
    r = place_base(scene, steps=steps, seed=0)
    dt, cpu = time.perf_counter() - t, time.process_time() - c
    out = check(scene, r.best.pose_world, r.plan, r.prepared, {})
    out.update(base=[r.best.x, r.best.y, r.best.yaw], tried=r.tried, method_cpu_seconds=cpu,
               n_useful=r.best.n_useful, map_s=r.seconds["map"])
    return out, dt


def _plan_at(scene, B, steps: int):
    ps = prepare(scene_at(scene, B))
    return plan_scene(ps, steps=steps, seed=0), ps


def run_naive(scene, steps: int, tries: int, rng, budget: float = 60.0
              ) -> tuple[dict, float]:
    robot = resources.robot("fetch")
    radius, height = footprint_of(robot)
    reg = scene.base
    t = time.perf_counter()
    planned = 0
    draws = 0
    while planned < tries and draws < 5000 and time.perf_counter() - t < budget:
        draws += 1
        x, y = rng.uniform(*reg.x), rng.uniform(*reg.y)
        yaw = rng.uniform(-np.pi, np.pi)
        if not footprint_free(scene.world_shapes(), np.array([[x, y]]), radius + 0.03,
                              height)[0]:
            continue
        B = base_pose(x, y, yaw)
        sb = scene_at(scene, B)
        if robot.collision.with_fixtures(sb.world_shapes()).in_collision(
                robot.ready_configuration()):
            continue
        planned += 1
        try:
            res, ps = _plan_at(scene, B, steps)
        except Exception as exc:  # the object outside the map's workspace from there
            if type(exc).__name__ not in ("InputError",):
                raise
            continue
        if any(res.useful):
            dt = time.perf_counter() - t
            out = check(scene, B, res, ps, {})
            out.update(tried=planned)
            return out, dt
    return {"success": False, "why": f"no useful grasp in {planned} plans", "tried": planned}, \
        time.perf_counter() - t


def run_standoff(scene, steps: int) -> tuple[dict, float]:
    robot = resources.robot("fetch")
    t = time.perf_counter()
    B = standoff_pose(scene)
    sb = scene_at(scene, B)
    if robot.collision.with_fixtures(sb.world_shapes()).in_collision(
            robot.ready_configuration()):
        return {"success": False, "why": "robot collides at the standoff pose"}, \
            time.perf_counter() - t
    c = time.process_time()
    try:
        res, ps = _plan_at(scene, B, steps)
    except Exception as exc:
        if type(exc).__name__ != "InputError":
            raise
        return {"success": False, "why": str(exc)}, time.perf_counter() - t
    dt, cpu = time.perf_counter() - t, time.process_time() - c
    if not any(res.useful):
        return {"success": False, "why": "no useful grasp"}, dt
    return {**check(scene, B, res, ps, {}), "method_cpu_seconds": cpu}, dt


def cli_seconds(room: dict, folder: Path) -> float:
    p = folder / "room.yaml"
    p.write_text(yaml.safe_dump(room))
    t = time.perf_counter()
    subprocess.run([sys.executable, "-m", "reachgrasp", "plan", "--scene", str(p), "--quiet",
                    "-o", str(folder / "g.json")], check=True)
    return time.perf_counter() - t


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--rooms", type=int, default=20)
    ap.add_argument("--steps", type=int, default=10000)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--naive-tries", type=int, default=40,
                    help="base poses the naive baseline plans at, at most (a pose whose "
                         "object lies outside the map's workspace counts)")
    ap.add_argument("--naive-seconds", type=float, default=60.0,
                    help="time budget of the naive baseline per room (s)")
    ap.add_argument("--cli-rooms", type=int, default=3)
    ap.add_argument("--quick", action="store_true", help="3 rooms, 3000 steps, no CLI")
    ap.add_argument("-o", "--output", default=None, help="write the rows as JSON")
    args = ap.parse_args()
    if args.quick:
        args.rooms, args.steps, args.cli_rooms, args.naive_tries = 3, 3000, 0, 10
    rng = np.random.default_rng(args.seed)
    names = [n for n in bundled_scenes() if n.startswith("fetch/")]
    rooms = [make_room(names[int(rng.integers(len(names)))], rng) for _ in range(args.rooms)]
    warm = scene_from_dict(make_room("fetch/mustard_0", np.random.default_rng(99)))
    run_ours(warm, args.steps)  # warm-up: maps, kernels, MuJoCo
    run_standoff(warm, args.steps)
    rows = []
    nrng = np.random.default_rng(args.seed + 1)
    for k, room in enumerate(rooms):
        scene = scene_from_dict(room, name=room["name"])
        row = {"room": k, "scene": room["name"]}
        for meth, fn in (("ours", lambda s=scene: run_ours(s, args.steps)),
                         ("standoff", lambda s=scene: run_standoff(s, args.steps)),
                         ("naive", lambda s=scene: run_naive(s, args.steps, args.naive_tries,
                                                             nrng, args.naive_seconds))):
            c0 = time.process_time()
            try:
                out, dt = fn()
            except Exception as exc:
                if type(exc).__name__ != "InputError":
                    raise
                out, dt = {"success": False, "why": str(exc)}, float("nan")
            row[meth] = {**out, "seconds": dt, "cpu_seconds": time.process_time() - c0}
        rows.append(row)
        print(f"room {k:2d} {room['name']:<18} " + "  ".join(
            f"{m}: {'ok ' if row[m]['success'] else 'NO '}{row[m]['seconds']:6.2f} s"
            for m in ("ours", "standoff", "naive")), flush=True)
    cli = []
    with tempfile.TemporaryDirectory() as tmp:
        for room in rooms[:args.cli_rooms]:
            cli.append(cli_seconds(room, Path(tmp)))
    print(f"\n{len(rooms)} rooms, {args.steps} steps, seed {args.seed} (shared 2-core machine)")
    print(f"{'method':<9} {'success':>9} {'median s':>9} {'p90 s':>7} {'CPU s':>6}  "
          "median ratio to ours")
    med_ours = float(np.nanmedian([r["ours"]["seconds"] for r in rows]))
    for m in ("ours", "standoff", "naive"):
        ok = sum(r[m]["success"] for r in rows)
        ts = np.array([r[m]["seconds"] for r in rows], float)
        cpu = np.median([r[m]["cpu_seconds"] for r in rows])
        print(f"{m:<9} {ok:>4}/{len(rows):<4} {np.nanmedian(ts):9.2f} "
              f"{np.nanpercentile(ts, 90):7.2f} {cpu:6.2f}  {np.nanmedian(ts) / med_ours:6.2f}")
    mc = {m: np.nanmedian([r[m].get("method_cpu_seconds", np.nan) for r in rows])
          for m in ("ours", "standoff")}
    print(f"CPU seconds of the method alone (all threads), median: ours {mc['ours']:.2f}, "
          f"standoff {mc['standoff']:.2f}")
    maps = [r["ours"].get("map_s", np.nan) for r in rows]
    print(f"ours: inverse-reachability map median {np.nanmedian(maps):.3f} s; base poses "
          f"planned median {np.median([r['ours'].get('tried', 0) for r in rows]):.0f}")
    if cli:
        each = ", ".join(f"{c:.2f}" for c in cli)
        print(f"CLI 'reachgrasp plan --scene ROOM' (new process): median "
              f"{np.median(cli):.2f} s over {len(cli)} rooms ({each})")
    if args.output:
        from reachgrasp.grasping.results import write_json_atomic

        write_json_atomic(args.output, {"rows": rows, "cli_seconds": cli,
                                        "steps": args.steps, "seed": args.seed})


if __name__ == "__main__":
    main()
