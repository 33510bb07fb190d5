"""Batched FK and Jacobians against pinocchio (an independent implementation)."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from reachgrasp.errors import InputError
from reachgrasp.robots.kinematics import forward_kinematics, jacobian, link_poses

pin = pytest.importorskip("pinocchio")


def _pin_q(pm, model, q):
    qp = pin.neutral(pm)
    for name, v in zip(model.joint_names, q, strict=True):
        jid = pm.getJointId(name)
        i = pm.idx_qs[jid]
        if pm.nqs[jid] == 2:  # continuous joints are (cos, sin) in pinocchio
            qp[i], qp[i + 1] = np.cos(v), np.sin(v)
        else:
            qp[i] = v
    return qp


def _models(fetch, staubli, panda):
    return [fetch.model, staubli.model, panda[0]]


@pytest.mark.parametrize("which", [0, 1, 2])
def test_fk_and_jacobian_match_pinocchio(which, fetch, staubli, panda):
    model = _models(fetch, staubli, panda)[which]
    pm = pin.buildModelFromXML(model.urdf_text)
    data = pm.createData()
    fid = pm.getFrameId(model.tip)
    Q = model.random_configurations(300, np.random.default_rng(which))
    T = forward_kinematics(model, Q)
    J = jacobian(model, Q)
    cols = [pm.idx_vs[pm.getJointId(n)] for n in model.joint_names]
    for i in range(len(Q)):
        qp = _pin_q(pm, model, Q[i])
        pin.forwardKinematics(pm, data, qp)
        pin.updateFramePlacements(pm, data)
        np.testing.assert_allclose(T[i], data.oMf[fid].homogeneous, atol=1e-9)
        Jp = pin.computeFrameJacobian(pm, data, qp, fid, pin.LOCAL_WORLD_ALIGNED)
        # pinocchio's rows are [v; w] like ours; keep the chain's joint columns.
        np.testing.assert_allclose(J[i], Jp[:, cols], atol=1e-9)


def test_jacobian_matches_finite_differences(fetch):
    model = fetch.model
    q = model.random_configurations(1, np.random.default_rng(3))[0]
    J = jacobian(model, q)
    h = 1e-6
    T0 = forward_kinematics(model, q)
    for k in range(model.dof):
        dq = np.zeros(model.dof)
        dq[k] = h
        T1 = forward_kinematics(model, q + dq)
        v = (T1[:3, 3] - T0[:3, 3]) / h
        W = (T1[:3, :3] @ T0[:3, :3].T - np.eye(3)) / h
        w = np.array([W[2, 1], W[0, 2], W[1, 0]])
        np.testing.assert_allclose(J[:, k], np.r_[v, w], atol=1e-5)


def test_known_fetch_pose_at_zero(fetch):
    """Published fact: at q = 0 with the torso down, gripper_link is at (1.1281, 0, 0.786)."""
    T = forward_kinematics(fetch.model, np.zeros(fetch.model.dof), link="gripper_link")
    np.testing.assert_allclose(T[:3, 3], [1.1281, 0.0, 0.786], atol=1e-3)


def test_staubli_flange_at_zero(staubli):
    T = forward_kinematics(staubli.model, np.zeros(6))
    np.testing.assert_allclose(T[:3, 3], [0.0, 0.02, 1.295], atol=1e-9)


@settings(max_examples=25, deadline=None)
@given(st.integers(0, 2**31 - 1), st.integers(1, 40))
def test_batch_equals_single(fetch, seed, n):
    model = fetch.model
    Q = model.random_configurations(n, np.random.default_rng(seed))
    T = forward_kinematics(model, Q)
    k = seed % n
    np.testing.assert_allclose(T[k], forward_kinematics(model, Q[k]), atol=1e-12)
    L = link_poses(model, Q, [model.tip])
    np.testing.assert_allclose(L[:, 0], T, atol=1e-12)


def test_bad_joint_arrays_raise(fetch):
    with pytest.raises(InputError, match="shape"):
        forward_kinematics(fetch.model, np.zeros(3))
    with pytest.raises(InputError, match="NaN"):
        forward_kinematics(fetch.model, np.full(fetch.model.dof, np.nan))
