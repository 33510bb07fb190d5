"""Spheres whose union covers a primitive (for sphere-versus-primitive collision tests).

Centres are in the primitive's own frame (metres); see :mod:`reachgrasp.geometry.kernels`
for the codes and parameters.
"""

from __future__ import annotations

import numpy as np

from reachgrasp.geometry.kernels import BOX, CAPSULE, SPHERE

__all__ = ["covering_spheres"]


def _grid_centres(extent: np.ndarray, n: np.ndarray) -> np.ndarray:
    axes = [(np.arange(k) + 0.5) / k * e - 0.5 * e for e, k in zip(extent, n, strict=True)]
    return np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1).reshape(-1, 3)


def covering_spheres(kind: int, params: np.ndarray, max_spheres: int = 48
                     ) -> tuple[np.ndarray, np.ndarray]:
    """Spheres (centres (K, 3) in the primitive's frame, radii (K,)) whose union contains it."""
    if kind == SPHERE:
        return np.zeros((1, 3)), np.array([params[0]])
    if kind == BOX:
        ext = 2.0 * np.asarray(params, float)
        t = ext.min()
        cell = t / 2.0
        while True:
            n = np.maximum(1, np.ceil(ext / cell - 1e-9)).astype(int)
            n[np.argmin(ext)] = 1  # one layer across the thinnest side
            if n.prod() <= max_spheres:
                break
            cell *= 1.25
        c: np.ndarray = _grid_centres(ext, n)
        return c, np.full(len(c), 0.5 * np.linalg.norm(ext / n))
    r, hl = float(params[0]), float(params[1])
    if kind == CAPSULE:
        n = min(max_spheres - 1, max(1, int(np.ceil(2 * hl / r))))
        z = np.linspace(-hl, hl, n + 1)
        h = 2 * hl / n  # neighbouring spheres overlap enough to cover the swept side
        return (np.stack([np.zeros_like(z), np.zeros_like(z), z], axis=1),
                np.full(n + 1, np.hypot(r, 0.5 * h)))
    # cylinder
    L = 2 * hl
    if r <= L:
        n = min(max_spheres, max(1, int(np.ceil(L / r))))
        h = L / n
        zc = (np.arange(n) + 0.5) * h - hl
        cz = np.stack([np.zeros(n), np.zeros(n), zc], axis=1)
        return cz, np.full(n, np.hypot(r, 0.5 * h))
    # flat disk: square columns across the face, one layer through the height
    m = max(1, int(np.ceil(2 * r / L)))
    while m * m > max_spheres:
        m -= 1
    side = 2 * r / m
    xy = (np.arange(m) + 0.5) * side - r
    X, Y = np.meshgrid(xy, xy, indexing="ij")
    pts = np.stack([X.ravel(), Y.ravel(), np.zeros(X.size)], axis=1)
    # keep columns whose square touches the disk
    near = np.hypot(np.maximum(np.abs(pts[:, 0]) - side / 2, 0),
                    np.maximum(np.abs(pts[:, 1]) - side / 2, 0)) <= r
    pts = pts[near]
    return pts, np.full(len(pts), np.sqrt(2 * (side / 2) ** 2 + hl ** 2))
