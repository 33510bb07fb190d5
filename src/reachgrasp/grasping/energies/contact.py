"""GraspIt's contact energy (distances in mm as in GraspIt).

``E = (1/N) sum_i [ d_i + 50 (1 - cos theta_i) ]`` over all N virtual contacts, ``d_i`` the
distance (mm) from the contact to the closest object point and ``cos theta_i`` the cosine
between the contact normal and the direction to that point.
"""

from __future__ import annotations

import numba as nb

from reachgrasp.grasping.energies.base import Energy, EnergyKernel, energy_kernel, register_energy

__all__ = ["ContactEnergy", "contact_energy"]

M_TO_MM = 1000.0


@nb.njit(cache=True)
def contact_energy_kernel(distance_m, cos):
    """Mean over contacts of ``d_mm + 50 (1 - cos)``."""
    acc = 0.0
    for i in range(distance_m.shape[0]):
        acc += distance_m[i] * M_TO_MM + 50.0 * (1.0 - cos[i])
    return acc / distance_m.shape[0]


@energy_kernel
def _kernel(fp, tab, ip, T, dofs, dist, cos, points, normals, mu, terms):
    c = contact_energy_kernel(dist, cos)
    terms[0] = c
    return c


def _contact(state) -> float:
    vc = state.vc
    return contact_energy_kernel(vc.distance, vc.cos)


def contact_energy(state) -> float:
    """Contact energy C of ``state`` (memoised in ``state.terms['contact']``)."""
    return state.term("contact", _contact)


@register_energy("contact")
class ContactEnergy(Energy):
    """Contact energy: virtual contacts close to and facing the object."""

    def evaluate(self, state) -> float:
        return contact_energy(state)

    def kernel(self) -> EnergyKernel:
        return EnergyKernel(_kernel, ("contact",))
