"""Shared fixtures for the reachability tests (small grids only)."""

from __future__ import annotations

import numpy as np
import pytest

from reachgrasp.reachability.grid import GridSpec, preset


def shell_map(spec: GridSpec, center=(0.5, 0.0, 0.4), r_in=0.15, r_out=0.45) -> np.ndarray:
    """A reachable shell whose outer radius depends on the approach direction."""
    ax = spec.axes()
    X, Y, Z = np.meshgrid(*ax[:3], indexing="ij")
    d = np.stack([X - center[0], Y - center[1], Z - center[2]], axis=-1)
    rho = np.linalg.norm(d, axis=-1)
    u = d / np.maximum(rho, 1e-9)[..., None]
    R, P, W = np.meshgrid(*ax[3:], indexing="ij")
    a = np.stack([np.cos(P) * np.cos(W), np.cos(P) * np.sin(W), -np.sin(P)], axis=-1)
    dot = np.einsum("xyzk,rpwk->xyzrpw", u, a)
    rr = rho[..., None, None, None]
    return (rr > r_in) & (rr < r_out + 0.2 * dot + 0.02 * np.cos(R))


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
