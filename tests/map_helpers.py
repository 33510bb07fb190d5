"""Synthetic reachability masks shared by the map and CLI tests."""

from __future__ import annotations

import numpy as np

from reachgrasp.reachability.grid import GridSpec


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
