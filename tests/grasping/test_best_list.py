"""GraspIt's best list: the Python list and the compiled arrays follow one rule."""

import numpy as np

from reachgrasp.grasping.best_list import BestArrays, BestList, best_offer
from reachgrasp.grasping.search_state import SearchState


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


def test_compiled_best_list_matches_the_python_rule():
    rng = np.random.default_rng(5)
    py = BestList(size=6, max_radius=0.1)
    best = BestArrays(np.empty(6), np.empty((6, 1)), np.empty((6, 4, 4)), np.empty((6, 1)))
    near = np.empty(6, dtype=np.bool_)
    n = 0
    for _ in range(300):
        s = fake_state(rng.uniform(-0.05, 0.05, 3), yaw=rng.uniform(-3, 3))
        e = float(rng.integers(0, 40))  # ties are frequent: order must be stable
        entered = py.consider(e, s)
        n, ok = best_offer(best, n, py.rule, near, e, np.zeros(1), s.pose_object, np.zeros(1))
        assert ok == entered
        assert list(best.energy[:n]) == [x.energy for x in py.entries]
        for i, x in enumerate(py.entries):
            np.testing.assert_array_equal(best.pose[i], x.state.pose_object)
