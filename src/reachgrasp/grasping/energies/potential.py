"""GraspIt's potential quality energy (distances in mm as in GraspIt).

Each virtual contact's friction-cone forces are scaled by ``s_i = cos(3.14 d_i / 50) + 1`` when
``d_i <= 50`` mm and ``cos theta_i >= 0.7``, else 0; a contact is active when ``s_i > 0.25``.
With fewer than 3 active contacts ``gq = -1``; otherwise ``gq`` is the epsilon of the 3-D
force-only L1 hull of the scaled edge forces of all contacts with ``s_i > 0``. The energy is
``-gq`` when ``gq > 0`` (potential force closure) and ``+1`` otherwise.
"""

from __future__ import annotations

import numba as nb
import numpy as np

from reachgrasp.grasping.energies.base import Energy, EnergyKernel, energy_kernel, register_energy
from reachgrasp.grasping.quality import epsilon_3d_forces, hull_epsilon_3d

__all__ = ["PotentialQualityEnergy", "potential_energy", "potential_quality"]

M_TO_MM = 1000.0


@nb.njit(cache=True, fastmath=True)
def scaled_forces(dist, cos, normals, mu, n_edges, to_mm):
    """Scaled cone-edge forces ``(m, 3)`` of contacts with s > 0 and the active count;
    ``dist * to_mm`` are the distances in mm.

    Also returns False as third value when a cheap separating direction proves the origin
    is not inside the force hull (so qhull can be skipped).
    """
    nc = dist.shape[0]
    d_mm = dist * to_mm
    s = np.zeros(nc)
    active = 0
    used = 0
    for i in range(nc):
        if d_mm[i] <= 50.0 and cos[i] >= 0.7:
            s[i] = np.cos(3.14 * d_mm[i] / 50.0) + 1.0
            if s[i] > 0.25:
                active += 1
            if s[i] > 0.0:
                used += 1
    F = np.empty((used * n_edges, 3))
    k = 0
    for i in range(nc):
        if s[i] <= 0.0:
            continue
        nx, ny, nz = normals[i, 0], normals[i, 1], normals[i, 2]
        if abs(nx) < 0.9:
            rx, ry, rz = 1.0, 0.0, 0.0
        else:
            rx, ry, rz = 0.0, 1.0, 0.0
        tx = ny * rz - nz * ry
        ty = nz * rx - nx * rz
        tz = nx * ry - ny * rx
        tn = np.sqrt(tx * tx + ty * ty + tz * tz)
        tx /= tn
        ty /= tn
        tz /= tn
        ux = ny * tz - nz * ty
        uy = nz * tx - nx * tz
        uz = nx * ty - ny * tx
        for j in range(n_edges):
            a = 2.0 * np.pi * j / n_edges
            c = mu[i] * np.cos(a)
            sn = mu[i] * np.sin(a)
            F[k, 0] = s[i] * (nx + c * tx + sn * ux)
            F[k, 1] = s[i] * (ny + c * ty + sn * uy)
            F[k, 2] = s[i] * (nz + c * tz + sn * uz)
            k += 1
    # cheap exact rejection: a direction u with u.f <= 0 for all f means no closure
    possible = active >= 3
    if possible:
        mx = 0.0
        my = 0.0
        mz = 0.0
        for r in range(F.shape[0]):
            mx += F[r, 0]
            my += F[r, 1]
            mz += F[r, 2]
        dirs = np.zeros((7 + used, 3))
        dirs[0, 0] = 1.0
        dirs[1, 0] = -1.0
        dirs[2, 1] = 1.0
        dirs[3, 1] = -1.0
        dirs[4, 2] = 1.0
        dirs[5, 2] = -1.0
        mn = np.sqrt(mx * mx + my * my + mz * mz)
        if mn > 1e-9 * F.shape[0]:  # only a well-defined mean direction
            dirs[6, 0] = -mx / mn
            dirs[6, 1] = -my / mn
            dirs[6, 2] = -mz / mn
        q = 7
        for i in range(nc):
            if s[i] > 0.0:
                dirs[q, 0] = -normals[i, 0]
                dirs[q, 1] = -normals[i, 1]
                dirs[q, 2] = -normals[i, 2]
                q += 1
        for di in range(dirs.shape[0]):
            best = -1e300
            for r in range(F.shape[0]):
                v = dirs[di, 0] * F[r, 0] + dirs[di, 1] * F[r, 1] + dirs[di, 2] * F[r, 2]
                if v > best:
                    best = v
            if best <= 1e-12 and (dirs[di, 0] != 0.0 or dirs[di, 1] != 0.0 or dirs[di, 2] != 0.0):
                possible = False
                break
    return F, active, possible


def potential_quality(state, n_edges: int = 8) -> float:
    """GraspIt's ``gq`` for the virtual contacts of ``state`` (-1 when not closure)."""
    vc = state.vc
    F, active, possible = scaled_forces(vc.distance, vc.cos, vc.normals, vc.mu, n_edges,
                                        M_TO_MM)
    if active < 3 or not possible:
        return -1.0
    return epsilon_3d_forces(F)


@nb.njit(cache=True)
def potential_energy_kernel(dist, cos, normals, mu):
    """Potential quality energy P (``-gq`` or +1) of virtual contacts, 8-edge cones."""
    F, active, possible = scaled_forces(dist, cos, normals, mu, 8, M_TO_MM)
    if active < 3 or not possible or F.shape[0] < 4:
        return 1.0
    gq = hull_epsilon_3d(F)
    return -gq if gq > 0 else 1.0


@energy_kernel
def _kernel(fp, tab, ip, T, dofs, dist, cos, points, normals, mu, terms):
    p = potential_energy_kernel(dist, cos, normals, mu)
    terms[0] = p
    return p


def _potential(state) -> float:
    gq = potential_quality(state)
    return -gq if gq > 0 else 1.0


def potential_energy(state) -> float:
    """Potential quality energy P of ``state`` (memoised in ``state.terms['potential']``)."""
    return state.term("potential", _potential)


@register_energy("potential")
class PotentialQualityEnergy(Energy):
    """Potential quality energy: negative when the virtual contacts could hold the object."""


    def evaluate(self, state) -> float:
        return potential_energy(state)

    def kernel(self) -> EnergyKernel:
        return EnergyKernel(_kernel, ("potential",))
