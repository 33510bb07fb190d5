"""MJCF text generated from our data: option block, primitive geoms, the object, static shapes.

Frames: every ``T`` is a 4x4 pose (metres) of a body or geom in its parent frame; MuJoCo
quaternions are written (w, x, y, z). Collision groups (``contype``/``conaffinity``): the hand
and arm collide with the object and static geoms but not with themselves; the object collides
with everything; static geoms (table, fixtures, obstacles) only with moving geoms. Contact
parameters live in four default classes (``hand``, ``arm``, ``object``, ``static``); the hand's
class carries the chosen :class:`~reachgrasp.physics.params.ContactModel` (higher priority,
so hand-object contacts use it), the static class the support friction.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from reachgrasp.errors import ModelError
from reachgrasp.geometry.shapes import Box, Capsule, Cylinder, Mesh, Shape, Sphere
from reachgrasp.physics.decomposition import ConvexParts
from reachgrasp.physics.params import ContactModel, PhysicsParams
from reachgrasp.transforms import matrix_to_quat

__all__ = ["MJCF", "fmt", "pose_attrs", "object_mass_properties", "shape_volume"]


def fmt(values) -> str:
    """Space-separated numbers (9 significant digits)."""
    return " ".join(f"{float(v):.9g}" for v in np.ravel(values))


def pose_attrs(T: np.ndarray) -> str:
    """``pos``/``quat`` attributes of a 4x4 pose."""
    T = np.asarray(T, float)
    x, y, z, w = matrix_to_quat(T[:3, :3])
    return f'pos="{fmt(T[:3, 3])}" quat="{fmt([w, x, y, z])}"'


def shape_volume(s: Shape) -> float:
    """Volume (m^3) of a primitive (a mesh: its convex hull)."""
    if isinstance(s, Box):
        return float(np.prod(s.size))
    if isinstance(s, Sphere):
        return 4 / 3 * np.pi * s.radius**3
    if isinstance(s, Capsule):
        return np.pi * s.radius**2 * s.length + 4 / 3 * np.pi * s.radius**3
    if isinstance(s, Cylinder):
        return np.pi * s.radius**2 * s.length
    if isinstance(s, Mesh):
        return float(s.mesh.convex_hull.volume)
    raise ModelError(f"unsupported shape {type(s).__name__}")


def object_mass_properties(obj, parts: ConvexParts, p: PhysicsParams):
    """Mass (kg), centre of mass (3,) and inertia about it (3, 3) in the object frame.

    Density rule of ``p.object`` over the mesh (watertight) or the summed convex parts.
    """
    import trimesh

    mesh = obj.mesh
    if not (mesh.is_watertight and mesh.volume > 0):
        mesh = trimesh.util.concatenate(parts.meshes())
    vol = float(abs(mesh.volume))
    mass = p.object.mass_kg if p.object.mass_kg is not None else p.object.density * vol
    mass = max(float(mass), p.object.min_mass_kg)
    inertia = np.asarray(mesh.moment_inertia, float) * (mass / max(float(mesh.mass), 1e-12))
    # trimesh's mesh.mass uses its density (1 by default): scale to our mass
    com = np.asarray(obj.center_of_mass, float)
    return mass, com, 0.5 * (inertia + inertia.T)


@dataclass
class MJCF:
    """An MJCF document under construction; :meth:`xml` renders it."""

    params: PhysicsParams
    contact: ContactModel
    assets: list[str] = field(default_factory=list)
    world: list[str] = field(default_factory=list)
    actuators: list[str] = field(default_factory=list)
    equality: list[str] = field(default_factory=list)
    mesh_count: int = 0

    # ------------------------------------------------------------------ geoms
    def mesh_asset(self, vertices: np.ndarray, prefix: str) -> str:
        name = f"{prefix}_mesh{self.mesh_count}"
        self.mesh_count += 1
        self.assets.append(f'<mesh name="{name}" vertex="{fmt(vertices)}"/>')
        return name

    def geom(self, s: Shape, cls: str, name: str, T_extra: np.ndarray | None = None,
             extra: str = "") -> str:
        """A geom element for shape ``s`` posed by ``T_extra @ s.pose`` in its body."""
        T = s.pose if T_extra is None else np.asarray(T_extra) @ s.pose
        head = f'<geom name="{name}" class="{cls}" {pose_attrs(T)} {extra}'
        if isinstance(s, Box):
            return head + f' type="box" size="{fmt(0.5 * np.asarray(s.size, float))}"/>'
        if isinstance(s, Sphere):
            return head + f' type="sphere" size="{fmt([s.radius])}"/>'
        if isinstance(s, Capsule):
            return head + f' type="capsule" size="{fmt([s.radius, 0.5 * s.length])}"/>'
        if isinstance(s, Cylinder):
            return head + f' type="cylinder" size="{fmt([s.radius, 0.5 * s.length])}"/>'
        if isinstance(s, Mesh):
            mesh = self.mesh_asset(np.asarray(s.mesh.convex_hull.vertices), name)
            return head + f' type="mesh" mesh="{mesh}"/>'
        raise ModelError(f"unsupported shape {type(s).__name__}")

    def static(self, shapes: list[Shape]) -> None:
        """Fixed geoms in the world frame (table, fixtures, obstacles)."""
        for i, s in enumerate(shapes):
            self.world.append(self.geom(s, "static", f"static{i}_{s.name or 'shape'}"))

    def object_body(self, obj, parts: ConvexParts, T_world: np.ndarray) -> float:
        """The free object body at ``T_world``; returns its mass (kg)."""
        mass, com, inertia = object_mass_properties(obj, parts, self.params)
        full = [inertia[0, 0], inertia[1, 1], inertia[2, 2], inertia[0, 1], inertia[0, 2],
                inertia[1, 2]]
        lines = [f'<body name="object" {pose_attrs(T_world)}>', '<freejoint name="object_free"/>',
                 f'<inertial pos="{fmt(com)}" mass="{mass:.9g}" fullinertia="{fmt(full)}"/>']
        for i, v in enumerate(parts.vertices):
            m = self.mesh_asset(v, "object")
            lines.append(f'<geom name="object_part{i}" class="object" type="mesh" mesh="{m}"/>')
        lines.append("</body>")
        self.world.append("\n".join(lines))
        return mass

    # ------------------------------------------------------------------ document
    def _defaults(self) -> str:
        c = self.params.contact
        cm = self.contact
        solref, solimp = fmt(c.solref), fmt(c.solimp)
        fr = fmt(cm.friction_triple(c))
        sup = fmt([c.support_friction, 0.0, 0.0])
        common = f'solref="{solref}" solimp="{solimp}" margin="{c.margin:.9g}"'
        return (
            "<default>\n"
            f'  <default class="hand"><geom contype="2" conaffinity="1" condim="{cm.condim(c)}" '
            f'friction="{fr}" priority="2" {common} density="{self.params.hand.density:.9g}"/>'
            "</default>\n"
            f'  <default class="arm"><geom contype="2" conaffinity="1" condim="3" '
            f'friction="{sup}" priority="1" {common} '
            f'density="{self.params.arm.density:.9g}"/></default>\n'
            f'  <default class="object"><geom contype="1" conaffinity="3" condim="3" '
            f'friction="{sup}" priority="0" {common}/></default>\n'
            f'  <default class="static"><geom contype="1" conaffinity="0" condim="3" '
            f'friction="{sup}" priority="1" {common}/></default>\n'
            "</default>")

    def xml(self, name: str = "reachgrasp") -> str:
        p = self.params
        s = p.solver
        flag = f'<flag multiccd="{"enable" if s.multiccd else "disable"}"/>'
        parts = [
            f'<mujoco model="{name}">',
            '<compiler angle="radian" autolimits="true"/>',
            f'<option timestep="{p.timestep:.9g}" integrator="{p.integrator}" cone="{s.cone}" '
            f'impratio="{s.impratio:.9g}" iterations="{s.iterations}" '
            f'tolerance="{s.tolerance:.9g}" noslip_iterations="{s.noslip_iterations}">'
            f"{flag}</option>",
            self._defaults(),
            "<asset>", *self.assets, "</asset>",
            "<worldbody>", *self.world, "</worldbody>",
        ]
        if self.actuators:
            parts += ["<actuator>", *self.actuators, "</actuator>"]
        if self.equality:
            parts += ["<equality>", *self.equality, "</equality>"]
        parts.append("</mujoco>")
        return "\n".join(parts)
