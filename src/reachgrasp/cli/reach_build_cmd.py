"""``reachgrasp reach build``: offline reachability map build (progress bar, resumable).

The output is checked before the build starts. Two builds of the same ``-o`` at once do the
work once: the second waits on the first's lock and, if the map it wrote is the one asked
for (robot model, grid, seed, SDF), loads and reports it instead of building again.
"""

from __future__ import annotations

import argparse
import json
import shutil
import sys
from pathlib import Path

from reachgrasp.cli.options import int_in, limited, positive_real


def add_build_parser(sub: argparse._SubParsersAction) -> None:
    s = sub.add_parser("build", help="build a reachability map with collision-aware IK")
    s.add_argument("--robot", default="fetch",
                   help="bundled robot name, robot file (.yaml) or URDF path")
    s.add_argument("--base", default=None, help="base link (URDF robots; default: the robot "
                                                "file's)")
    s.add_argument("--tip", default=None,
                   help="reachability link (URDF robots; default: the robot file's)")
    s.add_argument("--srdf", default=None, help="SRDF with disabled collision pairs")
    s.add_argument("--grid", default=None,
                   help="grid preset (fetch-paper, fetch-dense, staubli-barrett-paper, "
                        "test-coarse) or grid file (.yaml); default: the robot file's grid, "
                        "else one derived from the robot's reach")
    s.add_argument("--bounds", nargs=6, type=float, default=None,
                   metavar=("XMIN", "XMAX", "YMIN", "YMAX", "ZMIN", "ZMAX"),
                   help="position bounds (m, base frame; max excluded)")
    s.add_argument("--step", type=float, default=None, help="position step (m) of x, y, z")
    s.add_argument("--angles", nargs=3, type=int, default=None, metavar=("NR", "NP", "NY"),
                   help="cells per full turn of roll, pitch, yaw (periodic)")
    s.add_argument("--save-grid", default=None, metavar="YAML",
                   help="also write the grid used as a grid file")
    s.add_argument("-o", "--output", required=True, help="output .reach file")
    s.add_argument("--workers", type=int_in(1, 1024), default=None,
                   help="threads (default: all cores); with --executor ray and no --address, "
                        "the CPUs of the local Ray instance")
    s.add_argument("--executor", choices=["local", "ray"], default="local",
                   help="run chunks in this process (numba threads) or as Ray tasks")
    s.add_argument("--address", default=None,
                   help="with --executor ray: an existing cluster ('auto', HOST:PORT of its "
                        "head, or ray://HOST:PORT); default: start and stop a local instance")
    s.add_argument("--seed", type=limited("seed"), default=0)
    s.add_argument("--ratio", type=positive_real, default=1.0, help="SDF metric ratio r")
    s.add_argument("--sdf-method", choices=["edt", "fmm"], default="edt")
    s.add_argument("--no-progress", action="store_true")
    s.add_argument("--json", action="store_true", help="print a JSON summary")
    s.set_defaults(func=cmd_build)


def _stamp(p: Path) -> tuple | None:
    try:
        st = p.stat()
    except OSError:
        return None
    return (st.st_ino, st.st_size, st.st_mtime_ns)


def _written_meanwhile(out: Path, robot, spec, args):
    """The map another build wrote at ``out`` while we waited, if it is the one asked for."""
    from reachgrasp.errors import FileFormatError
    from reachgrasp.reachability.storage import load

    try:
        rmap = load(out, expect_model_hash=robot.model.model_hash, expect_robot=robot.name)
    except FileFormatError:
        return None
    same = (rmap.spec == spec and rmap.build.get("seed") == args.seed and rmap.sdf is not None
            and rmap.sdf_info.get("method") == args.sdf_method
            and rmap.sdf_info.get("ratio") == args.ratio)
    return rmap if same else None


def _nothing_reachable(robot, spec):
    """The error of a map with no reachable pose, naming the pair that blocked most of
    2,000 random configurations (or saying that none did)."""
    import numpy as np

    from reachgrasp.errors import ModelError
    from reachgrasp.robots.collision_matrix import blocking_pair

    Q = robot.model.random_configurations(2000, np.random.default_rng(0))
    pair, frac = blocking_pair(robot.collision, Q)
    why = (f"{pair[0]} with {pair[1]} collides in {frac:.0%} of random configurations, the "
           "most of any pair (check the robot file's fixtures and SRDF)" if pair is not None
           else "no pair collides in random configurations: the grid is out of the robot's "
           "reach (check --grid/--bounds)")
    return ModelError(f"0 of {spec.n_cells:,} poses reachable, no map written: {why}")


def cmd_build(args) -> int:
    from reachgrasp.errors import InputError
    from reachgrasp.fileio import check_output, file_lock
    from reachgrasp.reachability.build import build_map
    from reachgrasp.reachability.grid_default import robot_grid
    from reachgrasp.reachability.grid_file import grid_key, save_grid
    from reachgrasp.reachability.storage import save
    from reachgrasp.robots.registry import load_robot

    out = check_output(args.output, "reachability file")
    executor = None
    if args.executor == "ray":
        from reachgrasp.executors import RayPool

        executor = RayPool(address=args.address, num_cpus=args.workers)
    elif args.address is not None:
        raise InputError("--address needs --executor ray")
    robot = load_robot(args.robot, tip=args.tip, base=args.base, srdf=args.srdf)
    spec = robot_grid(robot, args.grid, bounds=args.bounds, step=args.step, angles=args.angles)
    spec = spec.bind_default(robot.model.base, robot.model.tip)
    if args.save_grid:
        save_grid(spec, args.save_grid)
    chunks = out.with_name(out.name + ".chunks")
    before = _stamp(out)

    def waiting() -> None:
        print(f"reachgrasp: waiting for another build of {out} to finish", file=sys.stderr,
              flush=True)

    with file_lock(out, on_wait=waiting) as lock:
        rmap = None
        if lock.waited and _stamp(out) != before:
            rmap = _written_meanwhile(out, robot, spec, args)
        reused = rmap is not None
        if rmap is None:
            rmap = build_map(robot, spec, seed=args.seed, workers=args.workers,
                             chunk_dir=chunks, executor=executor,
                             progress=not args.no_progress,
                             sdf_method=args.sdf_method, ratio=args.ratio)
            if rmap.n_reachable == 0:
                shutil.rmtree(chunks, ignore_errors=True)
                raise _nothing_reachable(robot, spec)
            save(rmap, out)
            shutil.rmtree(chunks, ignore_errors=True)
    summary = {"output": str(out), "robot": rmap.robot, "grid": grid_key(spec),
               "cells": rmap.spec.n_cells, "reachable": rmap.n_reachable,
               "build_seconds": round(rmap.timings["build_seconds"], 3),
               "sdf_seconds": round(rmap.timings["sdf_seconds"], 4),
               "resumed_chunks": rmap.build["resumed_chunks"], "executor": args.executor,
               "built_by_another_process": reused}
    if args.json:
        print(json.dumps(summary))
    else:
        how = " (built meanwhile by another process)" if reused else ""
        print(f"{summary['reachable']:,} of {summary['cells']:,} poses reachable "
              f"({summary['reachable'] / summary['cells']:.1%}); build "
              f"{summary['build_seconds']:.1f} s, SDF {summary['sdf_seconds']:.2f} s{how} "
              f"-> {out}")
    return 0
