"""Compiled validity checks of arm configurations and straight joint-space segments.

A :class:`Checker` answers exactly what its :class:`~reachgrasp.robots.collision.CollisionModel`
answers (self collision, fixtures, table, obstacles, object: whatever pairs it holds), faster:
the model's (covering sphere, element) pairs are grouped by (link pair, element), and a group
is skipped when a sphere bounding all its spheres clears the element (signed distances are
1-Lipschitz, so no sphere of the group can then reach it). Optionally it adds an exact check
of the hand against the target object: sample points on the hand links' exact shapes
(carried by the chain's last frame) looked up in the object's signed-distance grid, grouped
per shape behind a bounding sphere in the same way.

Configurations are ``(dof,)`` or ``(N, dof)`` arrays in ``model.joint_names`` order (rad,
prismatic joints in m); everything geometric is in the robot base frame, metres. Segments are
checked at states no farther apart than ``step`` (Euclidean joint-space distance, the unit
OMPL uses), end state first, then coarse to fine, so an invalid segment is usually rejected
after a few checks. The kernels run single-threaded: the planner calls them one state or one
segment at a time, where thread start-up would cost more than the check.
"""

from __future__ import annotations

import copy
from dataclasses import dataclass
from functools import cached_property
from typing import NamedTuple

import numba as nb
import numpy as np

from reachgrasp.geometry.kernels import local_sdf
from reachgrasp.geometry.packing import pack_shapes
from reachgrasp.geometry.rigid import invert_composed, transform_point
from reachgrasp.geometry.shapes import Shape
from reachgrasp.grasping.distance_grid import grid_distance
from reachgrasp.robots.collision import CollisionModel
from reachgrasp.robots.kinematics import chain_arrays, chain_frames, configurations

__all__ = ["HandSurface", "HandObstacles", "Checker", "bounding_groups"]


@dataclass(frozen=True)
class HandSurface:
    """Points on the hand's surface and the target object's SDF.

    ``points (M, 3)`` in the chain's last frame, in groups: ``starts (G + 1,)`` the first
    point of each, ``centres (G, 3)`` / ``radii (G,)`` a sphere containing each; ``obj_inv``
    the inverse object pose (4x4, base frame -> object frame); ``lo``, ``pitch``, ``values``:
    the object's SDF lattice (object frame, m, negative inside). ``obstacles``: shapes the
    points must also keep ``obstacle_clearance`` (m) from (e.g. the scene's table, obstacles
    and the robot's fixtures, base frame), for a hand posture the robot's own collision model
    does not carry.
    """

    points: np.ndarray
    starts: np.ndarray
    centres: np.ndarray
    radii: np.ndarray
    obj_inv: np.ndarray
    lo: np.ndarray
    pitch: float
    values: np.ndarray
    obstacles: tuple[Shape, ...] = ()
    obstacle_clearance: float = 0.0

    @cached_property
    def packed_obstacles(self) -> HandObstacles:
        """:attr:`obstacles` as the kernel's bundle, packed once per surface."""
        return HandObstacles.of(self.obstacles, self.obstacle_clearance)


def bounding_groups(centres: np.ndarray, radii: np.ndarray, starts: np.ndarray
                    ) -> tuple[np.ndarray, np.ndarray]:
    """Centre ``(G, 3)`` and radius ``(G,)`` of a sphere containing the spheres
    ``starts[g]:starts[g + 1]`` of ``centres (N, 3)`` / ``radii (N,)``."""
    G = len(starts) - 1
    C = np.zeros((G, 3))
    R = np.zeros(G)
    for g in range(G):
        c, r = centres[starts[g]:starts[g + 1]], radii[starts[g]:starts[g + 1]]
        C[g] = 0.5 * (c.min(axis=0) + c.max(axis=0))
        R[g] = float(np.max(np.linalg.norm(c - C[g], axis=1) + r))
    return C, R


@nb.njit(cache=True, inline="always")
def _in_frame(M, x, y, z):
    return (M[0, 0] * x + M[0, 1] * y + M[0, 2] * z + M[0, 3],
            M[1, 0] * x + M[1, 1] * y + M[1, 2] * z + M[1, 3],
            M[2, 0] * x + M[2, 1] * y + M[2, 2] * z + M[2, 3])


