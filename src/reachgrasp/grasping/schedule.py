"""GraspIt's annealing schedule (Ingber's very fast re-annealing) and its presets.

Temperature ``T(k) = T0 exp(-c k^(1/d))``; the neighbour temperature uses (YC, YDIMS) times
NBR_ADJ, the acceptance temperature (HC, HDIMS). ``k`` starts at K0 and advances only on
successful steps.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import NamedTuple

import numpy as np

__all__ = ["AnnealingSchedule", "Temperatures", "ANNEAL_DEFAULT", "ANNEAL_STRICT",
           "ANNEAL_ONLINE", "SCHEDULES"]


class Temperatures(NamedTuple):
    """Per step ``k = K0 + i``: ``neighbour (steps + 1,)`` and ``acceptance (steps + 1,)``
    temperatures, and GraspIt's ``err_adj`` scale of energy differences."""

    neighbour: np.ndarray
    acceptance: np.ndarray
    err_adj: float


@dataclass(frozen=True)
class AnnealingSchedule:
    """GraspIt annealing parameters (YC, HC, YDIMS, HDIMS, NBR_ADJ, ERR_ADJ, T0, K0)."""

    yc: float = 7.0
    hc: float = 7.0
    ydims: float = 8.0
    hdims: float = 8.0
    nbr_adj: float = 1.0
    err_adj: float = 1e-6
    t0: float = 1e6
    k0: int = 30000

    def neighbour_temperature(self, k: float) -> float:
        return self.t0 * np.exp(-self.yc * k ** (1.0 / self.ydims)) * self.nbr_adj

    def acceptance_temperature(self, k: float) -> float:
        return self.t0 * np.exp(-self.hc * k ** (1.0 / self.hdims))

    def temperatures(self, steps: int) -> Temperatures:
        """Both temperatures for steps ``0..steps`` (vectorised)."""
        ks = self.k0 + np.arange(steps + 1, dtype=float)
        t_nbrs = self.t0 * np.exp(-self.yc * ks ** (1.0 / self.ydims)) * self.nbr_adj
        t_accs = self.t0 * np.exp(-self.hc * ks ** (1.0 / self.hdims))
        return Temperatures(t_nbrs, t_accs, float(self.err_adj))


ANNEAL_DEFAULT = AnnealingSchedule()
ANNEAL_STRICT = AnnealingSchedule(0.72, 0.22, 2, 2, 1.0, 1.0, 10.0, 0)
ANNEAL_ONLINE = AnnealingSchedule(0.24, 0.54, 2, 3, 1.0, 1e-2, 10.0, 100)
SCHEDULES = {"default": ANNEAL_DEFAULT, "strict": ANNEAL_STRICT, "online": ANNEAL_ONLINE}
