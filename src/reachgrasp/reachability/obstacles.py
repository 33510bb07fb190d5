"""Embed obstacles into a reachability map and regenerate its SDF.

Obstacles are :mod:`reachgrasp.geometry.shapes` shapes posed in the grid's robot frame
(``spec.frame``, metres), taken as their kernel primitives (a mesh as its oriented bounding
box, as in collision checking; :mod:`reachgrasp.geometry.packing`). The rules:

* (a) the paper's: every xyz cell whose position lies inside an obstacle grown by ``margin``
  (signed distance of the cell position < ``margin``) becomes unreachable for all
  orientations;
* (b) ours, when ``hand`` spheres are given (centres ``(K, 3)`` in the reachability-link
  frame, radii ``(K,)``, metres): a (position, orientation) cell becomes unreachable when any
  hand sphere at that pose penetrates an obstacle (signed distance of the sphere centre <
  radius + margin). Only still-reachable cells are checked; a (cell, sphere) pair is tested
  exactly only when the cell position is within ``|c_k| + r_k + margin`` of the obstacle and
  the sphere centre within ``r_k + margin`` of the obstacle's bounding box (numba cull).

* (c) ours, when ``arm`` is given (a :class:`~reachgrasp.robots.collision.CollisionModel` of
  the robot in the scene and the names of the runtime fixtures in it): every still-reachable
  cell whose stored joint solution hits one of those fixtures is solved again by the
  collision-aware IK in the full scene, seeded with the stored solution; the cell keeps the
  new solution, or becomes unreachable when the IK finds none. This catches the arm, not just
  the hand, running into the named fixtures (scene planning names the table and obstacles).

Scene preparation uses :mod:`reachgrasp.reachability.embedding` instead: the same position
rule, and an arm rule that picks among the stored configurations (no IK at scene time) and
follows obstacle updates. Rule (c) here, the IK re-solve, remains for ``reach embed``-style
one-off use and as the reference that ``benchmarks/online.py`` compares it with.

Joint solutions of cells that become unreachable are dropped. The result is a new map (the
input is untouched) with the SDF recomputed and the embedding recorded in
``build["embedded_obstacles"]`` and ``timings["embed_seconds"]``.
"""

from __future__ import annotations

import dataclasses
import time

import numpy as np
from numba import njit

from reachgrasp.errors import InputError
from reachgrasp.geometry.packing import primitive_bounds, primitive_distance
from reachgrasp.geometry.shapes import Box, Shape, shape_to_dict
from reachgrasp.reachability.storage import ReachabilityMap
from reachgrasp.transforms import rpy_to_matrix

__all__ = ["embed_obstacles", "blocked_cells", "arm_blocked_cells"]

_CHUNK = 1 << 18  # sphere centres per signed-distance call


@njit(cache=True)
def _aabb_candidates(P, pi, oi, Rc, reach_k, rk_m, dp, lo, hi):
    """Mask (M, K): sphere k of pose pair m may touch the box [lo, hi] grown by r_k + margin.

    ``P`` (n_pos, 3) positions, ``pi``/``oi`` pair position/orientation indices, ``Rc``
    (n_rot, K, 3) rotated sphere offsets, ``reach_k`` (K,) = |c_k| + r_k + margin, ``rk_m``
    (K,) = r_k + margin, ``dp`` (M,) signed distance of each pair's position to the obstacle.
    """
    M = pi.shape[0]
    K = Rc.shape[1]
    out = np.zeros((M, K), dtype=np.bool_)
    for m in range(M):
        p = pi[m]
        o = oi[m]
        for k in range(K):
            if dp[m] >= reach_k[k]:
                continue
            d2 = 0.0
            for j in range(3):
                x = P[p, j] + Rc[o, k, j]
                e = lo[j] - x
                if x - hi[j] > e:
                    e = x - hi[j]
                if e > 0.0:
                    d2 += e * e
            if d2 < rk_m[k] * rk_m[k]:
                out[m, k] = True
    return out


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
    sd = (np.stack([primitive_distance(o, P) for o in obstacles]) if obstacles
          else np.zeros((0, n_pos)))
    pos_blocked = np.any(sd < margin, axis=0) if obstacles else np.zeros(n_pos, bool)
    blocked = np.repeat(pos_blocked[:, None], n_rot, axis=1)
    if hand is not None and obstacles:
        c, r = _check_hand(hand)
        rk_m = r + margin
        reach_k = np.linalg.norm(c, axis=1) + rk_m  # per sphere: farthest it can hit
        live_pos = ~pos_blocked
        Rc = None
        reach2 = rmap.reachable.reshape(n_pos, n_rot)
        hit = np.zeros((n_pos, n_rot), dtype=bool)
        for o, d_o in zip(obstacles, sd, strict=True):
            near = live_pos & (d_o < reach_k.max())
            pi, oi = np.nonzero(reach2 & near[:, None] & ~hit)
            if not len(pi):
                continue
            if Rc is None:
                R = rpy_to_matrix(np.stack(np.meshgrid(*ax[3:], indexing="ij"), -1)
                                  .reshape(-1, 3))
                Rc = np.ascontiguousarray(np.einsum("oij,kj->oki", R, c))  # (n_rot, K, 3)
            lo, hi = primitive_bounds(o)
            # cheap cull: sphere centre within r_k + margin of the obstacle's bounding box
            cand = _aabb_candidates(P, pi, oi, Rc, reach_k, rk_m, d_o[pi], lo, hi)
            if isinstance(o, Box) and np.allclose(o.pose[:3, :3], np.eye(3)):
                # an axis-aligned box is its own bounding box: the cull is the exact test
                hit_pair = cand.any(axis=1)
                hit[pi[hit_pair], oi[hit_pair]] = True
                continue
            m_idx, k_idx = np.nonzero(cand)
            hit_pair = np.zeros(len(pi), dtype=bool)
            for s0 in range(0, len(m_idx), _CHUNK):
                mm, kk = m_idx[s0:s0 + _CHUNK], k_idx[s0:s0 + _CHUNK]
                W = P[pi[mm]] + Rc[oi[mm], kk]
                h = primitive_distance(o, W) < rk_m[kk]
                hit_pair[mm[h]] = True
            hit[pi[hit_pair], oi[hit_pair]] = True
        blocked |= hit
    return blocked.reshape(shape)


