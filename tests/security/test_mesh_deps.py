"""Meshes with holes or NaN vertices, as objects and as obstacles: trimesh's networkx
(hole filling) and rtree (signed distance) are declared, and the results are finite."""

from __future__ import annotations

import importlib.metadata
import re
import warnings

import numpy as np
import pytest
import trimesh

from reachgrasp.errors import MeshError
from reachgrasp.geometry.shapes import Mesh


def test_trimesh_s_optional_modules_are_declared():
    reqs = importlib.metadata.requires("reachgrasp") or []
    names = {re.split(r"[<>=;\[ ]", r, maxsplit=1)[0].lower() for r in reqs
             if "extra ==" not in r}
    assert {"networkx", "rtree", "trimesh"} <= names
    import networkx  # noqa: F401
    import rtree  # noqa: F401


@pytest.fixture(scope="module")
def meshes(tmp_path_factory):
    d = tmp_path_factory.mktemp("meshes")
    box = trimesh.creation.box((0.05, 0.06, 0.1))
    holey = trimesh.Trimesh(box.vertices.copy(), box.faces[:-2].copy(), process=False)
    holey.export(d / "holey.stl")
    v = box.vertices.copy()
    v[0] = np.nan
    trimesh.Trimesh(v, box.faces.copy(), process=False).export(d / "nan.stl")
    v = box.vertices.copy()
    v[:] = np.nan
    trimesh.Trimesh(v, box.faces.copy(), process=False).export(d / "all_nan.stl")
    return d


@pytest.mark.parametrize("name", ["holey.stl", "nan.stl"])
def test_a_mesh_obstacle_with_a_hole_or_a_nan_vertex(meshes, name):
    s = Mesh(pose=np.eye(4), name="m", path=str(meshes / name))
    pts = np.array([[0.0, 0.0, 0.0], [0.2, 0.0, 0.0], [0.0, 0.0, 0.3]])
    d = s.signed_distance(pts)
    assert np.all(np.isfinite(d)) and d[1] > 0.1 and d[2] > 0.2


@pytest.mark.parametrize("name", ["holey.stl", "nan.stl"])
def test_an_object_with_a_hole_or_a_nan_vertex(meshes, name, monkeypatch, tmp_path):
    from reachgrasp.grasping import objects

    monkeypatch.setenv("REACHGRASP_CACHE", str(tmp_path))  # built here, not from the store
    objects._load_cached.cache_clear()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        o = objects.load_object(str(meshes / name))
    assert np.all(np.isfinite(o.vertices)) and np.all(np.isfinite(o.bounds))
    assert 0.04 < o.max_radius < 0.1
    objects._load_cached.cache_clear()


def test_a_mesh_of_only_nan_vertices_is_one_line(meshes, monkeypatch, tmp_path):
    from reachgrasp.grasping import objects

    monkeypatch.setenv("REACHGRASP_CACHE", str(tmp_path))
    objects._load_cached.cache_clear()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        with pytest.raises(MeshError) as e:
            objects.load_object(str(meshes / "all_nan.stl"))
    assert "\n" not in str(e.value)
    with pytest.raises(MeshError):
        Mesh(pose=np.eye(4), name="m", path=str(meshes / "all_nan.stl")).signed_distance(
            np.zeros((1, 3)))
