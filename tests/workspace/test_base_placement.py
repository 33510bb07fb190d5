"""Base placement for a mobile robot: the inverted map, the footprint, the chosen side of the
table, FK agreement of the returned base pose and q, and every bad input in one line."""

from __future__ import annotations

import numpy as np
import pytest
import yaml
from hypothesis import assume, given, settings
from hypothesis import strategies as st
from room_helpers import TABLE, nook

from reachgrasp.errors import InputError, ModelError
from reachgrasp.grasping.planner import PlannerConfig
from reachgrasp.robots.kinematics import frame_poses
from reachgrasp.transforms import invert, pose_from_xyz_rpy
from reachgrasp.workspace import resources
from reachgrasp.workspace.base_placement import (
    PlacementConfig,
    base_map,
    base_pose,
    place_base,
    scene_at,
)
from reachgrasp.workspace.inverse_reach import inverse_scores
from reachgrasp.workspace.prepare import prepare
from reachgrasp.workspace.scene import load_scene, scene_from_dict

PLANNER = PlannerConfig(steps=1500, seed=0, restarts=1, approach_retry=True,
                        clear_fingers=True, best_size=6, candidates=40)
@pytest.fixture(scope="module")
def rmap(coarse_reach):
    return resources.reach_map("fetch", str(coarse_reach))


@pytest.mark.parametrize("yaw", [0.0, np.pi / 2, np.pi])
def test_the_base_stands_on_the_free_side_of_the_table(coarse_reach, rmap, yaw):
    scene = scene_from_dict(nook(coarse_reach, yaw))
    res = place_base(scene, PlacementConfig(step=0.1, yaws=8), planner=PLANNER, rmap=rmap)
    free_dir = np.array([-np.cos(yaw), -np.sin(yaw)])  # out of the nook
    for p in res.poses:
        off = np.array([p.x, p.y]) - np.array(TABLE)
        assert off @ free_dir > 0.25 + 0.30, (p.x, p.y)  # beyond the table edge by a base
    b = res.best
    assert b.planned and b.n_useful >= 1 and res.plan.useful[0]
    # it faces the table, more or less
    heading = np.array([np.cos(b.yaw), np.sin(b.yaw)])
    assert heading @ -free_dir > 0


def test_a_region_that_excludes_the_free_side_fails_clearly(coarse_reach, rmap):
    """Behind the nook's back wall the map reaches the object over the wall, the arm does
    not: planning at the best base poses finds no useful grasp, and says so."""
    d = nook(coarse_reach, region={"x": [1.9, 3.4], "y": [0.6, 1.4]})
    with pytest.raises(InputError, match="no useful grasp from the 3 best base poses") as e:
        place_base(scene_from_dict(d), PlacementConfig(step=0.1, yaws=8, tries=3),
                   planner=PLANNER, rmap=rmap)
    assert "\n" not in str(e.value)


def test_a_region_with_no_free_footprint(coarse_reach, rmap):
    d = nook(coarse_reach, region={"x": [1.9, 2.4], "y": [0.6, 1.4]})
    with pytest.raises(InputError, match="no base pose in the region has a collision-free "
                                         "footprint"):
        place_base(scene_from_dict(d), PlacementConfig(step=0.1), rmap=rmap)


