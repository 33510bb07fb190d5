"""Surface samples of primitive and mesh shapes (collision samples of hand links).

Points are in the shape's parent frame (metres), about ``spacing`` apart.
"""

from __future__ import annotations

import numpy as np

from reachgrasp.errors import ModelError
from reachgrasp.geometry.shapes import Box, Capsule, Cylinder, Mesh, Shape, Sphere

__all__ = ["surface_points"]


def _grid_face(u: float, v: float, spacing: float) -> np.ndarray:
    nu = max(2, int(np.ceil(u / spacing)) + 1)
    nv = max(2, int(np.ceil(v / spacing)) + 1)
    a, b = np.meshgrid(np.linspace(-u / 2, u / 2, nu), np.linspace(-v / 2, v / 2, nv),
                       indexing="ij")
    return np.stack([a.ravel(), b.ravel()], axis=1)


def surface_points(shape: Shape, spacing: float) -> np.ndarray:
    """Points ``(n, 3)`` on the surface of a primitive, in its parent frame, ``spacing`` m apart."""
    local: np.ndarray
    if isinstance(shape, Box):
        sx, sy, sz = np.asarray(shape.size, float)
        pts = []
        for ax, (u, v, w) in enumerate([(sy, sz, sx), (sx, sz, sy), (sx, sy, sz)]):
            uv = _grid_face(u, v, spacing)
            for sgn in (-1, 1):
                p = np.zeros((len(uv), 3))
                others = [i for i in range(3) if i != ax]
                p[:, others[0]] = uv[:, 0]
                p[:, others[1]] = uv[:, 1]
                p[:, ax] = sgn * w / 2
                pts.append(p)
        local = np.unique(np.round(np.vstack(pts), 9), axis=0)
    elif isinstance(shape, Sphere):
        n = max(12, int(4 * np.pi * shape.radius**2 / spacing**2))
        i = np.arange(n) + 0.5
        phi = np.arccos(1 - 2 * i / n)
        th = np.pi * (1 + 5**0.5) * i
        local = shape.radius * np.stack([np.cos(th) * np.sin(phi), np.sin(th) * np.sin(phi),
                                         np.cos(phi)], axis=1)
    elif isinstance(shape, (Cylinder, Capsule)):
        r, L = float(shape.radius), float(shape.length)
        nc = max(8, int(np.ceil(2 * np.pi * r / spacing)))
        nz = max(2, int(np.ceil(L / spacing)) + 1)
        t = np.linspace(0, 2 * np.pi, nc, endpoint=False)
        z = np.linspace(-L / 2, L / 2, nz)
        T, Z = np.meshgrid(t, z, indexing="ij")
        side = np.stack([r * np.cos(T).ravel(), r * np.sin(T).ravel(), Z.ravel()], axis=1)
        caps = []
        for rr in np.arange(r, 0, -spacing):
            k = max(6, int(np.ceil(2 * np.pi * rr / spacing)))
            tt = np.linspace(0, 2 * np.pi, k, endpoint=False)
            ring = np.stack([rr * np.cos(tt), rr * np.sin(tt), np.zeros(k)], axis=1)
            caps.append(ring)
        caps.append(np.zeros((1, 3)))
        disk = np.vstack(caps)
        if isinstance(shape, Capsule):
            sph = surface_points(Sphere(radius=r), spacing)
            ends = np.vstack([sph[sph[:, 2] >= 0] + [0, 0, L / 2],
                              sph[sph[:, 2] < 0] - [0, 0, L / 2]])
            local = np.vstack([side, ends])
        else:
            local = np.vstack([side, disk + [0, 0, L / 2], disk - [0, 0, L / 2]])
    elif isinstance(shape, Mesh):
        import trimesh

        n = int(np.clip(shape.mesh.area / spacing**2, 50, 5000))
        local = trimesh.sample.sample_surface_even(shape.mesh, n, seed=0)[0]
    else:  # pragma: no cover - all shape types handled above
        raise ModelError(f"unsupported collision shape {type(shape).__name__}")
    return local @ shape.pose[:3, :3].T + shape.pose[:3, 3]
