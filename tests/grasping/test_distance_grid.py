"""The object's distance grid: the block minima that bound its interpolated distance."""

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from reachgrasp.grasping.distance_grid import (
    BLOCK,
    DistanceGrid,
    grid_distance,
    grid_lower_bound,
)
from reachgrasp.grasping.objects import load_object


@settings(max_examples=40, deadline=None)
@given(st.tuples(st.integers(2, 12), st.integers(2, 12), st.integers(2, 12)),
       st.integers(0, 2**32 - 1))
def test_block_minimum_bounds_the_distance_everywhere(shape, seed):
    """On random lattices (any size, blocks cut short at the far end), the block bound is
    at most the interpolated distance at random points inside, on and outside the lattice,
    and equals the smallest node of the block (a bound that is also tight)."""
    rng = np.random.default_rng(seed)
    pitch = float(rng.uniform(0.002, 0.01))
    g = DistanceGrid(rng.normal(0, 0.1, 3), pitch, rng.normal(0, 0.02, shape),
                     np.zeros(shape + (3,)))
    bmin = g.block_min
    assert bmin.shape == tuple(-(-(n - 1) // BLOCK) for n in shape)
    span = (np.array(shape) - 1) * pitch
    P = g.lo + rng.uniform(-0.3, 1.3, (300, 3)) * span
    P[:40] = g.lo + rng.integers(0, np.array(shape), (40, 3)) * pitch  # nodes
    s = tuple(np.int64(n) for n in shape)
    for p in P:
        lb = grid_lower_bound(p[0], p[1], p[2], g.lo, g.pitch, s, bmin)
        assert lb <= grid_distance(p[0], p[1], p[2], g.lo, g.pitch, g.values)
    I = tuple(int(rng.integers(0, n)) for n in bmin.shape)
    block = g.values[tuple(slice(BLOCK * i, BLOCK * i + BLOCK + 1) for i in I)]
    assert bmin[I] == block.min()


def test_block_bound_is_useful_away_from_the_surface():
    """Away from an object the bound is close to the distance (it rules samples out)."""
    g = load_object("cylinder:0.03:0.1").distance_grid
    p = np.array([0.0, 0.0, 0.05]) + np.array([0.05, 0.0, 0.0])  # 2 cm outside the side
    s = tuple(np.int64(n) for n in g.values.shape)
    lb = grid_lower_bound(p[0], p[1], p[2], g.lo, g.pitch, s, g.block_min)
    d = grid_distance(p[0], p[1], p[2], g.lo, g.pitch, g.values)
    assert 0.0 < lb <= d < lb + 2 * BLOCK * g.pitch