def test_base_pose_q_and_grasp_poses_agree_with_fk(coarse_reach, rmap):
    scene = scene_from_dict(nook(coarse_reach, 0.3))
    res = place_base(scene, PlacementConfig(step=0.1, yaws=8), planner=PLANNER, rmap=rmap)
    robot = resources.robot("fetch")
    m = robot.model
    H = res.prepared.hand_to_link
    d = res.to_dict()
    for p in res.poses:
        B = p.pose_world
        np.testing.assert_allclose(B, base_pose(p.x, p.y, p.yaw))
        col = robot.collision.with_fixtures(scene_at(scene, B).world_shapes())
        assert p.grasps or not p.planned
        for g in p.grasps:
            q = np.array(g["q"])
            assert g["joint_names"] == m.joint_names
            tip = frame_poses(m, q[None])[0, m.n_frames - 1] @ m.tip_offset
            np.testing.assert_allclose(tip, g["pose_robot"], atol=2e-3)
            np.testing.assert_allclose(B @ np.array(g["pose_robot"]),
                                       np.array(g["pose_world"]) @ H, atol=2e-3)
            np.testing.assert_allclose(np.array(g["base_pose_world"]), B)
            assert not col.in_collision(q)  # base, torso, head and arm clear of the room
    assert d["base_pose_world"] == np.asarray(res.best.pose_world).tolist()
    assert len(d["grasps"]) == len(res.plan.grasps)


@settings(max_examples=25, deadline=None)
@given(x=st.floats(-1.0, 1.0), y=st.floats(-1.0, 1.0), yaw=st.floats(-np.pi, np.pi),
       k=st.integers(0, 5))
def test_the_inverted_map_equals_the_field_at_the_moved_pose(rmap, x, y, yaw, k):
    """Reading the slices at a base pose gives the 6-D field at ``inv(B) @ L``."""
    rng = np.random.default_rng(k)
    L = np.array([pose_from_xyz_rpy([rng.uniform(0.2, 1.0), rng.uniform(-0.4, 0.4),
                                     rng.uniform(0.2, 0.8)], rng.uniform(-3, 3, 3))
                  for _ in range(4)])
    f = rmap.field()
    s_sum, s_n, s_max = inverse_scores(f, L, np.array([[x, y]]), np.array([yaw]))
    local = np.einsum("ij,njk->nik", invert(base_pose(x, y, yaw)), L)
    v = f.value(local)
    last = f.spec.mins[:2] + f.spec.steps[:2] * (np.array(f.spec.shape[:2]) - 1)
    xy = local[:, :2, 3]
    inside = np.all((xy > f.spec.mins[:2] + 1e-9) & (xy < last - 1e-9), axis=1)
    edge = np.all((xy > f.spec.mins[:2] - 1e-9) & (xy < last + 1e-9), axis=1) & ~inside
    assume(not edge.any())  # on the node box's edge: either side is right
    want = v[inside]
    assert s_n[0, 0] == int((want > 0).sum())
    np.testing.assert_allclose(s_sum[0, 0], want[want > 0].sum(), atol=1e-4)
    if inside.any():
        np.testing.assert_allclose(s_max[0, 0], want.max(), atol=1e-4)


def test_base_map_blocks_the_footprint_at_the_table(coarse_reach, rmap):
    bm = base_map(scene_from_dict(nook(coarse_reach)), PlacementConfig(step=0.1, yaws=4),
                  rmap=rmap)
    X, Y = np.meshgrid(bm.xs, bm.ys, indexing="ij")
    near_table = (np.abs(X - TABLE[0]) < 0.25 + 0.3) & (np.abs(Y - TABLE[1]) < 0.45 + 0.3)
    assert not bm.free[near_table].any()
    far = np.hypot(X - 0.8, Y - 1.0) < 0.15
    assert bm.free[far].all()
    assert np.all(np.isinf(bm.score[~bm.free]))


# --------------------------------------------------------------------- bad input


def test_a_region_inside_the_table(coarse_reach, rmap):
    d = nook(coarse_reach, region={"x": [1.85, 2.15], "y": [0.7, 1.3]})
    with pytest.raises(InputError, match="the base region lies inside the table"):
        place_base(scene_from_dict(d), PlacementConfig(step=0.1), rmap=rmap)


def test_an_object_out_of_reach_from_the_whole_region(coarse_reach, rmap):
    d = nook(coarse_reach, region={"x": [-3.0, -2.0], "y": [-3.0, -2.0]})
    with pytest.raises(InputError, match="out of reach from every base pose"):
        place_base(scene_from_dict(d), PlacementConfig(step=0.1), rmap=rmap)


