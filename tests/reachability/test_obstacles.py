import numpy as np
import pytest

from reachgrasp.errors import InputError
from reachgrasp.geometry.shapes import Box, Sphere
from reachgrasp.reachability.obstacles import blocked_cells, embed_obstacles
from reachgrasp.reachability.storage import ReachabilityMap
from reachgrasp.transforms import pose_from_xyz_rpy, rpy_to_matrix


def _box(xyz, size):
    return Box(pose=pose_from_xyz_rpy(np.array(xyz, float), np.zeros(3)), size=np.array(size))


@pytest.fixture()
def full_map(spec):
    reach = np.ones(spec.shape, bool)
    idx = np.arange(0, spec.n_cells, 5)
    return ReachabilityMap(spec, reach, joint_indices=idx,
                           joint_values=np.zeros((len(idx), 2), np.float32),
                           joint_names=["a", "b"]).with_sdf()


def _positions(spec):
    ax = spec.axes()
    return np.stack(np.meshgrid(*ax[:3], indexing="ij"), axis=-1)


def test_cells_inside_obstacle_become_unreachable(spec, shell):
    rmap = ReachabilityMap(spec, shell).with_sdf()
    before = rmap.reachable.copy()
    box = _box([0.6, 0.0, 0.4], [0.3, 0.5, 0.3])
    new = embed_obstacles(rmap, [box])
    assert np.array_equal(rmap.reachable, before)  # input untouched
    inside = box.signed_distance(_positions(spec)) < 0
    assert inside.sum() > 0
    assert not new.reachable[inside].any()
    assert np.array_equal(new.reachable[~inside], shell[~inside])
    assert np.array_equal(new.sdf > 0, new.reachable)  # SDF regenerated
    assert new.build["embedded_obstacles"][0]["cells_removed"] == int(shell[inside].sum())


def test_margin_grows_the_blocked_set(full_map):
    box = _box([0.6, 0.0, 0.4], [0.2, 0.2, 0.2])
    b0 = blocked_cells(full_map, [box])
    b1 = blocked_cells(full_map, [box], margin=0.15)
    assert b1.sum() > b0.sum() and np.all(b1[b0])


def test_hand_spheres_block_colliding_orientations_only(full_map, spec):
    # one sphere 0.3 m ahead along the hand's approach (x) axis
    hand = (np.array([[0.3, 0.0, 0.0]]), np.array([0.05]))
    obstacle = Sphere(pose=pose_from_xyz_rpy(np.array([1.0, 0.0, 0.4]), np.zeros(3)),
                      radius=0.08)
    b = blocked_cells(full_map, [obstacle], hand=hand)
    # hand at x = 0.6 (0.4 m from the obstacle centre, outside it): facing +x puts the hand
    # sphere at x = 0.9, 0.1 m from the obstacle centre -> hit; facing -x -> free
    facing = spec.nearest_index(np.array([0.6, 0.0, 0.4, 0.0, 0.0, 0.0]))
    away = spec.nearest_index(np.array([0.6, 0.0, 0.4, 0.0, 0.0, np.pi]))
    assert b.ravel()[facing] and not b.ravel()[away]
    # brute force over every cell: the culling must not miss any collision
    P = _positions(spec).reshape(-1, 3)
    ax = spec.axes()
    R = rpy_to_matrix(np.stack(np.meshgrid(*ax[3:], indexing="ij"), -1).reshape(-1, 3))
    W = P[:, None, :] + (R @ hand[0][0])[None]
    ref = (obstacle.signed_distance(W) < 0.05) | (obstacle.signed_distance(P) < 0)[:, None]
    assert np.array_equal(b.reshape(ref.shape), ref)


def test_joint_solutions_of_blocked_cells_are_dropped(full_map):
    box = _box([0.4, 0.0, 0.4], [0.5, 0.5, 0.5])
    new = embed_obstacles(full_map, [box], margin=0.02)
    assert len(new.joint_indices) < len(full_map.joint_indices)
    assert np.all(new.reachable.ravel()[new.joint_indices])
    assert new.sdf_info["method"] == "edt" and "embed_seconds" in new.timings


def test_no_obstacles_changes_nothing(full_map):
    new = embed_obstacles(full_map, [])
    assert np.array_equal(new.reachable, full_map.reachable)


def test_bad_arguments(full_map):
    with pytest.raises(InputError, match="margin"):
        embed_obstacles(full_map, [], margin=-1.0)
    with pytest.raises(InputError, match="hand"):
        embed_obstacles(full_map, [_box([0, 0, 0], [1, 1, 1])], hand=(np.zeros((2, 3)), [0.1]))
    with pytest.raises(InputError, match="shapes"):
        embed_obstacles(full_map, ["box"])


def test_several_spheres_and_obstacles_match_brute_force(spec, shell):
    rmap = ReachabilityMap(spec, shell)
    hand = (np.array([[0.0, 0.0, 0.0], [0.15, 0.05, 0.0], [0.3, -0.02, 0.04]]),
            np.array([0.06, 0.03, 0.02]))
    obstacles = [_box([0.7, 0.1, 0.5], [0.2, 0.3, 0.1]),
                 Sphere(pose=pose_from_xyz_rpy(np.array([0.3, -0.3, 0.3]), np.zeros(3)),
                        radius=0.07)]
    margin = 0.03
    b = blocked_cells(rmap, obstacles, margin=margin, hand=hand).reshape(-1, 32)
    P = _positions(spec).reshape(-1, 3)
    ax = spec.axes()
    R = rpy_to_matrix(np.stack(np.meshgrid(*ax[3:], indexing="ij"), -1).reshape(-1, 3))
    ref = np.zeros_like(b)
    for o in obstacles:
        ref |= (o.signed_distance(P) < margin)[:, None]
        for c, r in zip(*hand, strict=True):
            W = P[:, None, :] + (R @ c)[None]
            ref |= o.signed_distance(W) < r + margin
    reach = shell.reshape(b.shape)
    assert ref[reach].sum() > 50  # the case is not trivial
    assert np.array_equal(b[reach], ref[reach])
