"""Hands as data: loading, couplings, kinematics and file errors."""

import numpy as np
import pytest

from reachgrasp.errors import ModelError
from reachgrasp.grasping.hands import available_hands, load_hand
from reachgrasp.grasping.world import hand_link_poses


def test_shipped_hands_load():
    assert {"barrett", "fetch_gripper", "panda_gripper"} <= set(available_hands())
    b = load_hand("barrett")
    assert b.n_dofs == 4 and b.n_eigengrasps == 2 and len(b.vc_link) == 19
    assert np.allclose(b.eigengrasps[1], np.array([0, 1, 1, 1]) / np.sqrt(3))
    assert np.allclose(b.eg_origin, [1.13, 0.79, 0.79, 0.79])
    f = load_hand("fetch_gripper")
    assert f.n_dofs == 1 and len(f.vc_link) == 5
    p = load_hand("panda_gripper")
    assert p.n_dofs == 2 and np.allclose(p.dof_limits, [[0, 0.04], [0, 0.04]])


def test_mount_frames():
    f = load_hand("fetch_gripper")
    assert np.allclose(f.mount[:3, 3], [-0.16645, 0, 0])
    assert np.allclose(load_hand("barrett").mount[:3, 3], [0, 0, -0.08])


def test_barrett_flexion_coupling():
    b = load_hand("barrett")
    d = np.array([0.3, 1.2, 0.6, 0.0])
    q = dict(zip([j.name for j in b.joints], b.joint_values(d), strict=True))
    assert q["f1_spread"] == pytest.approx(0.3) and q["f2_spread"] == pytest.approx(0.3)
    assert q["f1_prox"] == pytest.approx(1.2 + np.deg2rad(5))
    assert q["f1_dist"] == pytest.approx(1.2 / 3 + np.deg2rad(40))
    assert q["f2_dist"] == pytest.approx(0.6 / 3 + np.deg2rad(40))
    assert q["f3_prox"] == pytest.approx(np.deg2rad(5))


def test_eigengrasp_posture_is_clamped_and_open_at_minus_four():
    b = load_hand("barrett")
    assert np.allclose(b.dofs_from_eigen(np.array([-4.0, -4.0])), [0, 0, 0, 0])
    d = b.dofs_from_eigen(np.array([0.0, 4.0]))
    assert np.all(d <= b.dof_limits[:, 1]) and d[1] == pytest.approx(min(0.79 + 4 / np.sqrt(3),
                                                                           2.513))


def test_numpy_and_numba_kinematics_agree_and_spread_is_mirrored():
    b = load_hand("barrett")
    rng = np.random.default_rng(0)
    for _ in range(5):
        d = rng.uniform(b.dof_limits[:, 0], b.dof_limits[:, 1])
        T = np.eye(4)
        T[:3, 3] = rng.normal(size=3)
        q = b.joint_values(d)
        assert np.allclose(b.link_poses(T, q), hand_link_poses(b, T, q), atol=1e-12)
    poses = b.fk(np.eye(4), np.array([0.7, 1.0, 1.0, 1.0]))
    i1, i2 = b.link_index("f1_distal"), b.link_index("f2_distal")
    p1, p2 = poses[i1, :3, 3], poses[i2, :3, 3]
    assert p1[0] == pytest.approx(-p2[0]) and p1[1] == pytest.approx(p2[1])
    # batched FK
    batch = b.fk(np.broadcast_to(np.eye(4), (3, 4, 4)), np.zeros((3, 4)))
    assert batch.shape == (3, len(b.links), 4, 4)


def test_fetch_pads_open_symmetrically():
    f = load_hand("fetch_gripper")
    for q in (0.0, 0.02, 0.05):
        poses = f.fk(np.eye(4), np.array([q]))
        r = poses[f.link_index("r_gripper_finger_link")]
        left = poses[f.link_index("l_gripper_finger_link")]
        # inner pad faces at y = +-q: opening 2q
        r_face = (r @ [0, -0.015425, 0, 1])[1]
        l_face = (left @ [0, 0.015425, 0, 1])[1]
        assert r_face - l_face == pytest.approx(2 * q)


def write(tmp_path, text):
    p = tmp_path / "hand.yaml"
    p.write_text(text)
    return p


GOOD = """
name: t
links:
  - {name: base, collision: [{type: box, size: [0.05, 0.05, 0.02]}]}
  - {name: f, collision: [{type: box, size: [0.01, 0.01, 0.04]}]}
joints:
  - {name: j, type: prismatic, parent: base, child: f, axis: [0, 1, 0], dof: d}
dofs:
  - {name: d, limits: [0, 0.04], closing: -1}
eigengrasps: {vectors: [[1]], limits: [[0, 0.04]]}
virtual_contacts:
  - {link: f, xyz: [0, 0, 0], normal: [0, -1, 0]}
"""


def test_new_hand_is_just_a_file(tmp_path):
    h = load_hand(write(tmp_path, GOOD))
    assert h.name == "t" and h.n_dofs == 1 and h.eg_max_jump[0] == pytest.approx(0.01)
    assert h.min_epsilon == 0.0  # force closure is enough unless the file says otherwise
    assert load_hand(write(tmp_path, GOOD.replace("name: t\n", "name: t\nmin_epsilon: 0.02\n"))
                     ).min_epsilon == pytest.approx(0.02)


@pytest.mark.parametrize("change", [
    ("dof: d}", "dof: nope}"),
    ("parent: base", "parent: ghost"),
    ("type: prismatic", "type: helical"),
    ("normal: [0, -1, 0]", "normal: [0, 0, 0]"),
    ("limits: [0, 0.04], closing", "limits: [0.04, 0], closing"),
    ("vectors: [[1]]", "vectors: [[1, 2]]"),
    ("{link: f,", "{link: g,"),
    ("name: t\n", ""),
    ("type: box, size: [0.05, 0.05, 0.02]", "type: box, size: [0.05, -1, 0.02]"),
    ("links:", "links: [\n"),
    ("closing: -1}", "closing: -1, centring: true}"),  # one jaw only
    ("name: t\n", "name: t\nmin_epsilon: -0.1\n"),
    ("name: t\n", "name: t\nmin_epsilon: high\n"),
])
def test_bad_hand_files_raise_model_error(tmp_path, change):
    text = GOOD.replace(*change)
    with pytest.raises(ModelError) as e:
        load_hand(write(tmp_path, text))
    assert "\n" not in str(e.value)


def test_unknown_hand_name():
    with pytest.raises(ModelError, match="available"):
        load_hand("no_such_hand")


def test_joint_names_follow_the_joint_order():
    h = load_hand("barrett")
    assert h.joint_names == [j.name for j in h.joints]
    parents_placed = {0}
    for j in h.joints:  # topological: a joint's parent link is placed before it
        assert j.parent in parents_placed
        parents_placed.add(j.child)


def test_fetch_gripper_declares_one_centring_motor():
    h = load_hand("fetch_gripper")
    (c,) = h.centring
    assert h.dof_names[c.dof] == "fingers"
    assert [h.joints[c.first].name, h.joints[c.second].name] == [
        "r_gripper_finger_joint", "l_gripper_finger_joint"]
    np.testing.assert_allclose(c.axis, [0, 1, 0])
    assert load_hand("barrett").centring == []
