"""GraspIt's annealing schedule."""

import numpy as np
import pytest

from reachgrasp.grasping.schedule import ANNEAL_DEFAULT, SCHEDULES


def test_default_schedule_matches_graspit_window():
    s = ANNEAL_DEFAULT
    assert s.acceptance_temperature(30000) / s.err_adj == pytest.approx(9.4, abs=0.15)
    assert s.acceptance_temperature(70000) / s.err_adj == pytest.approx(0.55, abs=0.03)
    assert s.neighbour_temperature(30000) < s.neighbour_temperature(29000)


def test_temperature_arrays_equal_the_scalar_formulas():
    for s in SCHEDULES.values():
        t = s.temperatures(50)
        assert len(t.neighbour) == len(t.acceptance) == 51 and t.err_adj == s.err_adj
        for i in (0, 7, 50):
            assert t.neighbour[i] == pytest.approx(s.neighbour_temperature(s.k0 + i), rel=1e-12)
            assert t.acceptance[i] == pytest.approx(s.acceptance_temperature(s.k0 + i),
                                                    rel=1e-12)
        assert np.all(np.diff(t.neighbour) <= 0) and np.all(np.diff(t.acceptance) <= 0)
