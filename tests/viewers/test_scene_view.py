"""What the scene view shows: poses, hand meshes, grasp states, camera, field slice."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from reachgrasp.errors import InputError
from reachgrasp.grasping.hands import load_hand
from reachgrasp.robots.kinematics import forward_kinematics, frame_poses
from reachgrasp.transforms import invert, pose_from_xyz_rpy
from reachgrasp.viewers.meshes import HandMesh, transform_points
from reachgrasp.viewers.records import read_execution, read_grasps
from reachgrasp.viewers.scene_view import CAMERA_FOV, build_view
from reachgrasp.workspace.scene import load_scene


@pytest.fixture(scope="module")
def crowded():
    return load_scene("fetch/crowded")


def test_robot_links_follow_the_kinematics(fetch, crowded, make_grasps):
    view = build_view(crowded, read_grasps(make_grasps(n=3)))
    rng = np.random.default_rng(1)
    Q = fetch.model.random_configurations(5, rng)
    np.testing.assert_allclose(view.robot.frame_poses(Q), frame_poses(fetch.model, Q),
                               atol=1e-12)
    # link nodes: each link's mesh sits at its link frame, FK from the kinematics module
    names = [p.name.removeprefix("/robot/") for p in view.robot.links]
    T = view.robot.link_poses(Q[0])
    for name, Tk in zip(names, T, strict=True):
        k, off = fetch.model.frame_of(name)
        np.testing.assert_allclose(Tk, frame_poses(fetch.model, Q[0])[k] @ off, atol=1e-12)
    # the hand links are drawn by the grasp hand, the wrist stays
    assert {"gripper_link", "l_gripper_finger_link"} <= view.robot.hand_links
    assert "gripper_link" not in names and "wrist_roll_link" in names


def test_selected_grasp_hand_sits_on_the_arm(fetch, crowded, make_grasps):
    view = build_view(crowded, read_grasps(make_grasps(n=4)))
    for i in range(view.n_grasps):
        q, own = view.arm_q(i)
        assert own
        T_hand = forward_kinematics(fetch.model, q) @ invert(view.robot.tip_from_hand)
        np.testing.assert_allclose(T_hand, view.grasp_poses[i], atol=1e-9)


def _on_surface(hand, T_root, joints, verts):
    """Largest distance of world vertices from the nearest surface of the posed hand."""
    frames = hand.link_poses(T_root, joints)
    best = np.full(len(verts), np.inf)
    for li, lk in enumerate(hand.links):
        for s in lk.shapes:
            local = transform_points(invert(frames[li]), verts)  # link frame
            best = np.minimum(best, np.abs(s.signed_distance(local)))
    return float(best.max())


@settings(max_examples=15, deadline=None)
@given(st.sampled_from(["barrett", "fetch_gripper"]), st.floats(0.0, 1.0),
       st.lists(st.floats(-3.0, 3.0), min_size=6, max_size=6))
def test_hand_mesh_lies_on_the_hand_shapes(name, t, xyzrpy):
    hand = load_hand(name)
    dofs = hand.dof_limits[:, 0] + t * (hand.dof_limits[:, 1] - hand.dof_limits[:, 0])
    joints = hand.joint_values(dofs)
    T = pose_from_xyz_rpy(np.array(xyzrpy[:3]) * 0.3, np.array(xyzrpy[3:]))
    hm = HandMesh(hand)
    local = hm.grasp_vertices(joints[None])[0]  # hand root frame
    world = transform_points(T, local)
    assert _on_surface(hand, T, joints, world) < 1e-9


def test_grasp_states_and_colours(crowded, make_grasps, make_execution):
    data = make_grasps(n=6, reachable=[1, 1, 1, 1, 0, 1], epsilon=[0.1, 0.1, 0.1, 0.1, 0.1, -1])
    ex = read_execution(make_execution(data, [True, False, None]))
    view = build_view(crowded, read_grasps(data), ex)
    assert [view.status(i) for i in range(6)] == [
        "lifted", "lift_failed", "plan_failed", "good", "unreachable", "no_closure"]
    assert len({view.color(i) for i in range(6)}) == 6
    q, own = view.arm_q(4)  # unreachable: the arm rests
    assert not own and np.allclose(q, view.robot.rest)


def test_arm_path_reordered_and_ends_at_the_grasp(fetch, crowded, make_grasps, make_execution):
    data = make_grasps(n=2)
    view = build_view(crowded, read_grasps(data), read_execution(make_execution(data, [True])))
    path = view.arm_path(0)
    assert path.shape == (5, fetch.model.dof)
    np.testing.assert_allclose(path[-1], data["grasps"][0]["q"], atol=1e-12)
    hp = view.hand_path(0)
    np.testing.assert_allclose(hp[-1], view.grasp_poses[0][:3, 3], atol=1e-9)
    assert view.arm_path(1) is None and view.hand_path(1) is None


def test_approach_line_ends_at_the_approach_point(crowded, make_grasps):
    view = build_view(crowded, read_grasps(make_grasps(n=1)))
    a, b = view.approach_line(0)
    assert np.linalg.norm(b - a) == pytest.approx(0.10)
    hand = load_hand(crowded.hand)
    T = view.grasp_poses[0] @ hand.approach
    np.testing.assert_allclose(b, T[:3, 3])
    np.testing.assert_allclose((b - a) / 0.10, T[:3, 2], atol=1e-12)


def _ndc(eye, look, pts, fov, aspect=4 / 3):
    z = look - eye
    z /= np.linalg.norm(z)
    x = np.cross(z, [0, 0, 1.0])
    x /= np.linalg.norm(x)
    y = np.cross(x, z)
    d = pts - eye
    depth = d @ z
    t = np.tan(fov / 2)
    return np.stack([(d @ x) / (depth * t * aspect), (d @ y) / (depth * t)], 1), depth


@pytest.mark.parametrize("scene_name", ["fetch/crowded", "staubli_barrett/mustard_0"])
def test_camera_frames_object_and_robot(scene_name, make_grasps):
    scene = load_scene(scene_name)
    data = make_grasps(n=3) if scene.robot == "fetch" else None
    grasps = read_grasps(data) if data else None
    view = build_view(scene, grasps)
    eye, look = view.camera()
    robot_pts = view.robot.link_poses(view.arm_q(0 if grasps else None)[0])[:, :3, 3]
    ndc, depth = _ndc(eye, look, np.vstack([robot_pts, view.target]), CAMERA_FOV)
    assert np.all(depth > 0.2)
    assert np.all(np.abs(ndc) < 1.0)  # the whole robot (link origins) is in the picture
    assert np.all(np.abs(ndc[-1]) < 0.5)  # the object well inside it
    assert eye[2] > view.target[2]  # seen from above


def test_bare_grasps_show_hand_and_object_only(tmp_path):
    hand = load_hand("barrett")
    T = pose_from_xyz_rpy(np.array([0, -0.12, 0.1]), np.array([-np.pi / 2, 0, 0]))
    data = {"hand": "barrett", "object": {"name": "cylinder_r0.04_h0.2"}, "grasps": [
        {"pose_object": T.tolist(), "pose_world": T.tolist(),
         "joints": hand.joint_values(hand.dof_default).tolist(), "epsilon": 0.2,
         "energy": -2.0}]}
    view = build_view(None, read_grasps(data))
    assert view.robot is None and [p.name for p in view.parts] == ["/object"]
    lo, hi = view.bounds_object
    np.testing.assert_allclose(hi - lo, [0.08, 0.08, 0.2], atol=2e-3)  # cylinder:0.04:0.2
    assert view.status(0) == "good"
    eye, look = view.camera()
    ndc, depth = _ndc(eye, look, view.grasp_poses[:, :3, 3], CAMERA_FOV)
    assert np.all(np.abs(ndc) < 1.0) and np.all(depth > 0)
    data["object"]["name"] = "my_scan"
    with pytest.raises(InputError, match="--object"):
        build_view(None, read_grasps(data))
    assert build_view(None, read_grasps(data), object_spec="box:0.1:0.1:0.2").n_grasps == 1


def test_mismatched_inputs_are_one_line_errors(crowded, make_grasps):
    data = make_grasps(n=1)
    with pytest.raises(InputError, match="scene 'fetch/crowded', not 'fetch/mustard_0'"):
        build_view(load_scene("fetch/mustard_0"), read_grasps(data))
    data["grasps"][0]["joints"] = [0.0]
    with pytest.raises(InputError, match="hand joints"):
        build_view(crowded, read_grasps(data))
    data = make_grasps(n=1)
    data["grasps"][0]["joint_names"] = ["a"] * 8
    with pytest.raises(InputError, match="lacks joint"):
        build_view(crowded, read_grasps(data)).arm_q(0)
    with pytest.raises(InputError, match="need a scene"):
        build_view(None, read_grasps(make_grasps(n=1)), reach_map="x.reach")


def test_field_slice_through_the_grasp(tmp_path, fetch, crowded, make_grasps):
    from reachgrasp.reachability.grid import GridSpec
    from reachgrasp.reachability.storage import ReachabilityMap, save

    spec = GridSpec(0.2, 1.2, 0.1, -0.6, 0.6, 0.1, 0.4, 1.4, 0.1, link=fetch.model.tip)
    X = spec.axes()[0]
    reach = np.broadcast_to((X < 0.65)[:, None, None, None, None, None], spec.shape).copy()
    rmap = ReachabilityMap(spec, reach, robot="fetch", model_hash=fetch.model.model_hash)
    path = save(rmap.with_sdf(), tmp_path / "half.reach")
    view = build_view(crowded, read_grasps(make_grasps(n=2)), reach_map=str(path))
    P, v = view.slice_points(1)
    link_z = (view.grasp_poses[1] @ view.robot.tip_from_hand)[2, 3]
    assert np.allclose(P[:, 2], link_z)
    assert np.all(v[P[:, 0] < 0.5] > 0) and np.all(v[P[:, 0] > 0.8] < 0)
