"""Obstacle embedding with the arm rule: safe, and incremental updates equal a fresh embedding
of the same obstacles (property test with random obstacle sequences)."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from reachgrasp.errors import InputError
from reachgrasp.geometry.packing import primitive_distance
from reachgrasp.geometry.shapes import Box, Cylinder
from reachgrasp.reachability.arm_check import ArmChecker
from reachgrasp.reachability.embedding import ArmIndex, SceneEmbedding
from reachgrasp.reachability.sdf import compute_sdf
from reachgrasp.reachability.storage import load
from reachgrasp.robots.kinematics import forward_kinematics
from reachgrasp.transforms import pose_from_xyz_rpy


@pytest.fixture(scope="module")
def base(coarse_reach):
    return load(coarse_reach)


@pytest.fixture(scope="module")
def index(fetch, base):
    return ArmIndex(ArmChecker(fetch.collision), base)


def _same(a: SceneEmbedding, b: SceneEmbedding) -> None:
    assert np.array_equal(a.reachable, b.reachable)
    ma, mb = a.rmap, b.rmap
    assert np.array_equal(ma.joint_indices, mb.joint_indices)
    assert np.array_equal(ma.joint_values, mb.joint_values)
    assert np.array_equal(ma.sdf, mb.sdf)
    # and the SDF is the full recompute of the embedded map
    assert np.array_equal(ma.sdf, compute_sdf(ma.reachable, ma.spec)[0])


def _table():
    return Box(size=np.array([0.5, 0.8, 0.5]), pose=pose_from_xyz_rpy([0.85, 0.0, 0.25],
                                                                      [0, 0, 0]), name="table")


def test_kept_cells_have_a_configuration_that_misses_every_obstacle(fetch, base, index):
    obstacles = [_table(), Cylinder(radius=0.06, length=0.3, name="can",
                                    pose=pose_from_xyz_rpy([0.6, 0.2, 0.65], [0, 0, 0]))]
    emb = SceneEmbedding(base, obstacles, arm=index)
    m = emb.rmap
    rec = m.build["embedded_obstacles"][-1]
    assert rec["cells_removed_by_arm"] > 0 and rec["cells_removed"] > rec["cells_removed_by_arm"]
    # an independent check: the full collision model with the obstacles as fixtures
    last = fetch.model.n_frames - 1
    ignore = {frozenset((g.link, f"fixture:{o.name}")) for g in fetch.model.link_geometry
              if g.frame == last for o in obstacles}
    col = fetch.collision.with_fixtures(obstacles, ignore=ignore)
    q = m.joint_values.astype(float)
    assert not col.against_fixtures(["table", "can"]).in_collision(q).any()
    assert not fetch.collision.in_collision(q).any()
    F = forward_kinematics(fetch.model, q)
    T = m.spec.matrices_of(m.joint_indices)
    assert np.linalg.norm(F[:, :3, 3] - T[:, :3, 3], axis=1).max() < 1.1e-3
    # the paper's rule too: no reachable cell has its position inside an obstacle
    P = m.spec.poses_of(m.joint_indices)[:, :3]
    assert all((primitive_distance(o, P) >= 0).all() for o in obstacles)
    # alternatives were used where the first configuration hits
    assert np.any(emb._choice > 0)
    # without the arm rule only the position rule removes cells
    plain = SceneEmbedding(base, obstacles)
    assert np.all(plain.reachable >= emb.reachable)


_xyz = st.tuples(st.floats(0.2, 1.1), st.floats(-0.5, 0.5), st.floats(0.1, 1.0))
_op = st.one_of(
    st.tuples(st.just("add"), st.sampled_from(["box", "cylinder"]), _xyz, st.floats(-1.5, 1.5)),
    st.tuples(st.just("move"), st.integers(0, 10), _xyz, st.floats(-1.5, 1.5)),
    st.tuples(st.just("remove"), st.integers(0, 10)))


@settings(max_examples=12, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(ops=st.lists(_op, min_size=1, max_size=5))
def test_random_obstacle_sequences_equal_a_fresh_embedding(base, index, ops):
    emb = SceneEmbedding(base, [_table()], arm=index)
    n = 0
    for op in ops:
        names = [o.name for o in emb.obstacles]
        if op[0] == "add":
            _, kind, xyz, yaw = op
            pose = pose_from_xyz_rpy(list(xyz), [0.0, 0.0, yaw])
            o = (Box(size=np.array([0.1, 0.12, 0.25]), pose=pose, name=f"o{n}") if kind == "box"
                 else Cylinder(radius=0.05, length=0.2, pose=pose, name=f"o{n}"))
            n += 1
            emb.add(o)
        elif op[0] == "move" and names:
            _, i, xyz, yaw = op
            emb.move(names[i % len(names)], pose_from_xyz_rpy(list(xyz), [0.0, 0.0, yaw]))
        elif op[0] == "remove" and names:
            emb.remove(names[op[1] % len(names)])
        _same(emb, SceneEmbedding(base, emb.obstacles, arm=index))


def test_update_errors_are_one_line_input_errors(base, index):
    emb = SceneEmbedding(base, [_table()], arm=index)
    with pytest.raises(InputError, match="already in the scene"):
        emb.add(_table())
    with pytest.raises(InputError, match="no obstacle named 'nope'"):
        emb.remove("nope")
    with pytest.raises(InputError, match="finite 4x4"):
        emb.move("table", np.eye(3))
    before = emb.reachable.copy()
    with pytest.raises(InputError):  # a failed update changes nothing
        emb.update(remove=["table"], add=[_table(), _table()])
    assert np.array_equal(before, emb.reachable) and [o.name for o in emb.obstacles] == ["table"]
    moved = dataclasses.replace(_table(), name="t2")
    emb.add(moved)
    assert [o.name for o in emb.obstacles] == ["table", "t2"]


def _one_pass_case(base, index, seed):
    """The compiled first-free search over each row's stored configurations against a loop
    of :meth:`ArmIndex.hits`, one configuration at a time (random rows, starts and obstacles
    from ``seed``); returns whether the case had a free and a hitting configuration."""
    rng = np.random.default_rng(seed)
    obstacles = [_table()] + [
        Box(size=rng.uniform(0.05, 0.4, 3), name=f"b{i}",
            pose=pose_from_xyz_rpy(rng.uniform([0.3, -0.6, 0.3], [1.0, 0.6, 1.4]),
                                   rng.uniform(-np.pi, np.pi, 3)))
        for i in range(int(rng.integers(0, 3)))]
    obs = SceneEmbedding(base, [])._obstacles(obstacles)
    K = index.n_configs
    rows = rng.choice(index.n_rows, size=min(300, index.n_rows), replace=False)
    start = rng.integers(0, K + 1, size=len(rows))
    # the reference: hits(rows, k) counts a missing configuration as a hit
    hit = np.stack([index.hits(rows, k, obs) for k in range(K)], axis=1)
    first = np.array([next((k for k in range(s, K) if not hit[i, k]), -1)
                      for i, s in enumerate(start)])
    assert np.array_equal(index.first_free(rows, start, obs), first)
    # without obstacles: the first configuration from the start that exists
    none = SceneEmbedding(base, [])._obstacles([])
    exists = [next((k for k in range(s, K) if k == 0 or index.alt_ok[r, k - 1]), -1)
              for r, s in zip(rows, start, strict=True)]
    assert np.array_equal(index.first_free(rows, start, none), exists)
    return bool((first >= 0).any() and hit.any())


@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(seed=st.integers(0, 2**32 - 1))
def test_the_one_pass_search_equals_a_loop_over_configurations(base, index, seed):
    """Random cases (some have no free configuration at all, e.g. a large box over the
    workspace: the answers must still agree)."""
    _one_pass_case(base, index, seed)


def test_the_one_pass_cases_have_free_and_hitting_configurations(base, index):
    """Fixed seeds where both answers occur, so the comparison is not between two lists
    of -1."""
    assert all(_one_pass_case(base, index, seed) for seed in (0, 1, 2))
