"""Generated MuJoCo models against our own kinematics and mass rules."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from physics_helpers import CYLINDER

from reachgrasp.grasping.hands import load_hand
from reachgrasp.grasping.objects import load_object
from reachgrasp.physics.execute import ArmExecution
from reachgrasp.physics.lift import HandLiftTest
from reachgrasp.physics.mjcf import object_mass_properties
from reachgrasp.transforms import pose_from_xyz_rpy


@pytest.fixture(scope="module", params=["barrett", "fetch_gripper"])
def hand_test(request):
    return HandLiftTest(request.param, CYLINDER)


@settings(max_examples=15, deadline=None)
@given(st.data())
def test_hand_links_follow_the_hand_file_kinematics(hand_test, data):
    hand = hand_test.hand
    u = data.draw(st.lists(st.floats(0, 1), min_size=hand.n_dofs, max_size=hand.n_dofs))
    xyz = data.draw(st.lists(st.floats(-0.5, 0.5), min_size=3, max_size=3))
    rpy = data.draw(st.lists(st.floats(-3, 3), min_size=3, max_size=3))
    lo, hi = hand.dof_limits[:, 0], hand.dof_limits[:, 1]
    dofs = lo + np.array(u) * (hi - lo)
    T = pose_from_xyz_rpy(xyz, rpy)
    rig = hand_test.rig
    hand_test._place(T, dofs)
    mujoco.mj_kinematics(rig.model, rig.data)
    expect = hand.link_poses(T, hand.joint_values(dofs))
    for i, lk in enumerate(hand.links):
        b = mujoco.mj_name2id(rig.model, mujoco.mjtObj.mjOBJ_BODY, f"hand_{lk.name}")
        assert np.allclose(rig.data.xpos[b], expect[i, :3, 3], atol=1e-9)
        assert np.allclose(rig.data.xmat[b].reshape(3, 3), expect[i, :3, :3], atol=1e-9)


def test_servo_targets_follow_the_dof_coupling():
    hand = load_hand("barrett")
    rig = HandLiftTest(hand, CYLINDER).rig
    dofs = np.array([0.3, 1.0, 1.5, 2.513])
    rig.hand_ctrl(dofs)
    q = hand.joint_values(dofs)
    names = [mujoco.mj_id2name(rig.model, mujoco.mjtObj.mjOBJ_ACTUATOR, i)
             for i in range(rig.model.nu)]
    for a, j in zip(rig.hand_act, rig.handles.actuator_joint, strict=True):
        assert names[a] == f"servo_{hand.joints[j].name}"
        assert rig.data.ctrl[a] == pytest.approx(q[j])


def test_rigid_coupling_holds_the_distal_joints_to_their_dof():
    from reachgrasp.physics.params import load_params

    hand = load_hand("barrett")
    test = HandLiftTest(hand, CYLINDER, params=load_params(hand={"coupling": "rigid"}))
    rig = test.rig
    assert rig.model.nu == hand.n_dofs  # one servo per DOF
    T = np.eye(4)
    T[2, 3] = 0.6  # well above the object: closes on nothing
    test._place(T, np.zeros(4))
    rig.hand_ctrl(np.array([0.0, 1.2, 1.2, 1.2]))  # half closed: clear of the joint limits
    rig.run(0.5)
    q = rig.data.qpos[rig.hand_qadr]
    j = {n: i for i, n in enumerate(rig.handles.joints)}
    for f in ("f1", "f2", "f3"):
        prox, dist = q[j[f"hand_{f}_prox"]], q[j[f"hand_{f}_dist"]]
        assert prox == pytest.approx(1.2 + 0.0872665, abs=0.02)  # it closed
        assert dist == pytest.approx((prox - 0.0872665) / 3 + 0.6981317, abs=1e-3)


@pytest.mark.parametrize("robot", ["fetch", "staubli_barrett"])
def test_arm_model_matches_robot_kinematics(robot):
    from reachgrasp.robots.kinematics import forward_kinematics
    from reachgrasp.robots.registry import load_robot
    from reachgrasp.transforms import invert
    from reachgrasp.workspace.prepare import hand_to_link
    r = load_robot(robot)
    hand, link = r.spec.hand.hand, r.spec.hand.link
    T_obj = pose_from_xyz_rpy([0.6, 0.0, 0.8], [0, 0, 0])
    ex = ArmExecution(r, hand, CYLINDER, T_obj, link)
    H_inv = invert(hand_to_link(r, link))
    rng = np.random.default_rng(1)
    for q in r.model.random_configurations(5, rng):
        T = forward_kinematics(r.model, q) @ H_inv
        assert np.allclose(ex.hand_pose_at(q), T, atol=1e-9)


def test_straight_lines_of_the_hand_root():
    from reachgrasp.robots.registry import load_robot

    r = load_robot("fetch")
    ex = ArmExecution(r, "fetch_gripper", CYLINDER, pose_from_xyz_rpy([0.7, 0, 0.75], [0] * 3),
                      "gripper_link")
    q0 = np.array([0.2, -0.6, 0.4, -1.2, 1.4, 1.0, 0.9, 0.0])
    Q, err = ex.cartesian_path(q0, [0.0, 0.05, 0.1], 5)
    T0 = ex.hand_pose_at(q0)
    assert err < 1e-6 and len(Q) == 6
    for k, q in enumerate(Q):
        T = ex.hand_pose_at(q)
        assert np.allclose(T[:3, 3], T0[:3, 3] + np.array([0, 0.05, 0.1]) * k / 5, atol=1e-6)
        assert np.allclose(T[:3, :3], T0[:3, :3], atol=1e-6)
    path = ex.straight_approach(q0, 0.1, 4)
    Ts = np.array([ex.hand_pose_at(q) for q in path])
    assert np.allclose(path[-1], q0)
    steps = np.diff(Ts[:, :3, 3], axis=0)  # along the approach (gripper +x) toward q0
    assert np.allclose(steps, 0.025 * T0[:3, 0], atol=1e-6)


def test_object_mass_follows_the_density_rule(params):
    from reachgrasp.physics.decomposition import convex_parts
    from reachgrasp.physics.params import load_params

    obj = load_object(CYLINDER)
    parts = convex_parts(obj.mesh, params.decomposition)
    mass, com, inertia = object_mass_properties(obj, parts, params)
    vol = obj.mesh.volume  # 64-sided prism of r 37.5 mm, h 250 mm
    assert vol == pytest.approx(np.pi * 0.0375**2 * 0.25, rel=0.01)
    assert mass == pytest.approx(params.object.density * vol)
    assert np.allclose(com, [0, 0, 0.125], atol=1e-6)
    ixx = mass * (3 * 0.0375**2 + 0.25**2) / 12
    izz = mass * 0.0375**2 / 2
    assert np.allclose(np.diag(inertia), [ixx, ixx, izz], rtol=0.02)
    fixed = load_params(object={"mass_kg": 0.3})
    m2, _, i2 = object_mass_properties(obj, parts, fixed)
    assert m2 == 0.3 and np.allclose(i2, inertia * 0.3 / mass)


def test_a_hand_link_mass_override_sets_the_link_mass():
    rig = HandLiftTest("barrett", CYLINDER).rig
    b = mujoco.mj_name2id(rig.model, mujoco.mjtObj.mjOBJ_BODY, "hand_f1_distal")
    assert rig.model.body_mass[b] == pytest.approx(0.041)
