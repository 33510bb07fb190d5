"""Scene preparation: map checks, the arm rule, the hand-to-link transform."""

from __future__ import annotations

import numpy as np
import pytest
from scene_helpers import scene_file

from reachgrasp.errors import FileFormatError, InputError
from reachgrasp.reachability.build import build_map
from reachgrasp.reachability.grid import preset
from reachgrasp.reachability.storage import save
from reachgrasp.robots.kinematics import forward_kinematics
from reachgrasp.robots.registry import load_robot
from reachgrasp.workspace.prepare import hand_to_link, prepare
from reachgrasp.workspace.scene import load_scene


def test_map_of_another_robot_is_refused(tmp_path, coarse_reach):
    staubli = load_robot("staubli_barrett", tip="link_6")
    spec = preset("test-coarse")
    from dataclasses import replace

    m = build_map(staubli, replace(spec, link="link_6", x_max=0.4, y_max=-0.2), progress=False)
    p = tmp_path / "staubli.reach"
    save(m, p)
    with pytest.raises(FileFormatError, match="built for robot 'staubli_barrett'"):
        prepare(load_scene(str(scene_file(tmp_path, p))))


def test_arm_rule_leaves_only_collision_free_stored_configurations(prepared, coarse_reach,
                                                                     tmp_path):
    """Rule (c): every cell left reachable keeps an arm configuration that misses the table
    and the obstacles; the removed cells are ones whose stored configuration hit them."""
    emb, plain = prepared.rmap_embedded, prepared.rmap
    rec = emb.build["embedded_obstacles"][-1]
    assert rec["cells_removed_by_arm"] > 0
    live = emb.reachable.ravel()[emb.joint_indices]
    q = emb.joint_values[live].astype(float)
    scene = prepared.collision.against_fixtures([s.name for s in prepared.scene.world_shapes()])
    assert not scene.in_collision(q).any()
    # the same cells through FK: the stored solutions reach their cells

    T = forward_kinematics(prepared.robot.model, q[:200])
    C = emb.spec.matrices_of(emb.joint_indices[live][:200])
    np.testing.assert_allclose(T[:, :3, 3], C[:, :3, 3], atol=2e-3)
    lost = plain.reachable & ~emb.reachable
    off = prepare(load_scene(str(scene_file(tmp_path, coarse_reach))), arm_rule=False)
    assert rec["cells_removed_by_arm"] == int(np.count_nonzero(
        off.rmap_embedded.reachable & ~emb.reachable))
    assert np.count_nonzero(lost) >= rec["cells_removed_by_arm"]
    by_index = {k: i for i, k in enumerate(plain.joint_indices.tolist())}
    gone = np.flatnonzero((off.rmap_embedded.reachable & ~emb.reachable).ravel())
    q_gone = plain.joint_values[[by_index[k] for k in gone]].astype(float)
    assert scene.in_collision(q_gone).all()


def test_hand_to_link_comes_from_the_model(fetch):
    H = hand_to_link(fetch, "gripper_link")
    np.testing.assert_allclose(H[:3, 3], [-0.16645, 0, 0], atol=1e-12)
    with pytest.raises(InputError, match="does not move rigidly"):
        hand_to_link(fetch, "shoulder_lift_link")




def test_obstacle_updates_equal_preparing_the_changed_scene(tmp_path, coarse_reach):
    from reachgrasp.geometry.shapes import Box
    from reachgrasp.transforms import pose_from_xyz_rpy

    ps = prepare(load_scene(str(scene_file(tmp_path, coarse_reach))))
    new = Box(size=np.array([0.08, 0.08, 0.3]), pose=pose_from_xyz_rpy([0.5, -0.3, 0.75],
                                                                       [0, 0, 0.4]), name="n")
    ps.add_obstacle(new)
    ps.move_obstacle("b", pose_from_xyz_rpy([0.6, 0.35, 0.7], [0, 0, 0]))
    up = ps.remove_obstacle("n")
    assert up.columns == 6 * 6
    d = {"obstacles": [{"type": "box", "name": "b", "size": [0.06, 0.06, 0.2],
                        "xyz": [0.6, 0.35, 0.7]}]}
    (tmp_path / "fresh").mkdir()
    fresh = prepare(load_scene(str(scene_file(tmp_path / "fresh", coarse_reach, **d))))
    a, b = ps.rmap_embedded, fresh.rmap_embedded
    assert np.array_equal(a.reachable, b.reachable) and np.array_equal(a.sdf, b.sdf)
    assert np.array_equal(a.joint_values, b.joint_values)
    assert [o.name for o in ps.scene.obstacles] == ["b"]
    assert "fixture:n" not in ps.collision.e.owner and "fixture:b" in ps.collision.e.owner
    with pytest.raises(InputError, match="no obstacle named 'n'"):
        ps.remove_obstacle("n")
    with pytest.raises(InputError, match="overlaps obstacle 'x'"):
        ps.add_obstacle(Box(size=np.array([0.3, 0.3, 0.3]), pose=ps.scene.object_pose, name="x"))
    # a copy's updates leave the original alone
    c = ps.copy()
    c.remove_obstacle("b")
    assert [o.name for o in ps.scene.obstacles] == ["b"] and not c.scene.obstacles
    assert np.count_nonzero(c.rmap_embedded.reachable) > np.count_nonzero(a.reachable)
