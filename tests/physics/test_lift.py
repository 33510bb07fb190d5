"""Hand-level lift test (level a): controls that it can fail and succeed, placement,
determinism, contact models, bad input."""

from __future__ import annotations

import numpy as np
import pytest
from physics_helpers import CYLINDER, frame

from reachgrasp.errors import ReachgraspError
from reachgrasp.geometry.shapes import Box
from reachgrasp.physics.lift import HandLiftTest, is_supported, lift_grasps
from reachgrasp.physics.params import ContactModel, contact_models
from reachgrasp.transforms import pose_from_xyz_rpy


@pytest.fixture(scope="module")
def tests_by_model():
    """One compiled Fetch-gripper / cylinder model per contact model (floating object)."""
    return {cm.label: HandLiftTest("fetch_gripper", CYLINDER, cm) for cm in contact_models()}


def shifted(grasp: dict, dxyz) -> dict:
    T = np.array(grasp["pose_object"], float)
    T[:3, 3] += dxyz
    return {**grasp, "pose_object": T}


def test_a_centred_parallel_jaw_grasp_holds_under_every_contact_model(tests_by_model,
                                                                      side_grasp):
    for label, test in tests_by_model.items():
        r = test.run(side_grasp)
        assert r.success, label
        assert r.object_drop_m < 0.005
        assert r.object_lift_m == pytest.approx(0.2, abs=0.01)  # it really went up
        assert set(r.phase("hold").hand_links_in_contact) >= {"l_gripper_finger_link",
                                                               "r_gripper_finger_link"}
        assert [p.name for p in r.phases] == ["settle", "close", "squeeze", "lift", "hold"]
        assert r.sim_seconds == pytest.approx(0.1 + 0.6 + 0.4 + 1.0 + 2.0, abs=0.01)


@pytest.mark.parametrize("dxyz", [[-0.05, 0, 0], [0, 0, 0.13]])
def test_a_grasp_moved_off_the_object_fails(tests_by_model, side_grasp, dxyz):
    """Pulled back 5 cm along the approach (the pads then reach only the back of the
    cylinder), or raised above its top: the object is not lifted."""
    for label, test in tests_by_model.items():
        r = test.run(shifted(side_grasp, dxyz))
        assert not r.success, label
        assert r.object_drop_m > 0.05 and r.object_lift_m < 0.05
        assert r.early_stop  # the test stops once the object is clearly gone


def test_placing_the_hand_does_not_move_a_resting_object(params, side_grasp):
    """Object on a table, 2 mm into it as a scanned mesh bottom can be: it first rises out
    alone (rest phase); then the hand is placed open around it with the palm 4.5 mm away,
    and during the settle phase the object stays put (no start-up penetration impulse)."""
    table = Box(pose=pose_from_xyz_rpy([0, 0, -0.025], [0, 0, 0]), size=np.array([1, 1, 0.05]))
    dipped = pose_from_xyz_rpy([0, 0, -0.002], [0, 0, 0])
    test = HandLiftTest("fetch_gripper", CYLINDER, static=[table], object_pose=dipped)
    assert test.supported
    r = test.run(side_grasp)
    assert [p.name for p in r.phases][:2] == ["rest", "settle"]
    assert r.phase("rest").object_world_shift_m == pytest.approx(0.002, abs=5e-4)
    assert r.placement_shift_m < 2e-4
    assert r.phase("settle").hand_links_in_contact == ()
    assert r.success and r.object_lift_m == pytest.approx(0.2, abs=0.01)


def test_support_detection():
    from reachgrasp.grasping.objects import load_object

    obj = load_object(CYLINDER)
    table = Box(pose=pose_from_xyz_rpy([0, 0, -0.5], [0, 0, 0]), size=np.array([1, 1, 1.0]))
    assert is_supported(obj, np.eye(4), [table])
    assert not is_supported(obj, pose_from_xyz_rpy([0, 0, 0.05], [0, 0, 0]), [table])
    assert not is_supported(obj, np.eye(4), [])


def test_results_are_deterministic(tests_by_model, side_grasp):
    test = tests_by_model["rigid mu=0.5"]
    g = shifted(side_grasp, [0, 0.004, 0.05])  # off-centre: a non-trivial trajectory
    a, b = test.run(g), test.run(g)
    assert a.object_drop_m == b.object_drop_m and a.object_rotation_rad == b.object_rotation_rad
    assert [p.object_shift_m for p in a.phases] == [p.object_shift_m for p in b.phases]
    other = test.run(side_grasp)  # another grasp between does not change a rerun
    assert other.object_drop_m != a.object_drop_m
    assert test.run(g).object_drop_m == a.object_drop_m


@pytest.fixture(scope="module")
def drumstick(tmp_path_factory):
    """A convex 'drumstick': the hull of a 3 cm sphere at the origin and a 1 cm sphere 15 cm
    along +x; its centre of mass lies about 3 cm along +x from the big sphere's centre."""
    import trimesh

    big = trimesh.creation.icosphere(subdivisions=3, radius=0.03)
    small = trimesh.creation.icosphere(subdivisions=2, radius=0.01)
    small.apply_translation([0.15, 0, 0])
    mesh = trimesh.util.concatenate([big, small]).convex_hull
    path = tmp_path_factory.mktemp("objects") / "drumstick.stl"
    mesh.export(path)
    return str(path)


