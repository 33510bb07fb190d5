"""Simulated annealing: schedules, Ingber neighbours, best list, reproducibility."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from reachgrasp.geometry.shapes import Box
from reachgrasp.grasping.annealing import (
    SearchBounds,
    _neighbour,
    ingber_sample,
    run_chain,
    seed_numba,
)
from reachgrasp.grasping.energies import Energy, get_energy
from reachgrasp.grasping.planner import GraspPlanner, PlannerConfig
from reachgrasp.grasping.search_state import pose_from_variables, variables_from_pose


@settings(max_examples=30, deadline=None)
@given(T=st.floats(1e-9, 10.0), seed=st.integers(0, 2**31))
def test_ingber_samples_bounded_and_symmetric(T, seed):
    seed_numba(seed)
    y = ingber_sample(T, 400)
    assert np.all(np.abs(y) <= 1.0 + 1e-12)
    assert (y < 0).mean() == pytest.approx(0.5, abs=0.15)


@settings(max_examples=30, deadline=None)
@given(seed=st.integers(0, 2**31), T=st.floats(1e-6, 1.0))
def test_neighbours_stay_in_bounds_and_wrap(seed, T):
    seed_numba(seed)
    lo = np.array([-1.0, 0.0, -np.pi])
    hi = np.array([1.0, 1.0, np.pi])
    jump = np.array([2.0, 0.5, np.pi])
    circ = np.array([False, False, True])
    cur = np.array([0.99, 0.0, 3.1])
    out = np.empty(3)
    for _ in range(20):
        _neighbour(cur, SearchBounds(lo, hi, jump, circ), T, out)
        assert np.all(out >= lo) and np.all(out <= hi)


def test_pose_variables_round_trip():
    rng = np.random.default_rng(3)
    A = np.eye(4)
    A[:3, :3] = np.column_stack([[0, 1, 0], [0, 0, 1], [1, 0, 0]])
    A[:3, 3] = [-0.03, 0, 0]
    com = np.array([0.01, 0.02, 0.1])
    for _ in range(10):
        v = np.array([*rng.uniform(-0.2, 0.2, 3), rng.uniform(0.1, 3.0), rng.uniform(-3, 3),
                      rng.uniform(0.1, 3.0)])
        T = pose_from_variables(v, com, A)
        assert np.allclose(pose_from_variables(variables_from_pose(T, com, A), com, A), T,
                           atol=1e-9)


@pytest.fixture(scope="module")
def planner():
    return GraspPlanner("fetch_gripper", "box:0.06:0.05:0.12",
                        config=PlannerConfig(steps=600, candidates=20))


def test_seed_reproducible_and_different_seeds_differ(planner):
    a = planner.run_chain(600, seed=3)
    b = planner.run_chain(600, seed=3)
    c = planner.run_chain(600, seed=4)
    assert np.array_equal(a.energy_trace, b.energy_trace)
    assert not np.array_equal(a.energy_trace, c.energy_trace)
    assert a.steps == 600 and a.evaluations >= a.steps
    assert np.all(np.diff(a.best_trace[np.isfinite(a.best_trace)]) <= 0)
    energies = [e.energy for e in a.best.entries]
    assert energies == sorted(energies)


def test_failed_steps_do_not_advance(planner):
    # the whole search region is inside an obstacle: every try collides
    wall = Box(pose=np.eye(4), size=np.array([3.0, 3.0, 3.0]))
    p = GraspPlanner(planner.hand, planner.obj, obstacles=[wall])
    res = run_chain(p.context, p.energy, p.space, 50, max_attempts=20)
    assert res.steps == 0 and res.failed_steps == 20 and res.evaluations == 20 * 11


class _PythonOnly(Energy):
    """SA-C&P without its kernel: forces the Python loop."""

    name = "python_only_cp"

    def __init__(self):
        self.inner = get_energy("contact_potential")

    def evaluate(self, state):
        return self.inner.evaluate(state)


def test_compiled_chain_equals_the_python_loop(planner):
    a = run_chain(planner.context, get_energy("contact_potential"), planner.space, 400, seed=7)
    b = run_chain(planner.context, _PythonOnly(), planner.space, 400, seed=7)
    assert a.compiled and not b.compiled
    np.testing.assert_allclose(a.energy_trace, b.energy_trace, rtol=1e-12)
    assert (a.attempts, a.failed_steps, a.evaluations) == (b.attempts, b.failed_steps,
                                                           b.evaluations)
    assert [e.energy for e in a.best.entries] == pytest.approx([e.energy for e in
                                                                b.best.entries], rel=1e-12)
    for ea, eb in zip(a.best.entries, b.best.entries, strict=True):
        np.testing.assert_array_equal(ea.state.pose_object, eb.state.pose_object)
        assert ea.state.terms == pytest.approx(eb.state.terms)