@nb.njit(cache=True)
def _robot_collides(frames, s_frame, s_centre, s_radius, e_frame, e_kind, e_params, e_pose,
                    g_frame, g_centre, g_radius, g_elem, g_start, ent_s, inv_e):
    """True if any (sphere, element) pair is closer than the sphere's radius."""
    E = e_frame.shape[0]
    for e in range(E):
        invert_composed(frames[e_frame[e]], e_pose[e], inv_e[e])
    for g in range(g_frame.shape[0]):
        F = frames[g_frame[g]]
        e = g_elem[g]
        M = inv_e[e]
        wx, wy, wz = transform_point(F, g_centre[g])
        x, y, z = _in_frame(M, wx, wy, wz)
        if local_sdf(e_kind[e], e_params[e], x, y, z) >= g_radius[g]:
            continue
        for k in range(g_start[g], g_start[g + 1]):
            i = ent_s[k]
            wx, wy, wz = transform_point(F, s_centre[i])
            x, y, z = _in_frame(M, wx, wy, wz)
            if local_sdf(e_kind[e], e_params[e], x, y, z) < s_radius[i]:
                return True
    return False


@nb.njit(cache=True)
def _hand_clear(F, pts, h_start, h_centre, h_radius, obj_inv, lo, pitch, vals, min_clear,
                obs):
    """True if every hand point is at least ``min_clear`` (m) from the object and
    ``obs.clearance`` from each of the :class:`HandObstacles`; ``F`` is the last chain
    frame's pose."""
    M = np.empty((3, 4))
    for a in range(3):
        for b in range(4):
            s = obj_inv[a, 3] if b == 3 else 0.0
            for k in range(3):
                s += obj_inv[a, k] * F[k, b]
            M[a, b] = s
    for g in range(h_centre.shape[0]):
        x, y, z = transform_point(M, h_centre[g])
        if grid_distance(x, y, z, lo, pitch, vals) >= h_radius[g] + min_clear:
            continue
        for i in range(h_start[g], h_start[g + 1]):
            x, y, z = transform_point(M, pts[i])
            if grid_distance(x, y, z, lo, pitch, vals) < min_clear:
                return False
    if obs.kind.shape[0] == 0:
        return True
    for g in range(h_centre.shape[0]):
        cx, cy, cz = transform_point(F, h_centre[g])  # the group's bounding centre, base frame
        for k in range(obs.kind.shape[0]):
            W = obs.inv_pose[k]
            x, y, z = _in_frame(W, cx, cy, cz)
            if local_sdf(obs.kind[k], obs.params[k], x, y, z) >= h_radius[g] + obs.clearance:
                continue
            for i in range(h_start[g], h_start[g + 1]):
                wx, wy, wz = transform_point(F, pts[i])
                x, y, z = _in_frame(W, wx, wy, wz)
                if local_sdf(obs.kind[k], obs.params[k], x, y, z) < obs.clearance:
                    return False
    return True


@nb.njit(cache=True)
def state_ok(q, chain, s_frame, s_centre, s_radius, e_frame, e_kind, e_params,
             e_pose, g_frame, g_centre, g_radius, g_elem, g_start, ent_s, use_hand, pts,
             h_start, h_centre, h_radius, obj_inv, lo, pitch, vals, min_clear, obs, frames,
             pre, inv_e):
    """One configuration; ``frames``, ``pre``, ``inv_e`` are scratch arrays."""
    chain_frames(q, chain, frames, pre)
    if _robot_collides(frames, s_frame, s_centre, s_radius, e_frame, e_kind, e_params, e_pose,
                       g_frame, g_centre, g_radius, g_elem, g_start, ent_s, inv_e):
        return False
    if use_hand:
        return _hand_clear(frames[chain.origins.shape[0]], pts, h_start, h_centre, h_radius,
                           obj_inv, lo, pitch, vals, min_clear, obs)
    return True


@nb.njit(cache=True)
def scratch(J, E):
    """Scratch arrays of :func:`state_ok` for a chain of ``J`` joints and ``E`` elements."""
    return np.empty((J + 1, 4, 4)), np.empty((J, 4, 4)), np.empty((E, 4, 4))


