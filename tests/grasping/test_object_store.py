"""The on-disk object store: a stored object equals a fresh build, and is rebuilt when its
file changes or its entry is damaged."""

import os
import subprocess
import sys
import warnings

import numpy as np
import pytest
import trimesh

from reachgrasp.grasping import objects
from reachgrasp.grasping.object_store import entry_key
from reachgrasp.grasping.objects import load_object


@pytest.fixture
def store(tmp_path, monkeypatch):
    """An empty store in ``tmp_path``; the in-process cache of loaded objects cleared."""
    monkeypatch.setenv("REACHGRASP_CACHE", str(tmp_path / "cache"))
    objects._load_cached.cache_clear()
    yield tmp_path / "cache" / "objects"
    objects._load_cached.cache_clear()


def _fresh(spec, material="plastic"):
    objects._load_cached.cache_clear()
    return load_object(spec, material=material)


def _assert_same(a, b):
    for name in ("vertices", "faces", "center_of_mass", "bounds", "surface_samples"):
        x, y = np.asarray(getattr(a, name)), np.asarray(getattr(b, name))
        assert x.tobytes() == y.tobytes(), name
    for x, y in zip(a.obb, b.obb, strict=True):
        assert x.tobytes() == y.tobytes()
    ga, gb = a.distance_grid, b.distance_grid
    assert ga.lo.tobytes() == gb.lo.tobytes() and ga.pitch == gb.pitch
    assert ga.values.tobytes() == gb.values.tobytes() and ga.grad.tobytes() == gb.grad.tobytes()
    assert (a.name, a.max_radius, a.surface, a.spec) == (b.name, b.max_radius, b.surface, b.spec)


@pytest.mark.parametrize("spec", ["cylinder:0.03:0.12", "mug"])
def test_stored_object_equals_a_fresh_build(store, spec):
    built = _fresh(spec)
    assert len(list(store.glob("*.npz"))) == 1
    stored = _fresh(spec, material="rubber")
    assert stored is not built and stored._mesh is None  # from the store: no trimesh yet
    _assert_same(built, stored)
    assert stored.material == "rubber"
    # the trimesh made from the stored arrays is the built one
    assert stored.mesh.volume == pytest.approx(built.mesh.volume, rel=1e-12)


def test_mesh_file_change_is_a_new_entry(store, tmp_path):
    path = tmp_path / "ball.stl"
    trimesh.creation.icosphere(subdivisions=2, radius=0.04).export(path)
    a = _fresh(str(path))
    trimesh.creation.icosphere(subdivisions=2, radius=0.05).export(path)
    b = _fresh(str(path))
    assert len(list(store.glob("*.npz"))) == 2
    assert b.max_radius > a.max_radius + 0.009
    _assert_same(b, _fresh(str(path)))


def test_damaged_or_foreign_entry_is_rebuilt(store):
    spec = "box:0.05:0.06:0.07"
    good = _fresh(spec)
    (entry,) = store.glob("*.npz")
    data = entry.read_bytes()
    entry.write_bytes(data[: len(data) // 2])  # truncated
    _assert_same(good, _fresh(spec))
    assert entry.read_bytes() == data  # replaced by a whole entry
    other = _fresh("box:0.05:0.06:0.08")
    key = entry_key(spec, 0.003, 0.06, None)
    os.replace(store / f"{entry_key('box:0.05:0.06:0.08', 0.003, 0.06, None)}.npz",
               store / f"{key}.npz")  # another object's entry under this key
    again = _fresh(spec)
    _assert_same(good, again)
    assert again.bounds[1, 2] != other.bounds[1, 2]


def test_build_warnings_are_given_again_from_the_store(store, tmp_path):
    m = trimesh.creation.icosphere(subdivisions=2, radius=0.05)
    m.update_faces(np.arange(len(m.faces)) > 30)
    path = tmp_path / "holey.ply"
    m.export(path)
    for _ in range(2):
        with warnings.catch_warnings(record=True) as w:
            warnings.simplefilter("always")
            _fresh(str(path))
        assert any("watertight" in str(x.message) for x in w)


def test_a_stored_object_plans_a_scene_without_trimesh(store):
    _fresh("cylinder:0.0375:0.25")
    code = ("import sys; from reachgrasp.grasping.objects import load_object; "
            "o = load_object('cylinder:0.0375:0.25'); o.shape(); o.surface_samples; "
            "print('trimesh' in sys.modules)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         env={**os.environ}, check=True)
    assert out.stdout.strip() == "False"
