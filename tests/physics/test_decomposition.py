"""Convex decomposition of object meshes and its on-disk cache."""

from __future__ import annotations

import numpy as np
import pytest
import trimesh

from reachgrasp.physics import decomposition as dec
from reachgrasp.physics.params import DecompositionParams

FAST = DecompositionParams(resolution=20000, max_hulls=8)


@pytest.fixture
def cache(tmp_path, monkeypatch):
    monkeypatch.setenv("REACHGRASP_CACHE", str(tmp_path))
    monkeypatch.setattr(dec, "_MEMO", {})
    return tmp_path / "physics"


def inside_hull(v: np.ndarray, f: np.ndarray, p: np.ndarray) -> np.ndarray:
    """Points ``p (n, 3)`` inside the convex polytope of vertices ``v`` (face planes)."""
    m = trimesh.Trimesh(v, f, process=False)
    n = m.face_normals
    d = np.einsum("fj,fj->f", n, m.triangles[:, 0])
    return np.all(p @ n.T <= d + 1e-9, axis=1)


def test_a_convex_mesh_is_its_own_hull(cache):
    mesh = trimesh.creation.cylinder(radius=0.03, height=0.1, sections=32)
    cp = dec.convex_parts(mesh, FAST)
    assert cp.method == "hull" and len(cp) == 1 and cp.fill == pytest.approx(1.0)
    assert cp.meshes()[0].volume == pytest.approx(mesh.volume, rel=1e-6)


def test_a_ring_is_split_and_keeps_its_hole(cache, capsys):
    ring = trimesh.creation.annulus(r_min=0.02, r_max=0.04, height=0.03)
    cp = dec.convex_parts(ring, FAST)
    assert cp.method == "vhacd" and cp.fill < 0.9 and len(cp) >= 3
    # a decomposition that is computed says so when it starts and when it ends (issue 27)
    err = capsys.readouterr().err.splitlines()
    assert len(err) == 2 and "decomposing the object mesh" in err[0]
    assert f"decomposed into {len(cp)} convex parts" in err[1]
    dec._MEMO.clear()
    dec.convex_parts(ring, FAST)  # from the disk cache: silent
    assert capsys.readouterr().err == ""
    centre = np.zeros((1, 3))
    assert not any(inside_hull(v, f, centre)[0] for v, f in zip(cp.vertices, cp.faces, strict=True))
    # points of the solid ring are covered by the parts
    rng = np.random.default_rng(0)
    r = rng.uniform(0.022, 0.038, 200)
    t = rng.uniform(0, 2 * np.pi, 200)
    pts = np.stack([r * np.cos(t), r * np.sin(t), rng.uniform(-0.013, 0.013, 200)], axis=1)
    covered = np.zeros(len(pts), bool)
    for v, f in zip(cp.vertices, cp.faces, strict=True):
        covered |= inside_hull(v, f, pts)
    assert covered.mean() > 0.95


def test_cache_file_is_reused_and_keyed_by_mesh_and_parameters(cache, monkeypatch):
    mesh = trimesh.creation.box(extents=[0.1, 0.05, 0.02])
    cp = dec.convex_parts(mesh, FAST)
    files = list(cache.glob("decomp-*.npz"))
    assert [f.name for f in files] == [f"decomp-{cp.key}.npz"]
    assert not list(cache.glob("*.tmp"))
    monkeypatch.setattr(dec, "_MEMO", {})
    monkeypatch.setattr(dec, "_compute", lambda *a: pytest.fail("recomputed"))
    again = dec.convex_parts(mesh, FAST)
    assert again.method == cp.method and np.array_equal(again.vertices[0], cp.vertices[0])
    other = dec.mesh_key(mesh, DecompositionParams(max_hulls=4))
    moved = mesh.copy()
    moved.apply_translation([0.001, 0, 0])
    assert len({cp.key, other, dec.mesh_key(moved, FAST)}) == 3


def test_a_corrupt_cache_file_is_recomputed(cache, monkeypatch):
    mesh = trimesh.creation.icosphere(subdivisions=1, radius=0.05)
    cp = dec.convex_parts(mesh, FAST)
    path = cache / f"decomp-{cp.key}.npz"
    path.write_bytes(b"not a zip")
    monkeypatch.setattr(dec, "_MEMO", {})
    again = dec.convex_parts(mesh, FAST)
    assert again.method == "hull" and np.allclose(again.vertices[0], cp.vertices[0])