def test_torsional_friction_stops_the_swivel_about_the_finger_line(drumstick):
    """The pads pinch the big sphere of the drumstick across its equator (one contact point
    per pad), from above: gravity swings the handle down about the line between the pads.
    Rigid point contacts cannot resist that; the soft-finger patch's torsional friction can."""
    g = {"pose_object": frame([0, 0, -1], [0, 1, 0], [0, 0, 0.005]), "dofs": [0.05]}
    rigid = HandLiftTest("fetch_gripper", drumstick, ContactModel("rigid", 1.0)).run(g)
    soft = HandLiftTest("fetch_gripper", drumstick, ContactModel("soft", 1.0)).run(g)
    assert rigid.phase("squeeze").object_rotation_rad < 0.05  # still level before the lift
    assert not rigid.success and rigid.object_rotation_rad > 0.5
    assert soft.success and soft.object_rotation_rad < 0.5 * rigid.object_rotation_rad
    # the rigid grasp still holds the object: it swung, it did not fall
    assert rigid.object_lift_m > 0.15


def test_planned_cylinder_grasp_holds():
    from reachgrasp.grasping.planner import plan_grasps

    res = plan_grasps("fetch_gripper", CYLINDER, steps=2000, seed=0)
    best = res.grasps[0]
    assert best.force_closure
    cm = ContactModel("soft", 1.0)
    out = lift_grasps("fetch_gripper", CYLINDER, [best, best.to_dict()], [cm])
    a, b = out[cm]
    assert a.success and a.object_drop_m == b.object_drop_m  # Grasp and JSON form agree


@pytest.mark.parametrize("grasp, needle", [
    ({"dofs": [0.05]}, "no pose_object"),
    ({"pose_object": np.eye(4).tolist()}, "no dofs"),
    ({"pose_object": np.full((4, 4), np.nan), "dofs": [0.05]}, "NaN"),
    ({"pose_object": np.eye(3), "dofs": [0.05]}, "shape"),
    ({"pose_object": 2 * np.eye(4), "dofs": [0.05]}, "rigid"),
    ({"pose_object": np.eye(4), "dofs": [0.05, 0.0]}, "shape"),
    ({"pose_object": np.eye(4), "dofs": [float("nan")]}, "NaN"),
    ({"pose_object": np.eye(4), "dofs": [0.2]}, "limits"),
])
def test_bad_grasps_get_one_line_errors(tests_by_model, grasp, needle):
    with pytest.raises(ReachgraspError) as e:
        tests_by_model["soft mu=1"].run(grasp)
    assert needle in str(e.value) and "\n" not in str(e.value)


def test_lift_wall_time_is_under_a_second_warm(tests_by_model, side_grasp):
    test = tests_by_model["soft mu=1"]
    test.run(side_grasp)
    r = test.run(side_grasp)
    assert r.wall_seconds < 1.0


@pytest.mark.parametrize("name", ["fetch/mustard_0", "staubli_barrett/pringles_0"])
def test_scene_models_stand_the_object_on_its_table(name):
    """A bundled scene's object rests on the scene table (Fetch) or the cell's table
    fixture (Staubli); the hand-alone test leaves the runtime obstacles out."""
    from reachgrasp.workspace.scene import load_scene

    scene = load_scene(name)
    test = HandLiftTest.from_scene(scene)
    assert test.supported and test.hand.name == scene.hand
    assert np.allclose(test.object_pose, scene.object_pose)
    names = [test.rig.model.geom(i).name for i in range(test.rig.model.ngeom)]
    assert not any(o.name in n for o in scene.obstacles for n in names)
    with_obstacles = HandLiftTest.from_scene(scene, obstacles=True)
    assert with_obstacles.rig.model.ngeom == test.rig.model.ngeom + len(scene.obstacles)


def test_results_serialise_to_json(tests_by_model, side_grasp):
    import json

    r = tests_by_model["rigid mu=1"].run(side_grasp)
    d = json.loads(json.dumps(r.to_dict()))
    assert d["success"] is True and d["object_drop_m"] == r.object_drop_m
    assert [p["name"] for p in d["phases"]] == ["settle", "close", "squeeze", "lift", "hold"]


def test_fingers_hold_their_posture_instead_of_drifting_at_the_force_limit():
    """A lying cylinder pinched across its middle from 40 degrees off vertical: part of the
    weight pushes along the closing axis. Two independent servos both at their force limit
    let the object and both fingers slide that way together; the posture hold of the default
    parameters, or a rigid coupling of the fingers, keeps it in place."""
    from reachgrasp.physics.params import load_params
    from reachgrasp.transforms import rpy_to_matrix

    lying = pose_from_xyz_rpy([0, 0, 0], [0, np.pi / 2, 0])  # cylinder axis along world x
    R = rpy_to_matrix(np.array([np.radians(40), 0, 0]))
    approach, closing = R @ [0, 0, -1], R @ [0, 1, 0]
    T_world = frame(approach, closing, np.array([0.125, 0, 0]) - 0.01 * approach)
    g = {"pose_object": np.linalg.inv(lying) @ T_world, "dofs": [0.05]}
    loose = load_params(hand={"hold_fraction": 0.0,
                              "per_hand": {"fetch_gripper": {"coupling": "per_joint"}}})
    cm = ContactModel("soft", 1.0)
    drift = HandLiftTest("fetch_gripper", CYLINDER, cm, loose, object_pose=lying).run(g)
    held = HandLiftTest("fetch_gripper", CYLINDER, cm, object_pose=lying).run(g)
    tied = HandLiftTest("fetch_gripper", CYLINDER, cm, load_params(hand={
        "hold_fraction": 0.0, "coupling": "rigid"}), object_pose=lying).run(g)
    assert drift.object_drop_m > 0.01
    assert held.success and held.object_drop_m < 0.003
    assert tied.success and tied.object_drop_m < 0.003
