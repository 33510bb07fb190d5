"""The reachability map inverted: from which base poses on the floor a hand pose is reachable.

A base on the floor at ``B = (x, y, yaw)`` (world frame, base origin at z = 0) sees a world
pose ``L`` of the reachability link as ``inv(B) @ L``: the same z, roll and pitch (ZYX), the
yaw less ``yaw``, and the position rotated by ``-yaw`` about the base origin. So for one
link pose and one base yaw the map's values over every base position are one 2-D slice of
the map, at the link's z, roll, pitch and yaw, over the grid's x and y nodes, read back at
the rotated offsets. :func:`inverse_scores` evaluates these slices with the field's own
interpolation (multilinear interpolation is separable, so interpolating z, roll, pitch and
yaw at the x, y nodes first and then x, y bilinearly gives the 6-D field's value) and reads
them at all base positions at once.

:func:`hand_candidates` gives the link poses scored: the hand approaching the object's
centre from around and above (world frame), those whose link or hand root lies inside the
table or an obstacle left out (the paper's position rule, the same in every frame).
"""

from __future__ import annotations

from dataclasses import dataclass

import numba as nb
import numpy as np

from reachgrasp.geometry.shapes import Shape
from reachgrasp.reachability.field import ReachabilityField
from reachgrasp.transforms import matrix_to_rpy

__all__ = ["HandCandidates", "hand_candidates", "inverse_scores"]


@dataclass(frozen=True)
class HandCandidates:
    """Hand poses on the object, world frame: ``hand (K, 4, 4)`` the hand root, ``link
    (K, 4, 4)`` the reachability link (``hand @ hand_to_link``)."""

    hand: np.ndarray
    link: np.ndarray

    def __len__(self) -> int:
        return len(self.link)


def _frame(x: np.ndarray, up: np.ndarray) -> np.ndarray:
    """A rotation whose x axis is ``x`` and whose z axis is as close to ``up`` as it can be."""
    x = x / np.linalg.norm(x)
    y = np.cross(up, x)
    if np.linalg.norm(y) < 1e-9:
        y = np.cross(np.array([1.0, 0.0, 0.0]), x)
        if np.linalg.norm(y) < 1e-9:
            y = np.cross(np.array([0.0, 1.0, 0.0]), x)
    y /= np.linalg.norm(y)
    return np.column_stack([x, y, np.cross(x, y)])


def hand_candidates(object_pose: np.ndarray, bounds: np.ndarray, approach: np.ndarray,
                    hand_to_link: np.ndarray, shapes: list[Shape], azimuths: int = 16,
                    tilts: tuple[float, ...] = (0.0, np.pi / 4), rolls: int = 2,
                    top: int = 4) -> HandCandidates:
    """Hand poses approaching the object (pose ``object_pose``, world frame; surface
    ``bounds (2, 3)`` in its frame) along ``azimuths`` directions in the floor plane at each
    downward tilt of ``tilts`` (rad), each with ``rolls`` rolls about the approach axis, and
    ``top`` from straight above. ``approach`` is the hand's approach frame in its root frame
    (4x4, its z axis the approach direction); the approach point is put at the object's
    half-width from its centre, against the direction of approach. Candidates whose link
    origin or hand root lies inside a shape of ``shapes`` (world frame) are left out."""
    lo, hi = np.asarray(bounds, float)
    corners = np.array([[a, b, c] for a in (lo[0], hi[0]) for b in (lo[1], hi[1])
                        for c in (lo[2], hi[2])])
    w = corners @ object_pose[:3, :3].T + object_pose[:3, 3]
    centre = 0.5 * (w.min(axis=0) + w.max(axis=0))
    half = 0.5 * (w.max(axis=0) - w.min(axis=0))
    up = np.array([0.0, 0.0, 1.0])
    a_dir = approach[:3, 2] / np.linalg.norm(approach[:3, 2])
    a_pt = approach[:3, 3]
    G = _frame(a_dir, np.cross(a_dir, [0.0, 1.0, 0.0]) if abs(a_dir[1]) < 0.9 else up)
    dirs: list[tuple[np.ndarray, float, float]] = []
    for t in tilts:
        for i in range(azimuths):
            phi = 2 * np.pi * i / azimuths
            d = np.array([np.cos(t) * np.cos(phi), np.cos(t) * np.sin(phi), -np.sin(t)])
            r = np.hypot(half[0] * np.cos(phi), half[1] * np.sin(phi)) * np.cos(t) \
                + half[2] * np.sin(t)
            for k in range(rolls):
                dirs.append((d, r, np.pi * k / max(rolls, 1)))
    for k in range(top):
        dirs.append((-up, half[2], np.pi * k / max(top, 1)))
    hands, links = [], []
    for d, r, roll in dirs:
        ref = np.array([np.cos(roll), np.sin(roll), 0.0]) if d[2] < -0.999 else up
        F = _frame(d, ref)
        if not d[2] < -0.999 and roll:
            c, s = np.cos(roll), np.sin(roll)
            F = F @ np.array([[1, 0, 0], [0, c, -s], [0, s, c]])
        R = F @ G.T  # hand root rotation: approach direction onto d
        T = np.eye(4)
        T[:3, :3] = R
        T[:3, 3] = centre - d * r - R @ a_pt
        hands.append(T)
        links.append(T @ hand_to_link)
    H, L = np.array(hands), np.array(links)
    keep = np.ones(len(L), dtype=bool)
    for s in shapes:
        keep &= s.signed_distance(L[:, :3, 3]) > 0
        keep &= s.signed_distance(H[:, :3, 3]) > 0
    return HandCandidates(H[keep], L[keep])


