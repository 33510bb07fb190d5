"""Pluggable grasp energies (lower is better).

Every energy is a subclass of :class:`~reachgrasp.grasping.energies.base.Energy` registered
with :func:`register_energy`; every module in this package is imported on first lookup, so a
new energy is just a new file here (e.g. ``reachability.py``) decorated with
``@register_energy("name")``.
"""

from __future__ import annotations

import importlib
import pkgutil

from reachgrasp.grasping.energies.base import (
    ENERGY_REGISTRY,
    Energy,
    EnergyResult,
    register_energy,
)

__all__ = ["Energy", "EnergyResult", "register_energy", "get_energy", "available_energies"]

_loaded = False


def _discover() -> None:
    global _loaded
    if _loaded:
        return
    for info in pkgutil.iter_modules(__path__):
        if info.name != "base":
            importlib.import_module(f"{__name__}.{info.name}")
    _loaded = True


def available_energies() -> list[str]:
    """Registered energy names (including aliases)."""
    _discover()
    return sorted(ENERGY_REGISTRY)


def get_energy(name: str, **options) -> Energy:
    """Instantiate a registered energy by name; raises InputError for an unknown name."""
    from reachgrasp.errors import InputError

    _discover()
    cls = ENERGY_REGISTRY.get(name)
    if cls is None:
        raise InputError(f"unknown energy '{name}' (available: {', '.join(available_energies())})")
    return cls(**options)
