"""Embed obstacles into a reachability map and regenerate its SDF.

Obstacles are :mod:`reachgrasp.robots.geometry` shapes posed in the grid's robot frame
(``spec.frame``, metres). Two rules, applied together:

* (a) the paper's: every xyz cell whose position lies inside an obstacle grown by ``margin``
  (signed distance of the cell position < ``margin``) becomes unreachable for all
  orientations;
* (b) ours, when ``hand`` spheres are given (centres ``(K, 3)`` in the reachability-link
  frame, radii ``(K,)``, metres): a (position, orientation) cell becomes unreachable when any
  hand sphere at that pose penetrates an obstacle (signed distance of the sphere centre <
  radius + margin). Only still-reachable cells are checked, sphere by sphere (farthest-reaching
  first), and a sphere only at positions within ``|c_k| + r_k + margin`` of the obstacle and
  for cells no earlier sphere has hit.

Joint solutions of cells that become unreachable are dropped. The result is a new map (the
input is untouched) with the SDF recomputed and the embedding recorded in
``build["embedded_obstacles"]`` and ``timings["embed_seconds"]``.
"""

from __future__ import annotations

import dataclasses
import time

import numpy as np

from reachgrasp.errors import InputError
from reachgrasp.reachability.storage import ReachabilityMap
from reachgrasp.robots.geometry import Shape, shape_to_dict
from reachgrasp.transforms import rpy_to_matrix

__all__ = ["embed_obstacles", "blocked_cells"]

_CHUNK = 1 << 18  # sphere centres per signed-distance call


def _check_hand(hand):
    try:
        centers, radii = hand
    except (TypeError, ValueError):
        raise InputError("hand must be a (centers (K,3), radii (K,)) pair") from None
    c = np.asarray(centers, dtype=float).reshape(-1, 3)
    r = np.asarray(radii, dtype=float).ravel()
    if len(c) != len(r) or len(c) == 0:
        raise InputError(f"hand needs as many radii as centres (got {len(c)} and {len(r)})")
    if not (np.all(np.isfinite(c)) and np.all(np.isfinite(r)) and np.all(r >= 0)):
        raise InputError("hand spheres must be finite with non-negative radii")
    return c, r


def blocked_cells(rmap: ReachabilityMap, obstacles: list[Shape], margin: float = 0.0,
                  hand=None) -> np.ndarray:
    """Boolean array (grid shape): True where a cell is blocked by an obstacle (rules a, b)."""
    if not np.isfinite(margin) or margin < 0:
        raise InputError(f"margin must be a non-negative number, got {margin}")
    for o in obstacles:
        if not isinstance(o, Shape):
            raise InputError(f"obstacles must be shapes, got {type(o).__name__}")
    spec = rmap.spec
    shape = spec.shape
    ax = spec.axes()
    P = np.stack(np.meshgrid(*ax[:3], indexing="ij"), axis=-1).reshape(-1, 3)
    n_pos = P.shape[0]
    n_rot = int(np.prod(shape[3:]))
    sd = np.stack([o.signed_distance(P) for o in obstacles]) if obstacles else np.zeros((0, n_pos))
    pos_blocked = np.any(sd < margin, axis=0) if obstacles else np.zeros(n_pos, bool)
    blocked = np.repeat(pos_blocked[:, None], n_rot, axis=1)
    if hand is not None and obstacles:
        c, r = _check_hand(hand)
        reach_k = np.linalg.norm(c, axis=1) + r + margin  # per sphere: farthest it can hit
        order = np.argsort(-reach_k)  # far-reaching spheres first: most hits, fewest left
        live_pos = ~pos_blocked
        R = None
        reach2 = rmap.reachable.reshape(n_pos, n_rot)
        hit = np.zeros((n_pos, n_rot), dtype=bool)
        for o, d_o in zip(obstacles, sd, strict=True):
            near = live_pos & (d_o < reach_k.max())
            pi, oi = np.nonzero(reach2 & near[:, None] & ~hit)
            if not len(pi):
                continue
            if R is None:
                R = rpy_to_matrix(np.stack(np.meshgrid(*ax[3:], indexing="ij"), -1)
                                  .reshape(-1, 3))
            dp = d_o[pi]
            todo = np.ones(len(pi), dtype=bool)
            for k in order:
                # pairs not hit yet whose position is within this sphere's reach
                sel = np.flatnonzero(todo & (dp < reach_k[k]))
                if not len(sel):
                    continue
                for s0 in range(0, len(sel), _CHUNK):
                    ss = sel[s0:s0 + _CHUNK]
                    W = P[pi[ss]] + R[oi[ss]] @ c[k]
                    h = o.signed_distance(W) < r[k] + margin
                    todo[ss[h]] = False
            hit[pi[~todo], oi[~todo]] = True
        blocked |= hit
    return blocked.reshape(shape)


def embed_obstacles(rmap: ReachabilityMap, obstacles: list[Shape], margin: float = 0.0,
                    hand=None, ratio: float | None = None, method: str = "edt"
                    ) -> ReachabilityMap:
    """A new map with ``obstacles`` embedded (see module docstring) and its SDF regenerated.

    ``ratio`` defaults to the ratio of the map's current SDF (``sdf_info``), else 1.0; the
    SDF resolutions are carried over from ``sdf_info`` as well.
    """
    t0 = time.perf_counter()
    blocked = blocked_cells(rmap, list(obstacles), margin=margin, hand=hand)
    reachable = rmap.reachable & ~blocked
    removed = int(np.count_nonzero(rmap.reachable & blocked))
    keep = reachable.ravel()[rmap.joint_indices] if len(rmap.joint_indices) else np.zeros(0, bool)
    build = dict(rmap.build)
    record = {"obstacles": [shape_to_dict(o) for o in obstacles], "margin": float(margin),
              "hand_spheres": 0 if hand is None else len(_check_hand(hand)[1]),
              "cells_removed": removed}
    build["embedded_obstacles"] = list(build.get("embedded_obstacles", [])) + [record]
    new = dataclasses.replace(
        rmap, reachable=reachable, sdf=None, sdf_info={},
        joint_indices=rmap.joint_indices[keep], joint_values=rmap.joint_values[keep],
        fixtures=list(rmap.fixtures), build=build)
    info = rmap.sdf_info or {}
    r = float(info.get("ratio", 1.0)) if ratio is None else float(ratio)
    new = new.with_sdf(method=method, ratio=r, res_trans=info.get("res_trans"),
                       res_rot=info.get("res_rot"))
    new.timings["embed_seconds"] = time.perf_counter() - t0
    return new