@nb.njit(cache=True)
def _states_ok(Q, chain, s_frame, s_centre, s_radius, e_frame, e_kind, e_params,
               e_pose, g_frame, g_centre, g_radius, g_elem, g_start, ent_s, use_hand, pts,
               h_start, h_centre, h_radius, obj_inv, lo, pitch, vals, min_clear, obs, out):
    frames, pre, inv_e = scratch(chain.origins.shape[0], e_frame.shape[0])
    for n in range(Q.shape[0]):
        out[n] = state_ok(Q[n], chain, s_frame, s_centre, s_radius, e_frame,
                          e_kind, e_params, e_pose, g_frame, g_centre, g_radius, g_elem,
                          g_start, ent_s, use_hand, pts, h_start, h_centre, h_radius, obj_inv,
                          lo, pitch, vals, min_clear, obs, frames, pre, inv_e)


@nb.njit(cache=True)
def segment_ok(q0, q1, step, include_end, chain, s_frame, s_centre, s_radius,
               e_frame, e_kind, e_params, e_pose, g_frame, g_centre, g_radius, g_elem, g_start,
               ent_s, use_hand, pts, h_start, h_centre, h_radius, obj_inv, lo, pitch, vals,
               min_clear, obs, frames, pre, inv_e):
    """States ``q0 + t (q1 - q0)``, ``t = k / n`` for ``k = 1..n`` (``n - 1`` without the end),
    with ``n = ceil(|q1 - q0| / step)``; the end first, then coarse to fine."""
    dof = q0.shape[0]
    d2 = 0.0
    for i in range(dof):
        d2 += (q1[i] - q0[i]) ** 2
    n = max(1, int(np.ceil(np.sqrt(d2) / step - 1e-9)))
    q = np.empty(dof)
    if include_end:
        if not state_ok(q1, chain, s_frame, s_centre, s_radius, e_frame, e_kind,
                        e_params, e_pose, g_frame, g_centre, g_radius, g_elem, g_start, ent_s,
                        use_hand, pts, h_start, h_centre, h_radius, obj_inv, lo, pitch, vals,
                        min_clear, obs, frames, pre, inv_e):
            return False
    # a queue of intervals [lo, hi] of k, each checked at its middle
    queue = np.empty((2 * n + 1, 2), dtype=np.int64)
    queue[0, 0] = 0
    queue[0, 1] = n
    head = 0
    tail = 1
    while head < tail:
        a0 = queue[head, 0]
        b0 = queue[head, 1]
        head += 1
        if b0 - a0 < 2:
            continue
        k = (a0 + b0) // 2
        t = k / n
        for i in range(dof):
            q[i] = q0[i] + t * (q1[i] - q0[i])
        if not state_ok(q, chain, s_frame, s_centre, s_radius, e_frame, e_kind,
                        e_params, e_pose, g_frame, g_centre, g_radius, g_elem, g_start, ent_s,
                        use_hand, pts, h_start, h_centre, h_radius, obj_inv, lo, pitch, vals,
                        min_clear, obs, frames, pre, inv_e):
            return False
        queue[tail, 0] = a0
        queue[tail, 1] = k
        queue[tail + 1, 0] = k
        queue[tail + 1, 1] = b0
        tail += 2
    return True


@nb.njit(cache=True)
def _segment_call(q0, q1, step, include_end, chain, s_frame, s_centre, s_radius,
                  e_frame, e_kind, e_params, e_pose, g_frame, g_centre, g_radius, g_elem,
                  g_start, ent_s, use_hand, pts, h_start, h_centre, h_radius, obj_inv, lo, pitch,
                  vals, min_clear, obs):
    frames, pre, inv_e = scratch(chain.origins.shape[0], e_frame.shape[0])
    return segment_ok(q0, q1, step, include_end, chain, s_frame, s_centre,
                      s_radius, e_frame, e_kind, e_params, e_pose, g_frame, g_centre, g_radius,
                      g_elem, g_start, ent_s, use_hand, pts, h_start, h_centre, h_radius,
                      obj_inv, lo, pitch, vals, min_clear, obs, frames, pre, inv_e)


