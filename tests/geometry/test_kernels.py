"""The one distance kernel of the primitives, against an independent reference: trimesh's
triangulated primitive (closest surface point and inside test)."""

from __future__ import annotations

import numpy as np
import pytest
import trimesh
from hypothesis import given, settings
from hypothesis import strategies as st

from reachgrasp.geometry.kernels import ShapeCode, local_sdf, posed_sdf
from reachgrasp.geometry.packing import pack_shapes, primitive_of
from reachgrasp.geometry.shapes import Box, Capsule, Cylinder, Sphere
from reachgrasp.transforms import invert, pose_from_xyz_rpy

dims = st.floats(0.02, 0.3)


def _shape(kind: str, a: float, b: float, c: float, pose: np.ndarray):
    if kind == "box":
        return Box(pose=pose, size=np.array([a, b, c])), trimesh.creation.box(extents=[a, b, c])
    if kind == "sphere":
        return Sphere(pose=pose, radius=a), trimesh.creation.icosphere(5, radius=a)
    if kind == "cylinder":
        return (Cylinder(pose=pose, radius=a, length=b),
                trimesh.creation.cylinder(radius=a, height=b, sections=256))
    return (Capsule(pose=pose, radius=a, length=b),
            trimesh.creation.capsule(height=b, radius=a, count=[96, 96]))


@settings(max_examples=25, deadline=None)
@given(st.sampled_from(["box", "sphere", "cylinder", "capsule"]), dims, dims, dims,
       st.tuples(*[st.floats(-3.0, 3.0)] * 6), st.integers(0, 10_000))
def test_kernel_matches_the_triangulated_shape(kind, a, b, c, xyzrpy, seed):
    pose = pose_from_xyz_rpy(np.array(xyzrpy[:3]) * 0.1, np.array(xyzrpy[3:]))
    shape, mesh = _shape(kind, a, b, c, pose)
    mesh.apply_transform(pose)
    rng = np.random.default_rng(seed)
    P = pose[:3, 3] + rng.uniform(-0.4, 0.4, (200, 3))
    d = shape.signed_distance(P)
    closest = np.linalg.norm(P - mesh.nearest.on_surface(P)[0], axis=1)
    inside = mesh.contains(P)
    # the facetted reference lies within 0.1% of the size from the true surface
    tol = 1e-3 * max(a, b, c) if kind != "box" else 1e-9
    far = np.abs(closest) > 2 * tol
    assert np.all((d < 0)[far] == inside[far])
    assert np.allclose(np.abs(d), closest, atol=tol)


def test_posed_and_local_kernels_and_the_shape_agree():
    rng = np.random.default_rng(1)
    shapes = [Box(pose=pose_from_xyz_rpy([0.1, 0, 0.2], [0.3, -0.2, 1.0]),
                  size=np.array([0.2, 0.1, 0.05])),
              Sphere(pose=pose_from_xyz_rpy([0, 0.1, 0], [0, 0, 0]), radius=0.07),
              Cylinder(pose=pose_from_xyz_rpy([0, 0, 0.1], [1.0, 0, 0]), radius=0.04, length=0.3),
              Capsule(pose=pose_from_xyz_rpy([-0.1, 0, 0], [0, 0.5, 0]), radius=0.03, length=0.2)]
    packed = pack_shapes(shapes)
    assert list(packed.kind) == [ShapeCode.BOX, ShapeCode.SPHERE, ShapeCode.CYLINDER,
                                 ShapeCode.CAPSULE]
    P = rng.uniform(-0.3, 0.4, size=(100, 3))
    for k, s in enumerate(shapes):
        ref = s.signed_distance(P)
        posed = np.array([posed_sdf(packed.kind[k], packed.inv[k], packed.params[k], *p)
                          for p in P])
        kind, prm, pose = primitive_of(s)
        loc = (P - pose[:3, 3]) @ pose[:3, :3]
        local = np.array([local_sdf(kind, prm, *p) for p in loc])
        np.testing.assert_allclose(posed, ref, atol=1e-12)
        np.testing.assert_allclose(local, ref, atol=1e-12)
        np.testing.assert_allclose(packed.inv[k], invert(s.pose), atol=1e-15)


def test_mesh_primitive_is_a_tight_oriented_box():
    from reachgrasp.geometry.packing import primitive_bounds, primitive_distance
    from reachgrasp.geometry.shapes import Mesh

    slab = trimesh.creation.box(extents=[0.3, 0.02, 0.1])
    R = pose_from_xyz_rpy(np.zeros(3), np.array([0.2, -0.1, 0.7]))
    slab.apply_transform(R)
    pose = pose_from_xyz_rpy(np.array([0.5, 0.1, 0.3]), np.array([0.0, 0.3, 0.0]))
    m = Mesh.from_trimesh(slab, pose=pose)
    kind, prm, _ = primitive_of(m)
    assert kind == ShapeCode.BOX
    np.testing.assert_allclose(np.sort(2 * prm), [0.02, 0.1, 0.3], atol=1e-6)
    world = slab.copy()
    world.apply_transform(pose)
    lo, hi = primitive_bounds(m)
    assert np.all(world.vertices >= lo - 1e-9) and np.all(world.vertices <= hi + 1e-9)
    # every vertex lies on the box (distance ~0), the centre deep inside
    np.testing.assert_allclose(primitive_distance(m, world.vertices), 0.0, atol=1e-6)
    assert primitive_distance(m, pose[:3, 3][None])[0] == pytest.approx(-0.01, abs=1e-6)


@settings(max_examples=25, deadline=None)
@given(st.sampled_from(["box", "sphere", "cylinder", "capsule"]), dims, dims, dims,
       st.tuples(*[st.floats(-3.0, 3.0)] * 6))
def test_bounding_sphere_holds_the_triangulated_shape(kind, a, b, c, xyzrpy):
    """The legality kernel skips an obstacle whose bounding sphere misses a link's: every
    vertex of the posed triangulated shape (an independent reference) lies inside it, and
    no point outside the sphere is closer to the shape than its distance to the sphere."""
    from reachgrasp.geometry.packing import bounding_spheres

    pose = pose_from_xyz_rpy(np.array(xyzrpy[:3]) * 0.1, np.array(xyzrpy[3:]))
    shape, mesh = _shape(kind, a, b, c, pose)
    mesh.apply_transform(pose)
    (cx, cy, cz, r), = bounding_spheres(pack_shapes([shape]))
    centre = np.array([cx, cy, cz])
    assert np.all(np.linalg.norm(mesh.vertices - centre, axis=1) <= r)
    rng = np.random.default_rng(0)
    u = rng.normal(size=(200, 3))
    P = centre + u / np.linalg.norm(u, axis=1)[:, None] * (r + rng.uniform(0, 0.3, (200, 1)))
    assert np.all(shape.signed_distance(P) >= np.linalg.norm(P - centre, axis=1) - r)