@nb.njit(cache=True, nogil=True, parallel=True)
def _read_slices(S, lx, ly, cy, sy, px, py, x0, dx, y0, dy, out_sum, out_n, out_max):
    """Per base position ``m`` and yaw ``j``: the sum of the positive slice values, their
    count and the largest value (``S (K, J, nx, ny)`` slices, ``lx, ly (K,)`` link
    positions, ``cy, sy (J,)`` cos and sin of the base yaws, ``px, py (M,)`` positions)."""
    K, J, nx, ny = S.shape
    for m in nb.prange(px.shape[0]):
        for j in range(J):
            tot = 0.0
            cnt = 0
            best = -1e30
            for k in range(K):
                ox = lx[k] - px[m]
                oy = ly[k] - py[m]
                u = (cy[j] * ox + sy[j] * oy - x0) / dx
                v = (-sy[j] * ox + cy[j] * oy - y0) / dy
                if u < 0.0 or v < 0.0 or u > nx - 1 or v > ny - 1:
                    continue
                i0 = min(int(u), nx - 2)
                j0 = min(int(v), ny - 2)
                tu = u - i0
                tv = v - j0
                a = S[k, j, i0, j0] + tu * (S[k, j, i0 + 1, j0] - S[k, j, i0, j0])
                b = S[k, j, i0, j0 + 1] + tu * (S[k, j, i0 + 1, j0 + 1] - S[k, j, i0, j0 + 1])
                val = a + tv * (b - a)
                if val > best:
                    best = val
                if val > 0.0:
                    tot += val
                    cnt += 1
            out_sum[m, j] = tot
            out_n[m, j] = cnt
            out_max[m, j] = best


def inverse_scores(field: ReachabilityField, link_world: np.ndarray, positions: np.ndarray,
                   yaws: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """For link poses ``link_world (K, 4, 4)`` (world frame) and base poses at
    ``positions (M, 2)`` (m, world frame) with ``yaws (J,)`` (rad): per base pose the sum of
    the field's positive values at the link poses (SDF units, the reachable ones' depth),
    how many are positive, and the largest value; each ``(M, J)``. A link pose outside the
    grid's x, y node box reads as unreachable."""
    spec = field.spec
    L = np.asarray(link_world, float).reshape(-1, 4, 4)
    P = np.asarray(positions, float).reshape(-1, 2)
    yaws = np.asarray(yaws, float).ravel()
    M, J, K = len(P), len(yaws), len(L)
    out_sum, out_max = np.zeros((M, J)), np.full((M, J), -np.inf)
    out_n = np.zeros((M, J), dtype=np.int64)
    if not (M and J and K):
        return out_sum, out_n, out_max
    nx, ny = spec.shape[0], spec.shape[1]
    xs = spec.mins[0] + spec.steps[0] * np.arange(nx)
    ys = spec.mins[1] + spec.steps[1] * np.arange(ny)
    rpy = matrix_to_rpy(L[:, :3, :3])  # (K, 3) ZYX roll, pitch, yaw
    # the query rows: (K, J, nx, ny) poses at the grid's x, y nodes
    Q = np.empty((K, J, nx, ny, 6))
    Q[..., 0] = xs[None, None, :, None]
    Q[..., 1] = ys[None, None, None, :]
    Q[..., 2] = L[:, 2, 3][:, None, None, None]
    Q[..., 3] = rpy[:, 0][:, None, None, None]
    Q[..., 4] = rpy[:, 1][:, None, None, None]
    Q[..., 5] = (rpy[:, 2][:, None] - yaws[None, :])[:, :, None, None]
    S = field.value(Q.reshape(-1, 6)).reshape(K, J, nx, ny)
    if nx < 2 or ny < 2:  # a grid of one node along x or y: no slice to read across
        return out_sum, out_n, out_max
    _read_slices(np.ascontiguousarray(S), np.ascontiguousarray(L[:, 0, 3]),
                 np.ascontiguousarray(L[:, 1, 3]), np.cos(yaws), np.sin(yaws),
                 np.ascontiguousarray(P[:, 0]), np.ascontiguousarray(P[:, 1]),
                 float(spec.mins[0]), float(spec.steps[0]), float(spec.mins[1]),
                 float(spec.steps[1]), out_sum, out_n, out_max)
    return out_sum, out_n, out_max
