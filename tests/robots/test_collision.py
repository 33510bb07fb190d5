"""Collision model: covering spheres contain their shapes; no exact collision is accepted.

The exact reference is python-fcl on the same primitives (boxes, cylinders) and pairs.
"""

from __future__ import annotations

import numpy as np
import pytest

from reachgrasp.geometry.kernels import BOX
from reachgrasp.geometry.packing import primitive_of
from reachgrasp.geometry.shapes import Box, Capsule, Cylinder
from reachgrasp.robots.collision import CollisionModel
from reachgrasp.robots.kinematics import frame_poses

fcl = pytest.importorskip("fcl")


def _fcl_geom(shape):
    if isinstance(shape, Box):
        return fcl.Box(*np.asarray(shape.size, float))
    if isinstance(shape, Capsule):
        return fcl.Capsule(shape.radius, shape.length)
    if isinstance(shape, Cylinder):
        return fcl.Cylinder(shape.radius, shape.length)
    raise TypeError(type(shape))


def _exact_collides(col: CollisionModel, Q: np.ndarray) -> np.ndarray:
    """Exact verdict per configuration (fcl), over the same checked link pairs."""
    model = col.model
    F = frame_poses(model, Q)
    geoms = {}
    for g in model.link_geometry:
        geoms[g.link] = [(g.frame, g.offset @ s.pose, _fcl_geom(s),
                          s.support_radius()) for s in g.shapes]
    for i, fx in enumerate(col.fixtures):
        geoms[f"fixture:{fx.name or i}"] = [(0, fx.pose, _fcl_geom(fx), fx.support_radius())]
    req = fcl.CollisionRequest()
    out = np.zeros(len(Q), dtype=bool)
    for a, b in col.link_pairs:
        for fa, Pa, ga, ra in geoms[a]:
            for fb, Pb, gb, rb in geoms[b]:
                Ta = F[:, fa] @ Pa
                Tb = F[:, fb] @ Pb
                near = np.linalg.norm(Ta[:, :3, 3] - Tb[:, :3, 3], axis=1) <= ra + rb
                for n in np.nonzero(near & ~out)[0]:
                    oa = fcl.CollisionObject(ga, fcl.Transform(Ta[n, :3, :3], Ta[n, :3, 3]))
                    ob = fcl.CollisionObject(gb, fcl.Transform(Tb[n, :3, :3], Tb[n, :3, 3]))
                    if fcl.collide(oa, ob, req, fcl.CollisionResult()) > 0:
                        out[n] = True
    return out


@pytest.mark.parametrize("robot", ["fetch", "staubli"])
def test_no_exact_collision_is_accepted(robot, fetch, staubli, capsys):
    r = fetch if robot == "fetch" else staubli
    col = r.collision
    Q = r.model.random_configurations(10_000, np.random.default_rng(11))
    ours = col.in_collision(Q)
    exact = _exact_collides(col, Q)
    assert exact.sum() > 100  # the sample exercises real collisions
    assert not np.any(exact & ~ours), "a configuration in exact collision was accepted"
    false_reject = (ours & ~exact).sum() / max(1, (~exact).sum())
    with capsys.disabled():
        print(f"\n{robot}: exact collisions {exact.mean():.3f}, ours {ours.mean():.3f}, "
              f"false-rejection rate {false_reject:.4f} (margin {col.margin} m)")
    assert false_reject < 0.15


def test_default_configuration_is_free_and_adjacent_pairs_skipped(fetch):
    col = fetch.collision
    assert not col.in_collision(col.default_configuration())
    pairs = {frozenset(p) for p in col.link_pairs}
    assert frozenset(("shoulder_pan_link", "shoulder_lift_link")) not in pairs
    assert frozenset(("elbow_flex_link", "base_link")) in pairs
    assert frozenset(("gripper_link", "fixture:floor")) in pairs


def test_fixture_blocks_configurations(staubli):
    """A box fixture over the arm's zero pose turns that pose into a collision."""
    q0 = np.zeros(6)
    assert not staubli.collision.in_collision(q0)
    lid = Box(size=np.array([0.3, 0.3, 0.05]), pose=np.eye(4), name="lid")
    lid.pose[:3, 3] = [0, 0.02, 1.1]
    blocked = staubli.collision.with_fixtures([lid])
    assert blocked.in_collision(q0)
    assert "fixture:lid" in {n for p in blocked.colliding_pairs(q0) for n in p}


def test_mesh_primitive_stays_its_bounding_box(panda):
    """``primitive_of`` (hand legality, obstacle embedding) keeps a mesh's oriented box; the
    robot's collision model covers it with spheres (tests/robots/test_mesh_collision.py)."""
    model, col = panda
    kind, prm, pose = primitive_of(model.link_geometry[1].shapes[0])
    assert kind == BOX and np.all(prm > 0)
    Q = model.random_configurations(2000, np.random.default_rng(0))
    rate = col.in_collision(Q).mean()
    assert 0.0 < rate < 0.9
