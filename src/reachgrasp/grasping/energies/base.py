"""The energy interface: a state in, an energy (lower is better) out, plus diagnostics.

An energy reads a :class:`~reachgrasp.grasping.search_state.SearchState` and returns a float;
sub-terms it computes go into ``state.terms`` through :meth:`SearchState.term` so a combined
energy reuses them instead of recomputing (``"contact"`` = contact energy C, ``"potential"`` =
potential quality energy P, both in GraspIt units). ``bind`` is called once per planning run
with the :class:`~reachgrasp.grasping.search_state.PlanningContext` before any evaluation.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from dataclasses import dataclass, field
from typing import ClassVar

__all__ = ["Energy", "EnergyResult", "register_energy", "ENERGY_REGISTRY"]

ENERGY_REGISTRY: dict[str, type] = {}


@dataclass(frozen=True)
class EnergyResult:
    """An energy value and the terms computed on the way (name -> value)."""

    energy: float
    terms: dict = field(default_factory=dict)


class Energy(ABC):
    """Base class of all energies. Subclasses implement :meth:`evaluate`."""

    name: ClassVar[str] = ""
    #: True if the energy needs the potential-quality term (used only for profiling/hints).
    uses_potential: ClassVar[bool] = False

    def bind(self, context) -> None:  # noqa: B027 - optional hook
        """Precompute per-run data from the planning context (optional)."""

    @abstractmethod
    def evaluate(self, state) -> float:
        """Energy of ``state`` (lower is better); may record terms in ``state.terms``."""

    def __call__(self, state) -> EnergyResult:
        e = float(self.evaluate(state))
        return EnergyResult(e, dict(state.terms))


def register_energy(*names: str):
    """Class decorator registering an :class:`Energy` under one or more names."""

    def deco(cls):
        if not (isinstance(cls, type) and issubclass(cls, Energy)):
            raise TypeError("register_energy expects an Energy subclass")
        if not cls.name:
            cls.name = names[0]
        for n in names:
            ENERGY_REGISTRY[n] = cls
        return cls

    return deco
