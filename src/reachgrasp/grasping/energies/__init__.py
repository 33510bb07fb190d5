"""Pluggable grasp energies (lower is better), found by name.

Every energy is a subclass of :class:`~reachgrasp.grasping.energies.base.Energy` registered
with :func:`register_energy` under one canonical name. On first lookup every module of this
package is imported, and so is every module named in the ``reachgrasp.energies`` entry-point
group of any installed distribution: a new energy is a new file here, or a module of another
package declared in its ``pyproject.toml``. reachgrasp's own reachability energy
(:mod:`reachgrasp.workspace.energy`) is found that way. Other spellings (``sa-cp``,
``SA-Ours``, ...) are resolved by the one alias table :data:`ALIASES`.
"""

from __future__ import annotations

import importlib
import pkgutil
from importlib import metadata

from reachgrasp.errors import InputError
from reachgrasp.grasping.energies.base import ENERGY_REGISTRY, Energy, register_energy

__all__ = ["Energy", "register_energy", "get_energy", "available_energies", "canonical_name",
           "ALIASES", "ENTRY_POINT_GROUP"]

ENTRY_POINT_GROUP = "reachgrasp.energies"

#: Other names of the registered energies (after lower-casing and '-' -> '_').
ALIASES = {
    "contact_energy": "contact",
    "potential_quality": "potential",
    "guided_potential": "contact_potential",
    "sa_cp": "contact_potential",
    "sa_ours": "reachability",
}

_loaded = False


def _discover() -> None:
    global _loaded
    if _loaded:
        return
    for info in pkgutil.iter_modules(__path__):
        if info.name != "base":
            importlib.import_module(f"{__name__}.{info.name}")
    for ep in metadata.entry_points(group=ENTRY_POINT_GROUP):
        importlib.import_module(ep.value.split(":")[0])
    _loaded = True


def canonical_name(name: str) -> str:
    """The registered name of ``name`` (case, '-' or '_', and :data:`ALIASES` resolved)."""
    n = str(name).strip().lower().replace("-", "_")
    return ALIASES.get(n, n)


def available_energies() -> list[str]:
    """Registered energy names (canonical)."""
    _discover()
    return sorted(ENERGY_REGISTRY)


def get_energy(name: str, **options) -> Energy:
    """Instantiate a registered energy by name or alias; raises InputError if unknown."""
    _discover()
    cls = ENERGY_REGISTRY.get(canonical_name(name))
    if cls is None:
        raise InputError(f"unknown energy '{name}' (available: {', '.join(available_energies())};"
                         f" aliases: {', '.join(sorted(ALIASES))})")
    try:
        return cls(**options)
    except TypeError as exc:
        raise InputError(f"energy '{name}': {exc}") from None
