"""Mesh covering spheres contain the whole mesh surface (not only its vertices)."""

from __future__ import annotations

import os

import numpy as np
import pytest
import trimesh
from hypothesis import given, settings
from hypothesis import strategies as st

from reachgrasp.geometry.mesh_covering import (
    MESH_COVERING_VERSION,
    cached_covering,
    mesh_covering_spheres,
)


def _outside(points, c, r):
    """Largest distance (m) of ``points`` outside the union of the spheres."""
    return float((np.linalg.norm(points[:, None] - c[None], axis=2) - r[None]).min(axis=1).max())


@pytest.fixture(scope="module")
def panda_link():
    pybullet_data = pytest.importorskip("pybullet_data")
    path = os.path.join(pybullet_data.getDataPath(), "franka_panda", "meshes", "collision",
                        "link3.obj")
    mesh = trimesh.load(path, force="mesh")
    c, r, (bp, bh) = mesh_covering_spheres(mesh.vertices, mesh.faces, 12, with_boxes=True)
    return mesh, c, r, bp, bh


@settings(max_examples=200, deadline=None)
@given(st.data())
def test_every_surface_point_of_a_robot_mesh_is_covered(panda_link, data):
    mesh, c, r, bp, bh = panda_link
    t = data.draw(st.integers(0, len(mesh.faces) - 1))
    a, b = data.draw(st.floats(0, 1)), data.draw(st.floats(0, 1))
    if a + b > 1:  # reflect into the triangle
        a, b = 1 - a, 1 - b
    tri = mesh.vertices[mesh.faces[t]]
    p = tri[0] + a * (tri[1] - tri[0]) + b * (tri[2] - tri[0])
    assert _outside(p[None], c, r) <= 0.0
    # and inside one of the boxes (the elements that stand in for the spheres)
    local = np.einsum("kji,kj->ki", bp[:, :3, :3], p[None] - bp[:, :3, 3])
    assert np.any(np.all(np.abs(local) <= bh, axis=1))


@settings(max_examples=4, deadline=None)
@given(st.sampled_from(["box", "capsule", "cylinder", "sphere"]),
       st.tuples(*[st.floats(0.02, 0.3)] * 3), st.integers(0, 10_000))
def test_covering_contains_random_solids(kind, dims, seed):
    rng = np.random.default_rng(seed)
    if kind == "box":
        mesh = trimesh.creation.box(extents=dims)
    elif kind == "capsule":
        mesh = trimesh.creation.capsule(height=dims[0], radius=0.5 * dims[1])
    elif kind == "cylinder":
        mesh = trimesh.creation.cylinder(radius=0.5 * dims[0], height=dims[1], sections=24)
    else:
        mesh = trimesh.creation.icosphere(subdivisions=2, radius=0.5 * dims[0])
    mesh.vertices += rng.normal(0, 0.002, mesh.vertices.shape)  # not a clean primitive
    mesh.apply_transform(trimesh.transformations.random_rotation_matrix(rng.random(3)))
    c, r = mesh_covering_spheres(mesh.vertices, mesh.faces, 8,
                                 max_edge=float(np.ptp(mesh.vertices, axis=0).max()) / 12)
    pts, _ = trimesh.sample.sample_surface(mesh, 3000, seed=seed)
    assert len(c) <= 8
    assert _outside(np.vstack([pts, mesh.vertices]), c, r) <= 0.0
    # no sphere much larger than one bounding sphere of the whole mesh
    assert r.max() < 1.25 * np.linalg.norm(mesh.vertices - mesh.vertices.mean(0), axis=1).max()


def test_cache_returns_the_computed_spheres(tmp_path, monkeypatch):
    monkeypatch.setenv("REACHGRASP_CACHE", str(tmp_path))
    mesh = trimesh.creation.box(extents=(0.2, 0.05, 0.05))
    first = cached_covering(mesh.vertices, mesh.faces, 6)
    files = list((tmp_path / "coverings").glob("*.npz"))
    assert len(files) == 1
    with np.load(files[0]) as z:
        assert int(z["version"]) == MESH_COVERING_VERSION
    again = cached_covering(mesh.vertices, mesh.faces, 6)
    for a, b in zip(first, again, strict=True):
        np.testing.assert_array_equal(a, b)
    whole = files[0].read_bytes()
    for damaged in (b"garbage", whole[: len(whole) // 2]):  # recomputed, not trusted
        files[0].write_bytes(damaged)
        np.testing.assert_allclose(cached_covering(mesh.vertices, mesh.faces, 6)[0], first[0])


def _naive_greedy(member, limit):
    """Plain greedy set cover, gains recounted at every step (the reference)."""
    left = np.ones(member.shape[1], dtype=bool)
    chosen = []
    while left.any():
        gain = (member & left[None]).sum(axis=1)
        if len(chosen) >= limit or gain.max() == 0:
            return None
        j = int(np.argmax(gain))
        chosen.append(j)
        left &= ~member[j]
    return chosen


@settings(max_examples=60, deadline=None)
@given(st.integers(1, 12), st.integers(1, 40), st.integers(1, 6), st.integers(0, 10_000))
def test_incremental_greedy_is_the_plain_greedy(n_balls, n_vertices, limit, seed):
    from reachgrasp.geometry.mesh_covering import _greedy, _smallest_tol

    rng = np.random.default_rng(seed)
    excess = rng.uniform(-0.05, 0.1, (n_balls, n_vertices)).astype(np.float32)
    tol = float(rng.uniform(0.0, 0.05))
    got = _greedy(excess, tol, limit)
    assert got == _naive_greedy(excess <= tol, limit)
    if got is not None:
        assert len(got) <= limit and (excess[got] <= tol).any(axis=0).all()
    tol2, cover = _smallest_tol(excess, 0.01, n_balls)  # n_balls always suffice eventually
    assert len(cover) <= n_balls and (excess[cover] <= tol2).any(axis=0).all()
