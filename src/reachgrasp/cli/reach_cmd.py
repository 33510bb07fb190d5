"""reachgrasp reach: inspect, query, re-SDF, embed obstacles into and plot .reach maps.

Poses are of the reachability link in the map's robot frame: x, y, z in metres, roll, pitch,
yaw in radians (ZYX). SDF values are in grid-cell units (positive = reachable).
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from reachgrasp.cli.options import coordinate, positive_real
from reachgrasp.cli.outputs import check_outputs, check_picture
from reachgrasp.errors import InputError

__all__ = ["register"]


def _load(path):
    from reachgrasp.reachability.storage import load

    return load(path)


def _with_sdf(rmap):
    return rmap if rmap.sdf is not None else rmap.with_sdf()


def _cmd_info(args) -> int:
    from reachgrasp.reachability.storage import read_header

    header = read_header(args.file)
    rmap = _load(args.file)
    info = {
        "shape": list(rmap.spec.shape),
        "cells": rmap.spec.n_cells,
        "reachable": rmap.n_reachable,
        "build_seconds": rmap.timings.get("build_seconds"),
        "sdf_seconds": rmap.sdf_info.get("seconds") if rmap.sdf is not None else None,
        "sdf_method": rmap.sdf_info.get("method") if rmap.sdf is not None else None,
        "robot": rmap.robot,
        "model_hash": rmap.model_hash,
        "format_version": header["format_version"],
    }
    if args.json:
        print(json.dumps(info))
        return 0
    extra = {
        "frame": rmap.spec.frame,
        "link": rmap.spec.link,
        "sdf_ratio": rmap.sdf_info.get("ratio") if rmap.sdf is not None else None,
        "joint_solutions": len(rmap.joint_indices),
        "fixtures": len(rmap.fixtures),
        "embedded_obstacle_sets": len(rmap.build.get("embedded_obstacles", [])),
    }
    for k, v in {**info, **extra}.items():
        if k == "reachable":
            v = f"{v:,} ({100.0 * v / max(info['cells'], 1):.2f} %)"
        elif isinstance(v, float):
            v = f"{v:.3f}"
        print(f"{k:<24}{v}")
    return 0


def _read_poses(path: str) -> np.ndarray:
    """The ``(N, 6)`` float array of a ``.npy`` file (InputError for anything else)."""
    p = Path(path)
    if not p.is_file():
        raise InputError(f"poses file not found: {p}")
    try:
        poses = np.load(p, allow_pickle=False)
    except (ValueError, OSError, EOFError) as exc:
        msg = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
        raise InputError(f"cannot read {p} as .npy: {msg}") from None
    if not isinstance(poses, np.ndarray):  # an .npz archive
        poses.close()
        raise InputError(f"{p}: expected one .npy array, got an .npz archive")
    if poses.dtype.kind not in "iuf":
        raise InputError(f"{p}: expected real numbers, got {poses.dtype} values")
    if poses.ndim != 2 or poses.shape[1] != 6:
        raise InputError(f"{p}: expected an (N, 6) xyz+rpy array, got {poses.shape}")
    return poses.astype(np.float64)


def _cmd_query(args) -> int:
    if args.poses is not None:
        if args.xyz is not None or args.rpy is not None:
            raise InputError("give either --poses or --xyz/--rpy, not both")
        if args.output is None:
            raise InputError("batch query needs -o OUT.npz")
        check_outputs(args.output)
        poses = _read_poses(args.poses)
        return _query_batch(_with_sdf(_load(args.file)), poses, str(args.output))
    if args.xyz is None or args.rpy is None:
        raise InputError("query needs --xyz X Y Z and --rpy R P Y (or --poses FILE.npy)")
    if args.output is not None:
        raise InputError("-o is for batch queries (--poses)")
    rmap = _with_sdf(_load(args.file))
    pose = np.array([*args.xyz, *args.rpy], dtype=float)
    value = float(rmap.field().value(pose))
    idx = rmap.spec.nearest_index(pose)
    out: dict = {"sdf": value, "reachable": bool(rmap.reachable.ravel()[idx])}
    q = rmap.joint_solution(idx)
    if q is not None:
        out["q"] = [float(v) for v in q]
    if args.json:
        print(json.dumps(out, allow_nan=False))
    else:
        print(f"sdf        {value:.4f}")
        print(f"reachable  {out['reachable']} (nearest cell {idx}, pose "
              f"{np.round(rmap.spec.poses_of([idx])[0], 4).tolist()})")
        if q is not None:
            print(f"q          {np.round(q, 4).tolist()}")
    return 0


def _query_batch(rmap, poses: np.ndarray, output: str) -> int:
    from reachgrasp.fileio import atomic_write

    sdf = rmap.field().value(poses)
    idx = rmap.spec.nearest_index(poses)
    reach = rmap.reachable.ravel()[idx]
    with atomic_write(output, "wb") as fh:  # exactly this name (np.savez would add .npz)
        np.savez(fh, sdf=sdf, reachable=reach)
    print(f"{len(sdf)} poses: {int(np.count_nonzero(sdf > 0))} with sdf > 0, "
          f"{int(np.count_nonzero(reach))} in reachable cells -> {output}")
    return 0


def _cmd_sdf(args) -> int:
    from reachgrasp.reachability.storage import save

    check_outputs(args.output)
    rmap = _load(args.file).with_sdf(method=args.method, ratio=args.ratio)
    save(rmap, args.output)
    print(f"sdf ({args.method}, ratio {args.ratio}) in {rmap.sdf_info['seconds']:.3f} s "
          f"-> {args.output}")
    return 0


def _load_hand(path):
    """Hand spheres of a file: ``centers (K, 3)`` and ``radii (K,)`` float arrays."""
    p = Path(path)
    if not p.is_file():
        raise InputError(f"hand sphere file not found: {p}")
    want = f"{p}: expected 'centers' (K, 3) and 'radii' (K,) numbers"
    if p.suffix == ".npz":
        try:
            with np.load(p, allow_pickle=False) as d:
                centers, radii = d["centers"], d["radii"]
        except (KeyError, ValueError, OSError, EOFError, AttributeError):
            raise InputError(want) from None
    else:
        from reachgrasp.fileio import read_yaml

        d = read_yaml(p, "hand sphere file")
        if not isinstance(d, dict) or "centers" not in d or "radii" not in d:
            raise InputError(f"{p}: expected a mapping with 'centers' and 'radii'")
        centers, radii = d["centers"], d["radii"]
    try:
        c = np.asarray(centers, dtype=float)
        r = np.asarray(radii, dtype=float)
    except (TypeError, ValueError):  # ragged lists, strings
        raise InputError(want) from None
    if c.ndim != 2 or c.shape[1:] != (3,) or r.shape != (c.shape[0],) or not len(r):
        raise InputError(f"{want}, got shapes {c.shape} and {r.shape}")
    return c, r


def _cmd_embed(args) -> int:
    from reachgrasp.geometry.shapes import load_shapes
    from reachgrasp.reachability.obstacles import embed_obstacles
    from reachgrasp.reachability.storage import save

    check_outputs(args.output)
    rmap = _load(args.file)
    shapes = load_shapes(args.obstacles)
    hand = _load_hand(args.hand_spheres) if args.hand_spheres else None
    new = embed_obstacles(rmap, shapes, margin=args.margin, hand=hand)
    save(new, args.output)
    rec = new.build["embedded_obstacles"][-1]
    print(f"{len(shapes)} obstacles, {rec['cells_removed']:,} cells made unreachable "
          f"({new.n_reachable:,} reachable left) in {new.timings['embed_seconds']:.3f} s "
          f"-> {args.output}")
    return 0


def _cmd_plot(args) -> int:
    from reachgrasp.viewers.reach_slice import plot_slice

    check_picture(args.output, "plot")
    rmap = _load(args.file)
    out = plot_slice(rmap, z=args.z, out=args.output, reduce=args.reduce, roll=args.roll,
                     pitch=args.pitch)
    print(f"slice z = {args.z} m -> {out}")
    return 0


def _margin(text: str) -> float:
    import argparse

    v = coordinate(text)
    if v < 0:
        raise argparse.ArgumentTypeError(f"must not be negative: {text}")
    return v


def register(subparsers) -> None:
    """Add the ``reach`` command group to the top-level sub-parsers."""
    p = subparsers.add_parser("reach", help="reachability maps (.reach files)",
                              description=__doc__.splitlines()[0])
    sub = p.add_subparsers(dest="reach_command", required=True)

    s = sub.add_parser("info", help="summary of a .reach file")
    s.add_argument("file")
    s.add_argument("--json", action="store_true", help="one JSON object on stdout")
    s.set_defaults(func=_cmd_info)

    s = sub.add_parser("query", help="SDF value and reachability at poses")
    s.add_argument("file")
    s.add_argument("--xyz", nargs=3, type=coordinate, metavar=("X", "Y", "Z"), help="metres")
    s.add_argument("--rpy", nargs=3, type=coordinate, metavar=("R", "P", "Y"), help="radians, ZYX")
    s.add_argument("--poses", help="batch: (N, 6) xyz+rpy .npy file")
    s.add_argument("-o", "--output", help="batch: output .npz with arrays sdf, reachable")
    s.add_argument("--json", action="store_true")
    s.set_defaults(func=_cmd_query)

    s = sub.add_parser("sdf", help="(re)compute the signed distance field")
    s.add_argument("file")
    s.add_argument("--method", choices=["edt", "fmm"], default="edt")
    s.add_argument("--ratio", type=positive_real, default=1.0,
                   help="rotation/translation metric ratio r (default 1)")
    s.add_argument("-o", "--output", required=True)
    s.set_defaults(func=_cmd_sdf)

    s = sub.add_parser("embed", help="embed obstacles (YAML shapes) and regenerate the SDF")
    s.add_argument("file")
    s.add_argument("--obstacles", required=True, help="YAML list of shapes (robot frame)")
    s.add_argument("--margin", type=_margin, default=0.0,
                   help="metres (default 0)")
    s.add_argument("--hand-spheres", help=".npz or YAML with 'centers' (K,3) and 'radii' (K,) "
                   "in the reachability-link frame: also block poses where the hand collides")
    s.add_argument("-o", "--output", required=True)
    s.set_defaults(func=_cmd_embed)

    s = sub.add_parser("plot", help="PNG cross-section at a height")
    s.add_argument("file")
    s.add_argument("--z", type=coordinate, required=True, help="metres")
    s.add_argument("--reduce", choices=["max", "mean"], default="max")
    s.add_argument("--roll", type=coordinate, default=0.0, help="radians")
    s.add_argument("--pitch", type=coordinate, default=0.0, help="radians")
    s.add_argument("-o", "--output", required=True)
    s.set_defaults(func=_cmd_plot)

    from reachgrasp.cli.reach_build_cmd import add_build_parser

    add_build_parser(sub)
