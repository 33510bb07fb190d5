"""The one signed-distance kernel of the primitive shapes (numba, metres, negative inside).

Shapes are coded by :class:`ShapeCode`; parameters are three numbers per shape
(``params``): sphere ``(r, 0, 0)``, box half sizes ``(hx, hy, hz)``, cylinder and capsule
``(r, half length, 0)``. Boxes are centred on their frame, cylinders and capsules have their
axis along the frame's z. The kernels are inlined into their callers, which compile them with
their own floating-point flags.
"""

from __future__ import annotations

from enum import IntEnum

import numba as nb
import numpy as np

__all__ = ["ShapeCode", "SPHERE", "BOX", "CYLINDER", "CAPSULE", "local_sdf", "posed_sdf",
           "local_sdf_batch"]


class ShapeCode(IntEnum):
    """Type code of a packed primitive."""

    SPHERE = 0
    BOX = 1
    CYLINDER = 2
    CAPSULE = 3


SPHERE, BOX, CYLINDER, CAPSULE = (int(c) for c in ShapeCode)


@nb.njit(cache=True, inline="always")
def local_sdf(kind, prm, x, y, z):
    """Signed distance (m) of the point ``(x, y, z)`` in the shape's own frame."""
    if kind == SPHERE:
        return np.sqrt(x * x + y * y + z * z) - prm[0]
    if kind == BOX:
        qx, qy, qz = abs(x) - prm[0], abs(y) - prm[1], abs(z) - prm[2]
        ox, oy, oz = max(qx, 0.0), max(qy, 0.0), max(qz, 0.0)
        return np.sqrt(ox * ox + oy * oy + oz * oz) + min(max(qx, max(qy, qz)), 0.0)
    if kind == CYLINDER:
        d1 = np.sqrt(x * x + y * y) - prm[0]
        d2 = abs(z) - prm[1]
        o1, o2 = max(d1, 0.0), max(d2, 0.0)
        return np.sqrt(o1 * o1 + o2 * o2) + min(max(d1, d2), 0.0)
    zc = min(max(z, -prm[1]), prm[1])  # capsule
    dz = z - zc
    return np.sqrt(x * x + y * y + dz * dz) - prm[0]


@nb.njit(cache=True, inline="always")
def posed_sdf(kind, inv, prm, x, y, z):
    """Signed distance (m) of a point given in the parent frame; ``inv`` is the inverse of
    the shape's pose (4x4, parent to shape frame)."""
    px = inv[0, 0] * x + inv[0, 1] * y + inv[0, 2] * z + inv[0, 3]
    py = inv[1, 0] * x + inv[1, 1] * y + inv[1, 2] * z + inv[1, 3]
    pz = inv[2, 0] * x + inv[2, 1] * y + inv[2, 2] * z + inv[2, 3]
    return local_sdf(kind, prm, px, py, pz)


@nb.njit(cache=True)
def local_sdf_batch(kind, prm, P, out):
    """``out[i]`` = signed distance of the points ``P (N, 3)`` in the shape's frame."""
    for i in range(P.shape[0]):
        out[i] = local_sdf(kind, prm, P[i, 0], P[i, 1], P[i, 2])
