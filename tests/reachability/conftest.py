"""Shared fixtures for the reachability tests (small grids only)."""

from __future__ import annotations

import numpy as np
import pytest
from map_helpers import shell_map

from reachgrasp.reachability.grid import GridSpec, preset


@pytest.fixture(scope="session")
def spec() -> GridSpec:
    return preset("test-coarse")


@pytest.fixture(scope="session")
def tiny_spec() -> GridSpec:
    """4 x 3 x 3 x 2 x 4 x 4 = 1,152 cells."""
    return GridSpec(0.0, 0.4, 0.1, 0.0, 0.3, 0.1, 0.0, 0.3, 0.1,
                    -np.pi, np.pi, np.pi, -np.pi, np.pi, np.pi / 2, -np.pi, np.pi, np.pi / 2)


@pytest.fixture(scope="session")
def shell(spec) -> np.ndarray:
    m = shell_map(spec)
    assert 0.05 < m.mean() < 0.8
    return m
