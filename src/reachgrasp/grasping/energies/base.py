"""The energy interface: a state in, an energy (lower is better) out, plus diagnostics.

An energy reads a :class:`~reachgrasp.grasping.search_state.SearchState` and returns a float;
sub-terms it computes go into ``state.terms`` through :meth:`SearchState.term` so a combined
energy reuses them instead of recomputing (``"contact"`` = contact energy C, ``"potential"`` =
potential quality energy P, both in GraspIt units). ``bind`` is called once per planning run
with the :class:`~reachgrasp.grasping.search_state.PlanningContext` before any evaluation; an
energy takes from it what it needs (the object pose, and from ``context.scene`` what the
workspace layer provides, such as the reachability field).

Compiled energies: an energy may also return an :class:`EnergyKernel` from :meth:`Energy.kernel`
(a numba function of the fixed signature :data:`ENERGY_SIGNATURE` plus its data). The annealer
then runs the whole chain compiled, calling the kernel through a function pointer; energies
without a kernel run in the Python loop, with identical annealing rules. A kernel must return
what :meth:`Energy.evaluate` returns for the same state (the tests check the built-in ones).
"""

from __future__ import annotations

import threading
from abc import ABC, abstractmethod
from dataclasses import dataclass, field
from typing import ClassVar, NamedTuple

import numba as nb
import numpy as np
from numba import types

__all__ = ["Energy", "EnergyKernel", "EnergyData", "ENERGY_SIGNATURE", "energy_kernel",
           "LazyKernel", "register_energy", "ENERGY_REGISTRY"]

_f8v = types.float64[::1]
_f8m = types.float64[:, ::1]
#: ``energy(fp, tab, ip, T_object_hand, dofs, distance, cos, points, normals, mu, terms)``:
#: ``fp`` (float64), ``tab`` (float32) and ``ip`` (int64) are the energy's own data;
#: ``T_object_hand`` the hand root pose in the object frame (4x4, m); ``dofs`` the DOF values;
#: ``distance`` (m), ``cos``, ``points`` (m) and ``normals`` the virtual contacts in the object
#: frame and ``mu`` their friction. ``terms`` arrives filled with NaN; the kernel writes the
#: terms it computes in the slots named by :attr:`EnergyKernel.terms`. Returns the energy.
ENERGY_SIGNATURE = types.float64(_f8v, types.float32[::1], types.int64[::1], _f8m, _f8v, _f8v,
                                 _f8v, _f8m, _f8m, _f8v, _f8v)
ENERGY_FUNCTION_TYPE = types.FunctionType(ENERGY_SIGNATURE)


class LazyKernel:
    """An energy function compiled (cached) with :data:`ENERGY_SIGNATURE` on first use, so
    importing an energy loads no machine code; calling it or :meth:`compiled` compiles."""

    def __init__(self, fn):
        self.py_func = fn
        self.__doc__ = fn.__doc__
        self._dispatcher = None
        self._lock = threading.Lock()

    def compiled(self):
        """The numba dispatcher (compiled once, thread-safe)."""
        if self._dispatcher is None:
            with self._lock:
                if self._dispatcher is None:
                    self._dispatcher = nb.njit(ENERGY_SIGNATURE, cache=True)(self.py_func)
        return self._dispatcher

    def __call__(self, *args):
        return self.compiled()(*args)


def energy_kernel(fn) -> LazyKernel:
    """Decorator: ``fn`` compiled (cached) with :data:`ENERGY_SIGNATURE` when first used."""
    return LazyKernel(fn)


class EnergyData(NamedTuple):
    """An energy kernel's own data: ``fp`` (float64), ``tab`` (float32) and ``ip`` (int64)."""

    fp: np.ndarray
    tab: np.ndarray
    ip: np.ndarray


@dataclass(frozen=True)
class EnergyKernel:
    """A compiled energy: the function, its data arrays and the names of its term slots
    (slot ``i`` of the kernel's ``terms`` argument holds term ``terms[i]``)."""

    fn: object
    terms: tuple[str, ...]
    fp: np.ndarray = field(default_factory=lambda: np.zeros(0))
    tab: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=np.float32))
    ip: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=np.int64))

    def __post_init__(self):
        if isinstance(self.fn, LazyKernel):
            object.__setattr__(self, "fn", self.fn.compiled())
        object.__setattr__(self, "fp", np.ascontiguousarray(self.fp, dtype=np.float64))
        object.__setattr__(self, "tab", np.ascontiguousarray(self.tab, dtype=np.float32))
        object.__setattr__(self, "ip", np.ascontiguousarray(self.ip, dtype=np.int64))

    @property
    def data(self) -> EnergyData:
        return EnergyData(self.fp, self.tab, self.ip)


ENERGY_REGISTRY: dict[str, type[Energy]] = {}


class Energy(ABC):
    """Base class of all energies. Subclasses implement :meth:`evaluate`."""

    name: ClassVar[str] = ""

    def bind(self, context) -> None:  # noqa: B027 - optional hook
        """Precompute per-run data from the planning context (optional)."""

    def kernel(self) -> EnergyKernel | None:
        """The compiled form of this energy (called after :meth:`bind`), or None."""
        return None

    def admissible(self, terms: dict) -> bool:
        """Whether a state with these terms meets the energy's hard requirement (default:
        always). The planner returns admissible grasps first, then force closure, then by
        energy, and restarts while fewer than ``best_size`` are admissible and in closure."""
        return True

    def rescore(self, terms: dict, T_object_hand: np.ndarray) -> dict:
        """Terms of a grasp whose hand was moved to ``T_object_hand`` (4x4, object frame, m)
        after annealing (the planner's approach retry), for :meth:`admissible`. Default: the
        terms unchanged; energies with pose-dependent hard requirements recompute them."""
        return dict(terms)

    @abstractmethod
    def evaluate(self, state) -> float:
        """Energy of ``state`` (lower is better); may record terms in ``state.terms``."""


def register_energy(name: str):
    """Class decorator registering an :class:`Energy` under its canonical ``name`` (other
    spellings live in the one alias table, :data:`reachgrasp.grasping.energies.ALIASES`)."""

    def deco(cls):
        if not (isinstance(cls, type) and issubclass(cls, Energy)):
            raise TypeError("register_energy expects an Energy subclass")
        cls.name = name
        ENERGY_REGISTRY[name] = cls
        return cls

    return deco
