"""Mesh-faithful collision: judged by python-fcl on the URDF's own meshes, never by our model.

Also the self-collision pair filter (SRDF when given, the zero-pose rule otherwise) and the
bundled primitive robots left as they were (hash, verdicts).
"""

from __future__ import annotations

import numpy as np
import pytest

from reachgrasp.geometry.kernels import BOX, SPHERE, local_sdf_batch
from reachgrasp.geometry.shapes import Mesh
from reachgrasp.robots.collision import CollisionModel
from reachgrasp.robots.model import RobotModel
from reachgrasp.transforms import invert

pytest.importorskip("fcl")
from reachgrasp.robots.mesh_reference import ExactChecker  # noqa: E402


def test_no_exact_mesh_collision_is_accepted_on_panda(panda, capsys):
    model, col = panda
    Q = model.random_configurations(300, np.random.default_rng(3))
    exact = ExactChecker(model, pairs=col.link_pairs).in_collision(Q)
    ours = col.in_collision(Q)
    assert exact.sum() >= 5  # the sample holds real mesh collisions
    assert not np.any(exact & ~ours), "a configuration in exact mesh collision was accepted"
    with capsys.disabled():
        fr = (ours & ~exact).sum() / max(1, (~exact).sum())
        print(f"\npanda: exact {exact.mean():.3f}, false rejections {fr:.3f}")


def _inside_elements(col, link, P):
    """Which points ``P`` (chain frame) lie inside one of ``link``'s collision elements."""
    inside = np.zeros(len(P), dtype=bool)
    for e in [i for i, o in enumerate(col.e.owner) if o == link]:
        inv = invert(col.e.pose[e])
        local = np.ascontiguousarray(P @ inv[:3, :3].T + inv[:3, 3])
        d = np.empty(len(P))
        local_sdf_batch(int(col.e.kind[e]), col.e.params[e], local, d)
        inside |= d <= 0
    return inside


def test_mesh_links_are_covered_tighter_than_by_their_box(panda):
    model, col = panda
    fractions = {}
    for g in model.link_geometry:
        shape = g.shapes[0]
        assert isinstance(shape, Mesh)
        mine = [i for i, o in enumerate(col.e.owner) if o == g.link]
        assert len(mine) > 1 and set(col.e.kind[mine]) <= {SPHERE, BOX}
        # points of the link's oriented bounding box (chain frame): a part lies outside
        # every element, which the former rule (the box itself) counted as the link
        obb = shape.mesh.bounding_box_oriented.primitive
        T = g.offset @ shape.pose @ obb.transform
        u = np.random.default_rng(0).uniform(-0.5, 0.5, (3000, 3)) * obb.extents
        fractions[g.link] = _inside_elements(col, g.link, u @ T[:3, :3].T + T[:3, 3]).mean()
    assert len(fractions) >= 8
    assert max(fractions.values()) < 0.95, fractions
    assert np.mean(list(fractions.values())) < 0.85, fractions
    legacy = CollisionModel(model, margin=0.01, mesh_spheres=0)
    assert set(legacy.e.kind[[i for i, o in enumerate(legacy.e.owner)
                              if o == "panda_link3"]]) == {BOX}


def _srdf(tmp_path, pairs):
    body = "".join(f'<disable_collisions link1="{a}" link2="{b}" reason="test"/>'
                   for a, b in pairs)
    p = tmp_path / "panda.srdf"
    p.write_text(f'<robot name="panda">{body}</robot>')
    return p


def test_srdf_decides_the_pairs_instead_of_the_zero_pose_rule(panda, panda_path, tmp_path):
    _, col = panda
    assert col.default_disabled, "the Panda's hand touches link 5/6/7 at the zero pose"
    touching = sorted(tuple(sorted(p)) for p in col.default_disabled)
    chosen = [touching[0], ("panda_link0", "panda_link4")]
    model = RobotModel.from_urdf(panda_path, base="panda_link0", tip="panda_hand",
                                 name="panda", srdf=_srdf(tmp_path, chosen))
    with_srdf = CollisionModel(model, margin=0.01)
    pairs = {frozenset(p) for p in with_srdf.link_pairs}
    assert not with_srdf.default_disabled
    for p in chosen:  # the SRDF's pairs are off
        assert frozenset(p) not in pairs
    for p in touching[1:]:  # pairs touching at zero pose stay on unless the SRDF says so
        assert frozenset(p) in pairs
    assert with_srdf.in_collision(with_srdf.default_configuration())


def test_broad_phase_gives_the_all_pairs_verdict(fetch, panda):
    """The kernel's bounding-sphere cull changes no verdict: compare with every pair
    evaluated without it (the diagnostic path), bundled primitive Fetch and mesh Panda."""
    for model, col in ((fetch.model, fetch.collision), panda):
        Q = model.random_configurations(30, np.random.default_rng(5))
        fast = col.in_collision(Q)
        slow = np.array([bool(col.colliding_pairs(q)) for q in Q])
        np.testing.assert_array_equal(fast, slow)
        assert 0 < fast.sum() < len(Q)


def test_bundled_primitive_robots_keep_their_hash(fetch, staubli, panda):
    # the shared map cache is keyed by these; meshes add the covering version to theirs
    assert fetch.model.model_hash.startswith("bad03f9682cb")
    assert staubli.model.model_hash.startswith("771718e53d3d")
    model, _ = panda
    assert model.srdf_given is False and fetch.model.srdf_given is True