@nb.njit(cache=True)
def _hand_poses_ok(F, n_frames, s_frame, s_centre, s_radius, e_frame, e_kind, e_params, e_pose,
                   g_frame, g_centre, g_radius, g_elem, g_start, ent_s, use_hand, pts, h_start,
                   h_centre, h_radius, obj_inv, lo, pitch, vals, min_clear, obs, out):
    """Last-frame poses ``F (N, 4, 4)`` against the base-frame elements (groups given) and,
    with ``use_hand``, the object: the checks that depend on the hand's pose alone."""
    frames = np.zeros((n_frames, 4, 4))
    for k in range(n_frames):
        for i in range(4):
            frames[k, i, i] = 1.0
    inv_e = np.empty((e_frame.shape[0], 4, 4))
    for n in range(F.shape[0]):
        frames[n_frames - 1] = F[n]
        ok = not _robot_collides(frames, s_frame, s_centre, s_radius, e_frame, e_kind,
                                 e_params, e_pose, g_frame, g_centre, g_radius, g_elem,
                                 g_start, ent_s, inv_e)
        if ok and use_hand:
            ok = _hand_clear(F[n], pts, h_start, h_centre, h_radius, obj_inv, lo, pitch, vals,
                             min_clear, obs)
        out[n] = ok


def _hand_groups(groups: tuple, e_frame: np.ndarray, last: int) -> tuple:
    """The groups of spheres on the last frame against elements on the base frame."""
    g_frame, C, R, g_elem, starts, ent_s = groups
    keep = np.flatnonzero((g_frame == last) & (e_frame[g_elem] == 0))
    parts = [ent_s[starts[g]:starts[g + 1]] for g in keep]
    st = np.cumsum([0] + [len(x) for x in parts]).astype(np.int64)
    ent = np.concatenate(parts).astype(np.int64) if parts else np.zeros(0, dtype=np.int64)
    return (np.ascontiguousarray(g_frame[keep]), np.ascontiguousarray(C[keep]),
            np.ascontiguousarray(R[keep]), np.ascontiguousarray(g_elem[keep]), st, ent)


def _pair_groups(col: CollisionModel) -> tuple:
    """The model's pair entries regrouped by (link pair, element), with bounding spheres."""
    key = col.pair_link.astype(np.int64) * (len(col.e.kind) + 1) + col.pair_e
    order = np.argsort(key, kind="stable")
    ent_s = np.ascontiguousarray(col.pair_s[order], dtype=np.int64)
    k_sorted = key[order]
    if len(order):
        cut = np.flatnonzero(np.diff(k_sorted)) + 1
        starts = np.concatenate([[0], cut, [len(order)]]).astype(np.int64)
    else:
        starts = np.zeros(1, dtype=np.int64)
    first = ent_s[starts[:-1]]
    g_frame = np.ascontiguousarray(col.s_frame[first], dtype=np.int64)
    g_elem = np.ascontiguousarray(col.pair_e[order][starts[:-1]], dtype=np.int64)
    C, R = bounding_groups(col.s_centre[ent_s], col.s_radius[ent_s], starts)
    return g_frame, C, R, g_elem, starts, ent_s


_NO_HAND = (np.zeros((0, 3)), np.zeros(1, dtype=np.int64), np.zeros((0, 3)), np.zeros(0),
            np.eye(4), np.zeros(3), 1.0, np.zeros((2, 2, 2)))


class HandObstacles(NamedTuple):
    """Shapes the hand's points keep ``clearance`` (m) from, as the kernel's primitives:
    ``kind (K,)``, ``params (K, 3)`` and ``inv_pose (K, 4, 4)`` (base frame -> shape)."""

    kind: np.ndarray
    params: np.ndarray
    inv_pose: np.ndarray
    clearance: float

    @classmethod
    def of(cls, shapes, clearance: float) -> HandObstacles:
        p = pack_shapes(list(shapes))
        return cls(p.kind, p.params, p.inv, float(clearance))


_NO_OBSTACLES = HandObstacles.of((), 0.0)