def arm_blocked_cells(rmap: ReachabilityMap, reachable: np.ndarray, collision,
                      fixture_names: list[str], ik_settings=None, seed: int = 0
                      ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Rule (c): flat indices of the reachable cells the arm cannot reach in the scene, and
    the rows of ``rmap.joint_values`` solved again with their new joint solutions."""
    from reachgrasp.robots.ik import IKSettings, IKSolver

    none = (np.zeros(0, np.int64), np.zeros(0, np.int64),
            np.zeros((0, rmap.joint_values.shape[1])))
    ji = rmap.joint_indices
    jv = np.asarray(rmap.joint_values, dtype=float)
    live = np.flatnonzero(reachable.ravel()[ji]) if len(ji) else np.zeros(0, np.int64)
    if not len(live) or not fixture_names:
        return none
    hits = collision.against_fixtures(fixture_names).in_collision(jv[live])
    rows = live[np.asarray(hits, bool)]
    if not len(rows):
        return none
    settings = ik_settings or IKSettings(restarts=2, collision_restarts=6)
    solver = IKSolver(collision.model, collision, settings)
    res = solver.solve(rmap.spec.matrices_of(ji[rows]), seeds=jv[rows], seed=seed)
    return ji[rows[~res.success]], rows[res.success], res.q[res.success]


def embed_obstacles(rmap: ReachabilityMap, obstacles: list[Shape], margin: float = 0.0,
                    hand=None, ratio: float | None = None, method: str = "edt",
                    arm=None) -> ReachabilityMap:
    """A new map with ``obstacles`` embedded (see module docstring) and its SDF regenerated.

    ``ratio`` defaults to the ratio of the map's current SDF (``sdf_info``), else 1.0; the
    SDF resolutions are carried over from ``sdf_info`` as well. ``arm``: ``(collision model
    of the scene, names of its runtime fixtures)`` for rule (c).
    """
    t0 = time.perf_counter()
    blocked = blocked_cells(rmap, list(obstacles), margin=margin, hand=hand)
    reachable = rmap.reachable & ~blocked
    removed = int(np.count_nonzero(rmap.reachable & blocked))
    joint_values = rmap.joint_values
    arm_removed = 0
    if arm is not None:
        collision, names = arm
        lost, rows, q = arm_blocked_cells(rmap, reachable, collision, list(names))
        reachable = reachable.copy()
        reachable.ravel()[lost] = False
        arm_removed = len(lost)
        if len(rows):
            joint_values = joint_values.copy()
            joint_values[rows] = q.astype(joint_values.dtype)
    keep = reachable.ravel()[rmap.joint_indices] if len(rmap.joint_indices) else np.zeros(0, bool)
    build = dict(rmap.build)
    record = {"obstacles": [shape_to_dict(o) for o in obstacles], "margin": float(margin),
              "hand_spheres": 0 if hand is None else len(_check_hand(hand)[1]),
              "cells_removed": removed + arm_removed, "cells_removed_by_arm": arm_removed}
    build["embedded_obstacles"] = list(build.get("embedded_obstacles", [])) + [record]
    new = dataclasses.replace(
        rmap, reachable=reachable, sdf=None, sdf_info={},
        joint_indices=rmap.joint_indices[keep], joint_values=joint_values[keep],
        joint_alternatives=rmap.joint_alternatives[keep], fixtures=list(rmap.fixtures),
        build=build)
    info = rmap.sdf_info or {}
    r = float(info.get("ratio", 1.0)) if ratio is None else float(ratio)
    new = new.with_sdf(method=method, ratio=r, res_trans=info.get("res_trans"),
                       res_rot=info.get("res_rot"))
    new.timings["embed_seconds"] = time.perf_counter() - t0
    return new
