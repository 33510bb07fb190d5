"""Exact collision of a robot's own URDF geometry with python-fcl: the judge of the covering.

Meshes are fcl BVH models of the URDF's triangles (a pair collides when their surfaces
intersect); boxes, spheres, cylinders and capsules are fcl's exact primitives. Poses from
:func:`~reachgrasp.robots.kinematics.frame_poses`, base frame, metres. Needs the optional
``python-fcl`` package (in the ``test`` extra); benchmarks and tests use it, the product
does not.

The reference pair set (:func:`reference_pairs`) is chosen independently of the covering:
links of different chain frames, minus URDF parent/child pairs, minus the SRDF's
``disable_collisions`` when the model has an SRDF, else minus the pairs in exact contact at
the default configuration; plus every moving link against each fixture.
"""

from __future__ import annotations

import numpy as np

from reachgrasp.errors import ReachgraspError
from reachgrasp.geometry.shapes import Box, Capsule, Cylinder, Mesh, Shape, Sphere
from reachgrasp.robots.kinematics import configurations, frame_poses
from reachgrasp.robots.model import RobotModel

__all__ = ["ExactChecker", "reference_pairs"]


def _fcl():
    try:
        import fcl
    except ImportError:  # pragma: no cover - the test extra installs it
        raise ReachgraspError("the exact mesh check needs python-fcl "
                              "(pip install python-fcl)") from None
    return fcl


def _geometry(shape: Shape):
    """(fcl geometry, centre (3,) of a bounding sphere in the shape frame, its radius)."""
    fcl = _fcl()
    if isinstance(shape, Box):
        h = 0.5 * np.asarray(shape.size, float)
        return fcl.Box(*(2 * h)), np.zeros(3), float(np.linalg.norm(h))
    if isinstance(shape, Sphere):
        return fcl.Sphere(float(shape.radius)), np.zeros(3), float(shape.radius)
    if isinstance(shape, Capsule):
        return (fcl.Capsule(float(shape.radius), float(shape.length)), np.zeros(3),
                float(shape.radius + 0.5 * shape.length))
    if isinstance(shape, Cylinder):
        return (fcl.Cylinder(float(shape.radius), float(shape.length)), np.zeros(3),
                float(np.hypot(shape.radius, 0.5 * shape.length)))
    if isinstance(shape, Mesh):
        V = np.asarray(shape.mesh.vertices, float)
        Fc = np.asarray(shape.mesh.faces, np.int32)
        m = fcl.BVHModel()
        m.beginModel(len(V), len(Fc))
        m.addSubModel(V, Fc)
        m.endModel()
        c = 0.5 * (V.min(axis=0) + V.max(axis=0))
        return m, c, float(np.linalg.norm(V - c, axis=1).max())
    raise TypeError(f"unsupported shape {type(shape).__name__}")


class _Part:
    def __init__(self, owner: str, frame: int, pose: np.ndarray, shape: Shape) -> None:
        self.owner = owner
        self.frame = frame
        self.pose = pose  # shape pose in its chain frame (fixtures: base frame)
        self.geom, c, self.radius = _geometry(shape)
        self.centre = pose[:3, :3] @ c + pose[:3, 3]


class ExactChecker:
    """Exact (fcl) collision verdicts over a set of link pairs.

    ``pairs``: (link, link) or (link, ``"fixture:NAME"``) names; default
    :func:`reference_pairs`.
    """

    def __init__(self, model: RobotModel, fixtures: list[Shape] | None = None,
                 pairs: list[tuple[str, str]] | None = None) -> None:
        self.model = model
        self.fixtures = list(fixtures or [])
        self.parts: dict[str, list[_Part]] = {}
        for g in model.link_geometry:
            for s in g.shapes:
                self.parts.setdefault(g.link, []).append(
                    _Part(g.link, g.frame, g.offset @ s.pose, s))
        for i, fx in enumerate(self.fixtures):
            name = f"fixture:{fx.name or i}"
            self.parts[name] = [_Part(name, 0, np.asarray(fx.pose, float), fx)]
        self.pairs = list(pairs) if pairs is not None else reference_pairs(
            model, self.fixtures, checker=self)

    def in_collision(self, q, pairs: list[tuple[str, str]] | None = None
                     ) -> np.ndarray | bool:
        """Boolean ``(N,)`` (scalar for one configuration): any pair's geometry intersects."""
        fcl = _fcl()
        Q, single = configurations(self.model, q)
        Fr = frame_poses(self.model, Q).reshape(len(Q), -1, 4, 4)
        out = np.zeros(len(Q), dtype=bool)
        req = fcl.CollisionRequest()
        for a, b in (self.pairs if pairs is None else pairs):
            for pa in self.parts.get(a, []):
                for pb in self.parts.get(b, []):
                    Ta = Fr[:, pa.frame] @ pa.pose
                    Tb = Fr[:, pb.frame] @ pb.pose
                    ca = Fr[:, pa.frame, :3, :3] @ pa.centre + Fr[:, pa.frame, :3, 3]
                    cb = Fr[:, pb.frame, :3, :3] @ pb.centre + Fr[:, pb.frame, :3, 3]
                    near = np.linalg.norm(ca - cb, axis=1) <= pa.radius + pb.radius
                    for n in np.flatnonzero(near & ~out):
                        oa = fcl.CollisionObject(pa.geom, fcl.Transform(Ta[n, :3, :3],
                                                                        Ta[n, :3, 3]))
                        ob = fcl.CollisionObject(pb.geom, fcl.Transform(Tb[n, :3, :3],
                                                                        Tb[n, :3, 3]))
                        if fcl.collide(oa, ob, req, fcl.CollisionResult()) > 0:
                            out[n] = True
        return bool(out[0]) if single else out


def _candidates(model: RobotModel, fixtures: list[Shape]) -> list[tuple[str, str]]:
    frame = {g.link: g.frame for g in model.link_geometry}
    adjacent = {frozenset((j.parent, j.child)) for j in model._robot.joints}
    links = list(dict.fromkeys(g.link for g in model.link_geometry))
    pairs = [(a, b) for i, a in enumerate(links) for b in links[i + 1:]
             if frame[a] != frame[b] and frozenset((a, b)) not in adjacent
             and frozenset((a, b)) not in model.disabled_pairs]
    for i, fx in enumerate(fixtures):
        pairs += [(a, f"fixture:{fx.name or i}") for a in links if frame[a] != 0]
    return pairs


def reference_pairs(model: RobotModel, fixtures: list[Shape] | None = None,
                    checker: ExactChecker | None = None) -> list[tuple[str, str]]:
    """The checked pairs, decided on the exact geometry (see the module docstring)."""
    fixtures = list(fixtures or [])
    pairs = _candidates(model, fixtures)
    if model.srdf_given:
        return pairs
    chk = checker if checker is not None else ExactChecker(model, fixtures, pairs=[])
    q0 = np.clip(np.zeros(model.dof), model.lower, model.upper)
    return [p for p in pairs if p[1].startswith("fixture:")
            or not chk.in_collision(q0, pairs=[p])]
