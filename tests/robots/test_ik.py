"""Collision-aware IK: every returned solution is real; unreachable poses fail fast."""

from __future__ import annotations

import time

import numba
import numpy as np
import pytest

from reachgrasp.errors import InputError
from reachgrasp.robots.ik import IKSettings, IKSolver
from reachgrasp.robots.kinematics import forward_kinematics
from reachgrasp.transforms import pose_from_xyz_rpy, rotation_angle


def _known_targets(model, col, n, seed):
    Q = model.random_configurations(4 * n, np.random.default_rng(seed))
    Q = Q[~col.in_collision(Q)][:n]
    return forward_kinematics(model, Q)


def _check_solutions(model, col, T, res, settings):
    ok = res.success
    assert np.all(np.isnan(res.q[~ok]))
    q = res.q[ok]
    F = forward_kinematics(model, q)
    assert np.all(np.linalg.norm(F[:, :3, 3] - T[ok, :3, 3], axis=1)
                  <= settings.position_tolerance)
    assert np.all(rotation_angle(F[:, :3, :3], T[ok, :3, :3]) <= settings.rotation_tolerance)
    assert np.all(model.within_limits(q))
    assert not np.any(col.in_collision(q))


@pytest.mark.parametrize("robot", ["fetch", "staubli"])
def test_known_reachable_poses_are_solved_and_valid(robot, fetch, staubli):
    r = fetch if robot == "fetch" else staubli
    solver = IKSolver(r.model, r.collision)
    T = _known_targets(r.model, r.collision, 1500, 5)
    res = solver.solve(T)
    _check_solutions(r.model, r.collision, T, res, solver.settings)
    assert res.success.mean() >= 0.99


def test_random_grid_poses_answers_are_valid(fetch):
    rng = np.random.default_rng(2)
    T = pose_from_xyz_rpy(rng.uniform([0, -1.1, 0], [1.2, 1.1, 2.0], (2000, 3)),
                          rng.uniform(-np.pi, np.pi, (2000, 3)))
    solver = IKSolver(fetch.model, fetch.collision)
    res = solver.solve(T)
    _check_solutions(fetch.model, fetch.collision, T, res, solver.settings)
    assert 0.05 < res.success.mean() < 0.6


def test_tolerances_are_configurable(fetch):
    s = IKSettings(position_tolerance=1e-5, rotation_tolerance=1e-5)
    solver = IKSolver(fetch.model, fetch.collision, s)
    T = _known_targets(fetch.model, fetch.collision, 200, 9)
    res = solver.solve(T)
    _check_solutions(fetch.model, fetch.collision, T, res, s)
    assert res.position_error[res.success].max() <= 1e-5


def test_far_pose_is_unreachable_quickly(fetch):
    solver = IKSolver(fetch.model, fetch.collision)
    T = pose_from_xyz_rpy(np.array([[5.0, 0.0, 1.0]] * 100), np.zeros((100, 3)))
    solver.solve(T[:1])
    t = time.perf_counter()
    res = solver.solve(T)
    dt = time.perf_counter() - t
    assert not res.success.any()
    assert dt < 0.05  # 100 far targets well under a millisecond each


def test_tip_inside_own_base_is_rejected_before_solving(fetch):
    """Gripper inside the Fetch's base link: in the positional workspace, kinematically
    solvable, and rejected by the tip-vs-base precheck with no IK start spent."""
    T = pose_from_xyz_rpy(np.array([[0.15, 0.0, 0.3], [0.2, 0.05, 0.25]]), np.zeros((2, 3)))
    solver = IKSolver(fetch.model, fetch.collision)
    assert solver.maybe_reachable(T).all()
    free = IKSolver(fetch.model, None, IKSettings(check_collision=False)).solve(T)
    assert free.success.all()
    res = solver.solve(T)
    assert not res.success.any()
    assert (res.attempts == 0).all()


def test_prechecks_never_reject_a_collision_free_pose(fetch, staubli):
    """Poses of collision-free configurations pass the tip-static precheck (exactly: its
    pairs are a subset of the full check) and, up to sampling, the workspace filter."""
    for r in (fetch, staubli):
        solver = IKSolver(r.model, r.collision)
        T = _known_targets(r.model, r.collision, 2000, 11)
        res = solver.solve(T)
        assert solver.maybe_reachable(T).all()
        assert (res.attempts >= 1).all()


def _tip_checks(model, col):
    from reachgrasp.robots.ik_kernels import TipChecks
    from reachgrasp.transforms import invert

    ts_s, ts_e, rs_s, rs_e, e_inv = col.tip_static_pairs()
    return TipChecks(np.ascontiguousarray(invert(model.tip_offset)), e_inv, ts_s, ts_e, rs_s,
                     rs_e)


