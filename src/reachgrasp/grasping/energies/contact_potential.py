"""GraspIt's "contacts and potential" energy (GUIDED_POTENTIAL_QUALITY_ENERGY, SA-C&P).

``E = P`` if the potential quality energy ``P < 0`` (potential force closure), else the
contact energy ``C``. Both terms are left in ``state.terms`` for combined energies.
"""

from __future__ import annotations

from reachgrasp.grasping.energies.base import Energy, EnergyKernel, energy_kernel, register_energy
from reachgrasp.grasping.energies.contact import contact_energy, contact_energy_kernel
from reachgrasp.grasping.energies.potential import potential_energy, potential_energy_kernel

__all__ = ["ContactPotentialEnergy"]


@energy_kernel
def _kernel(fp, tab, ip, T, dofs, dist, cos, points, normals, mu, terms):
    p = potential_energy_kernel(dist, cos, normals, mu)
    terms[1] = p
    if p < 0:
        return p
    c = contact_energy_kernel(dist, cos)
    terms[0] = c
    return c


@register_energy("contact_potential")
class ContactPotentialEnergy(Energy):
    """SA-C&P: potential quality where it shows closure, contact energy elsewhere."""


    def evaluate(self, state) -> float:
        p = potential_energy(state)
        if p < 0:
            return p
        return contact_energy(state)

    def kernel(self) -> EnergyKernel:
        return EnergyKernel(_kernel, ("contact", "potential"))
