"""Simulated annealing: schedules, Ingber neighbours, best list, reproducibility."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from reachgrasp.grasping.annealing import (
    ANNEAL_DEFAULT,
    BestList,
    _best_offer,
    _neighbour,
    ingber_sample,
    run_chain,
    seed_numba,
)
from reachgrasp.grasping.energies import Energy, get_energy
from reachgrasp.grasping.planner import GraspPlanner, PlannerConfig
from reachgrasp.grasping.search_state import SearchState, pose_from_variables, variables_from_pose
from reachgrasp.robots.geometry import Box


def test_default_schedule_matches_graspit_window():
    s = ANNEAL_DEFAULT
    assert s.acceptance_temperature(30000) / s.err_adj == pytest.approx(9.4, abs=0.15)
    assert s.acceptance_temperature(70000) / s.err_adj == pytest.approx(0.55, abs=0.03)
    assert s.neighbour_temperature(30000) < s.neighbour_temperature(29000)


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
        _neighbour(cur, lo, hi, jump, circ, T, out)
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


def fake_state(t, yaw=0.0):
    T = np.eye(4)
    T[:3, 3] = t
    c, s = np.cos(yaw), np.sin(yaw)
    T[:2, :2] = [[c, -s], [s, c]]
    return SearchState(np.zeros(6), T, np.zeros(1), np.zeros(1), None, None)


def test_best_list_keeps_lower_energy_duplicate_and_size():
    b = BestList(size=3, max_radius=0.1)
    assert b.consider(5.0, fake_state([0, 0, 0]))
    assert not b.consider(6.0, fake_state([0.01, 0, 0]))  # duplicate (d_t = 0.1), worse
    assert b.consider(4.0, fake_state([0.01, 0, 0]))  # duplicate, better: replaces
    assert len(b.entries) == 1 and b.entries[0].energy == 4.0
    assert b.consider(3.0, fake_state([0, 0, 0], yaw=np.pi))  # rotated: d_r = 0.5, distinct
    assert b.consider(7.0, fake_state([0.1, 0, 0]))
    assert not b.consider(8.0, fake_state([0.3, 0, 0]))  # full and worse than the worst
    assert b.consider(1.0, fake_state([0.5, 0, 0]))
    assert [e.energy for e in b.entries] == [1.0, 3.0, 4.0]
    assert not BestList(3).consider(2e5, fake_state([0, 0, 0]))  # E >= 1e5 never enters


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
    assert a.extras["compiled"] and not b.extras["compiled"]
    np.testing.assert_allclose(a.energy_trace, b.energy_trace, rtol=1e-12)
    assert (a.attempts, a.failed_steps, a.evaluations) == (b.attempts, b.failed_steps,
                                                           b.evaluations)
    assert [e.energy for e in a.best.entries] == pytest.approx([e.energy for e in
                                                                b.best.entries], rel=1e-12)
    for ea, eb in zip(a.best.entries, b.best.entries, strict=True):
        np.testing.assert_array_equal(ea.state.pose_object, eb.state.pose_object)
        assert ea.state.terms == pytest.approx(eb.state.terms)


def test_compiled_best_list_matches_the_python_rule():
    rng = np.random.default_rng(5)
    py = BestList(size=6, max_radius=0.1)
    bE, bV, bT = np.empty(6), np.empty((6, 1)), np.empty((6, 4, 4))
    bterms, near = np.empty((6, 1)), np.empty(6, dtype=np.bool_)
    n = 0
    for _ in range(300):
        s = fake_state(rng.uniform(-0.05, 0.05, 3), yaw=rng.uniform(-3, 3))
        e = float(rng.integers(0, 40))  # ties are frequent: order must be stable
        entered = py.consider(e, s)
        n, ok = _best_offer(bE, bV, bT, bterms, n, 0.1, 0.2, 1e5, near, e, np.zeros(1),
                            s.pose_object, np.zeros(1))
        assert ok == entered
        assert list(bE[:n]) == [x.energy for x in py.entries]
        for i, x in enumerate(py.entries):
            np.testing.assert_array_equal(bT[i], x.state.pose_object)