def test_tip_precheck_is_never_stronger_than_the_full_check(panda, fetch):
    """Whenever the tip-static precheck rejects a tip pose, the configuration reaching it
    collides: on the Panda's meshes too, whose link pairs need a hit in both directions
    (random configurations include one-way hits of the hand on the base link). And the
    precheck's culled kernel finds every clear hit of a brute force over its pairs."""
    from reachgrasp.geometry.kernels import local_sdf
    from reachgrasp.geometry.shapes import Box
    from reachgrasp.robots.ik_kernels import _tip_static_collides

    block = Box(size=np.array([0.3, 0.3, 0.3]), name="block",
                pose=pose_from_xyz_rpy(np.array([0.45, 0.0, 0.15]), np.zeros(3)))
    for model, col in ((panda[0], panda[1].with_fixtures([block])),
                       (fetch.model, fetch.collision)):
        tip, arrays = _tip_checks(model, col), col.arrays()
        Q = model.random_configurations(30000, np.random.default_rng(0))
        hits = col.in_collision(Q)
        Ft = forward_kinematics(model, Q) @ tip.tip_inv  # last chain frame
        rejected = np.array([_tip_static_collides(np.ascontiguousarray(F), arrays, tip)
                             for F in Ft])
        assert rejected.any()  # the test reaches the precheck
        assert not np.any(rejected & ~hits)
        for n in range(300):
            brute = False
            for ps, pe, on_last in ((tip.fwd_s, tip.fwd_e, True), (tip.rev_s, tip.rev_e, False)):
                for i, e in zip(ps, pe, strict=True):
                    c = np.append(col.s_centre[i], 1.0)
                    p = (Ft[n] @ c) if on_last else (np.linalg.inv(Ft[n]) @ c)
                    loc = tip.e_inv[e] @ p
                    brute |= local_sdf(int(col.e.kind[e]), col.e.params[e], loc[0], loc[1],
                                       loc[2]) < col.s_radius[i] - 1e-9
            assert rejected[n] or not brute


def test_collision_is_enforced(staubli):
    """A pose inside the table is kinematically reachable but never returned."""
    T = pose_from_xyz_rpy(np.array([[0.5, 0.0, -0.02]]), np.array([[0.0, np.pi, 0.0]]))
    free = IKSolver(staubli.model, None, IKSettings(check_collision=False)).solve(T)
    assert free.success[0]
    res = IKSolver(staubli.model, staubli.collision).solve(T)
    assert not res.success[0]


def test_deterministic_for_seed_and_thread_count(fetch):
    solver = IKSolver(fetch.model, fetch.collision)
    rng = np.random.default_rng(4)
    T = pose_from_xyz_rpy(rng.uniform([0.2, -0.8, 0.3], [1.0, 0.8, 1.5], (300, 3)),
                          rng.uniform(-np.pi, np.pi, (300, 3)))
    a = solver.solve(T, seed=3)
    n = numba.get_num_threads()
    numba.set_num_threads(1)
    try:
        b = solver.solve(T, seed=3)
    finally:
        numba.set_num_threads(n)
    np.testing.assert_array_equal(a.success, b.success)
    np.testing.assert_array_equal(a.q, b.q)


def test_seeds_are_used(fetch):
    model = fetch.model
    q = np.array([[0.1, 0.3, 0.4, -0.5, 1.0, 0.2, 0.7, -0.3]])
    T = forward_kinematics(model, q)
    res = IKSolver(model, fetch.collision).solve(T, seeds=q)
    assert res.success[0] and res.attempts[0] == 1
    np.testing.assert_allclose(res.q[0], q[0], atol=1e-9)


def test_panda_from_pybullet_data_solves(panda):
    model, col = panda
    solver = IKSolver(model, col)
    T = _known_targets(model, col, 500, 1)
    res = solver.solve(T)
    _check_solutions(model, col, T, res, solver.settings)
    assert res.success.mean() >= 0.98


def test_bad_targets_raise(fetch):
    solver = IKSolver(fetch.model, fetch.collision)
    with pytest.raises(InputError, match="NaN"):
        solver.solve(np.full((4, 4), np.nan))
    with pytest.raises(InputError, match="shape"):
        solver.solve(np.eye(3))
    bad = np.eye(4)
    bad[0, 0] = 2.0
    with pytest.raises(InputError, match="orthonormal"):
        solver.solve(bad)