class Checker:
    """Validity of configurations and straight segments for one collision model.

    ``hand`` adds the exact hand-object check: a state is invalid when any hand point lies
    closer to the object than ``min_clearance`` (m; 0: touching is invalid; negative: that
    much penetration is accepted).
    """

    def __init__(self, collision: CollisionModel, hand: HandSurface | None = None,
                 min_clearance: float = 0.0) -> None:
        self.collision = collision
        self.model = collision.model
        chain = chain_arrays(self.model)
        c = collision
        groups = _pair_groups(c)
        geom = (c.s_frame, c.s_centre, c.s_radius, c.e.frame, c.e.kind, c.e.params, c.e.pose)
        self._robot = (chain, *geom, *groups)
        last = self.model.n_frames - 1
        self._pose = (self.model.n_frames, *geom, *_hand_groups(groups, c.e.frame, last))
        self._set_hand(hand, min_clearance)

    def _set_hand(self, hand: HandSurface | None, min_clearance: float) -> None:
        self.hand = hand
        self.min_clearance = float(min_clearance)
        if hand is None:
            h = _NO_HAND
            obs = _NO_OBSTACLES
        else:
            obs = hand.packed_obstacles
            h = (np.ascontiguousarray(hand.points, dtype=float),
                 np.ascontiguousarray(hand.starts, dtype=np.int64),
                 np.ascontiguousarray(hand.centres, dtype=float),
                 np.ascontiguousarray(hand.radii, dtype=float),
                 np.ascontiguousarray(hand.obj_inv, dtype=float),
                 np.ascontiguousarray(hand.lo, dtype=float), float(hand.pitch),
                 np.ascontiguousarray(hand.values, dtype=float))
        self.args = (*self._robot, hand is not None, *h, self.min_clearance, obs)
        self._pose_args = (*self._pose, hand is not None, *h, self.min_clearance, obs)

    def with_hand(self, hand: HandSurface | None, min_clearance: float) -> Checker:
        """The same robot checks with another hand-object check (shares the arrays)."""
        out = copy.copy(self)
        out._set_hand(hand, min_clearance)
        return out

    def valid(self, q) -> np.ndarray | bool:
        """Boolean ``(N,)`` for ``(N, dof)`` (or a bool for one configuration)."""
        Q, single = configurations(self.model, q)
        out = np.zeros(len(Q), dtype=np.bool_)
        _states_ok(Q, *self.args, out)  # type: ignore[call-arg]
        return bool(out[0]) if single else out

    def valid_one(self, q: np.ndarray) -> bool:
        """One configuration (contiguous float ``(dof,)``, unchecked: the planner's hot path)."""
        out = np.zeros(1, dtype=np.bool_)
        _states_ok(q.reshape(1, -1), *self.args, out)  # type: ignore[call-arg]
        return bool(out[0])

    def segment_valid(self, q0: np.ndarray, q1: np.ndarray, step: float,
                      include_end: bool = True) -> bool:
        """Every state of the straight segment ``q0 -> q1`` at spacing <= ``step`` (the start
        is assumed checked; ``include_end=False`` leaves out the end state too)."""
        return bool(_segment_call(np.ascontiguousarray(q0, dtype=float),
                                  np.ascontiguousarray(q1, dtype=float), float(step),
                                  bool(include_end), *self.args))  # type: ignore[call-arg]

    def hand_pose_valid(self, F: np.ndarray) -> np.ndarray:
        """Boolean ``(N,)``: the checks that depend on the hand's pose alone, for poses of the
        chain's last frame ``F (N, 4, 4)`` (base frame): links carried by that frame against
        the base frame's elements (fixtures, table, obstacles, the robot's fixed links) and
        the hand against the object. A necessary condition of :meth:`valid`."""
        F = np.ascontiguousarray(np.asarray(F, dtype=float).reshape(-1, 4, 4))
        out = np.zeros(len(F), dtype=np.bool_)
        _hand_poses_ok(F, *self._pose_args, out)  # type: ignore[call-arg]
        return out

    def path_valid(self, path: np.ndarray, step: float) -> bool:
        """The start state and every segment of ``path (M, dof)``."""
        P = np.asarray(path, dtype=float)
        if not self.valid_one(np.ascontiguousarray(P[0])):
            return False
        return all(self.segment_valid(P[i], P[i + 1], step) for i in range(len(P) - 1))