def test_a_fixed_base_robot_given_a_base():
    d = {"robot": "staubli_barrett", "frame": "world",
         "base": {"region": {"x": [0, 1], "y": [0, 1]}},
         "object": {"spec": "cylinder:0.0375:0.25", "xyz": [0.6, 0, 0.3]}}
    with pytest.raises(InputError, match="robot 'staubli_barrett' is fixed-base"):
        scene_from_dict(d)


@pytest.mark.parametrize("over, msg", [
    ({"bsae": 1}, "scene: unknown keys: bsae"),
    ({"frame": "map"}, "'frame' must be 'robot' or 'world'"),
    ({"frame": "robot"}, "needs 'frame: world'"),
    ({"base": {"region": {"x": [1, 0], "y": [0, 1]}}}, "region 'x' must be \\[lo, hi\\]"),
    ({"base": {"region": {"x": [0, 1]}}}, "needs 'region"),
    ({"base": {"region": {"x": [0, 1], "y": [0, 1], "z": [0, 1]}}}, "unknown keys: z"),
    ({"base": {"region": {"x": [0, 1], "y": [0, 1]}, "yaw": [0, 7]}}, "use 'free'"),
    ({"base": {"region": {"x": [0, 1], "y": [0, 1]}, "yaw": "any"}}, "'yaw' must be"),
    ({"base": {"region": {"x": [0, 1], "y": [0, 1]}, "roll": 0}}, "unknown keys: roll"),
])
def test_bad_scene_keys_get_one_line(coarse_reach, over, msg):
    d = nook(coarse_reach)
    d.update(over)
    with pytest.raises(InputError, match=msg) as e:
        scene_from_dict(d)
    assert "\n" not in str(e.value)


def test_an_unknown_object_key_is_named(coarse_reach):
    d = nook(coarse_reach)
    d["object"]["colour"] = "red"
    with pytest.raises(InputError, match="scene 'object': unknown keys: colour"):
        scene_from_dict(d)


def test_fixed_base_planning_refuses_a_free_base(coarse_reach):
    with pytest.raises(InputError, match="has a free base"):
        prepare(scene_from_dict(nook(coarse_reach)))


def test_a_fixed_base_scene_is_unchanged():
    s = load_scene("fetch/crowded")
    assert s.frame == "robot" and s.base is None


def test_robot_file_mobile_key(tmp_path):
    from reachgrasp.robots.description import load_description
    from reachgrasp.robots.registry import resolve_spec

    assert resolve_spec("fetch").mobile is not None
    assert resolve_spec("staubli_barrett").mobile is None
    src = resolve_spec("fetch").source
    text = open(src).read()  # noqa: SIM115
    for bad, msg in [("mobile: {plane: xz}", "only plane: xy"),
                     ("mobile: {plane: xy, wheels: 2}", "unknown 'mobile' keys: wheels"),
                     ("mobile: {footprint: -1}", "footprint must be a radius")]:
        p = tmp_path / "fetch.yaml"
        p.write_text(text.replace("mobile: {plane: xy, yaw: z, footprint: 0.30}", bad))
        for f in ("fetch.urdf", "fetch.srdf"):
            (tmp_path / f).write_text(open(src.replace("fetch.yaml", f)).read())  # noqa: SIM115
        with pytest.raises(ModelError, match=msg):
            load_description(p)


def test_a_hand_file_with_an_unknown_key(tmp_path):
    from reachgrasp.grasping.hands import HANDS_DIR, load_hand

    d = yaml.safe_load((HANDS_DIR / "fetch_gripper.yaml").read_text())
    d["palm_colour"] = "grey"
    p = tmp_path / "h.yaml"
    p.write_text(yaml.safe_dump(d))
    with pytest.raises(ModelError, match="unknown keys: palm_colour"):
        load_hand(p)
