"""Robot model: a kinematic chain from a base frame to a tip frame, read from URDF.

The URDF is read by :mod:`reachgrasp.robots.urdf`. Between ``base`` and ``tip`` the movable joints
(revolute, continuous, prismatic; mimic joints follow their master) become the chain's
variables; every other joint is held at its default value, so every link of the robot is
rigidly attached to one *frame* of the chain (frame 0 is the base, frame k the child of the
k-th movable chain joint). Poses are in the base frame, metres and radians.

Example::

    model = RobotModel.from_urdf("fetch.urdf", base="base_link", tip="wrist_roll_link")
    model.joint_names  # ['torso_lift_joint', 'shoulder_pan_joint', ...]
"""

from __future__ import annotations

import hashlib
import logging
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from reachgrasp.errors import MeshError, ModelError
from reachgrasp.geometry.mesh_io import check_size, read_mesh
from reachgrasp.geometry.shapes import Box, Cylinder, Mesh, Shape, Sphere
from reachgrasp.robots.urdf import parse_urdf
from reachgrasp.robots.urdf_checks import check_primitive, check_tree

__all__ = ["JointInfo", "LinkGeometry", "RobotModel", "JOINT_REVOLUTE", "JOINT_PRISMATIC"]

log = logging.getLogger(__name__)

JOINT_REVOLUTE = 0
JOINT_PRISMATIC = 1
#: Largest collision mesh of a link (m): a bigger one is most likely in millimetres.
MAX_LINK_SIZE = 10.0


@dataclass(frozen=True)
class JointInfo:
    """A movable URDF joint as seen by the chain (limits in rad or m)."""

    name: str
    kind: str  # "revolute", "continuous" or "prismatic"
    lower: float
    upper: float


@dataclass
class LinkGeometry:
    """Collision shapes of one link, posed in that link's frame."""

    link: str
    frame: int  # chain frame the link is rigidly attached to (0 = base)
    offset: np.ndarray  # 4x4 pose of the link frame in its chain frame
    shapes: list[Shape] = field(default_factory=list)


def _rot(axis: np.ndarray, angle: float) -> np.ndarray:
    from reachgrasp.transforms import axis_angle_to_matrix

    T = np.eye(4)
    T[:3, :3] = axis_angle_to_matrix(axis, np.asarray(angle))
    return T


def _resolve_mesh(filename: str, urdf_dir: Path) -> Path:
    name = filename
    for prefix in ("package://", "file://"):
        if name.startswith(prefix):
            name = name[len(prefix):]
    p = Path(name)
    if p.is_absolute() and p.is_file():
        return p
    parts = p.parts
    # package://pkg/meshes/x.obj -> try with and without the package name, walking up.
    for d in [urdf_dir, *urdf_dir.parents][:4]:
        for k in range(len(parts)):
            cand = d.joinpath(*parts[k:])
            if cand.is_file():
                return cand
    raise ModelError(f"mesh '{filename}' referenced by the URDF was not found")


class RobotModel:
    """Kinematic chain ``base -> tip`` of a URDF robot, with collision geometry per link.

    Chain arrays (used by the compiled kernels in :mod:`reachgrasp.robots.kinematics`):
    ``origins (J, 4, 4)`` fixed transform before each movable joint (fixed joints folded in),
    ``axes (J, 3)``, ``kinds (J,)`` (0 revolute, 1 prismatic), ``var (J,)`` variable index,
    ``mult (J,)``/``offset (J,)`` for mimic joints, ``tip_offset (4, 4)`` after the last joint.
    """

    def __init__(self, *, name: str, urdf_text: str, urdf_dir: Path, base: str, tip: str,
                 defaults: dict[str, float] | None = None,
                 disabled_pairs: set[frozenset[str]] | None = None,
                 srdf_text: str | None = None) -> None:
        self.name = name
        self.base = base
        self.tip = tip
        self.urdf_text = urdf_text
        self.urdf_dir = urdf_dir
        robot = parse_urdf(urdf_text)
        self._robot = robot
        self.urdf_joint_names = [j.name for j in robot.joints]  # every joint of the URDF
        links = {lk.name: lk for lk in robot.links}
        if not links:
            raise ModelError("URDF has no links")
        check_tree(robot)
        for which, lname in (("base", base), ("tip", tip)):
            if lname not in links:
                known = ", ".join(sorted(links))
                raise ModelError(f"unknown {which} link '{lname}' (links: {known})")
        joints = {j.name: j for j in robot.joints}
        child_joint = {j.child: j for j in robot.joints}
        for j in robot.joints:
            if j.parent not in links or j.child not in links:
                raise ModelError(f"joint '{j.name}' connects unknown links")

        # Path from tip up to base.
        path = []
        cur = tip
        while cur != base:
            up = child_joint.get(cur)
            if up is None:
                raise ModelError(f"links '{base}' and '{tip}' are not connected "
                                 f"('{tip}' is not below '{base}')")
            path.append(up)
            cur = up.parent
        path.reverse()

        defaults = dict(defaults or {})
        for jn in defaults:
            if jn not in joints:
                raise ModelError(f"default value given for unknown joint '{jn}'")
        self.defaults = defaults

        chain_names = [j.name for j in path if j.type != "fixed"]
        independent = [j for j in path if j.type != "fixed" and
                       (j.mimic is None or j.mimic.joint not in chain_names)]
        if not independent:
            raise ModelError(f"no movable joint between '{base}' and '{tip}'")
        self.joints = [JointInfo(j.name, j.type, *self._limits(j)) for j in independent]
        var_of = {j.name: i for i, j in enumerate(independent)}

        origins, axes, kinds, var, mult, offs, frame_links = [], [], [], [], [], [], [base]
        pending = np.eye(4)
        for j in path:
            T0 = np.eye(4) if j.origin is None else np.asarray(j.origin, float)
            if j.type in ("floating", "planar"):
                raise ModelError(f"joint '{j.name}' between '{base}' and '{tip}' is "
                                 f"{j.type}: a chain has revolute, continuous, prismatic and "
                                 "fixed joints only")
            if j.type == "fixed":
                pending = pending @ T0
                continue
            axis = np.asarray(j.axis if j.axis is not None else (1, 0, 0), float)
            axis = axis / np.linalg.norm(axis)
            origins.append(pending @ T0)
            pending = np.eye(4)
            axes.append(axis)
            kinds.append(JOINT_PRISMATIC if j.type == "prismatic" else JOINT_REVOLUTE)
            if j.name in var_of:
                var.append(var_of[j.name])
                mult.append(1.0)
                offs.append(0.0)
            else:  # mimic of a chain joint (not independent, so it has a mimic)
                mimic = j.mimic
                assert mimic is not None
                var.append(var_of[mimic.joint])
                mult.append(float(mimic.multiplier))
                offs.append(float(mimic.offset))
            frame_links.append(j.child)
        self.origins = np.array(origins)
        self.axes = np.array(axes)
        self.kinds = np.array(kinds, dtype=np.int64)
        self.var = np.array(var, dtype=np.int64)
        self.mult = np.array(mult)
        self.offset = np.array(offs)
        self.tip_offset = pending
        self.frame_links = frame_links  # link name of each chain frame
        self.lower = np.array([j.lower for j in self.joints])
        self.upper = np.array([j.upper for j in self.joints])
        self.continuous = np.array([j.kind == "continuous" for j in self.joints])

        self._attach_links(robot, links, joints, child_joint, path)
        self.disabled_pairs: set[frozenset[str]] = set(disabled_pairs or set())
        # an SRDF (or an explicit pair list) decides the self-collision pairs by itself
        self.srdf_given = srdf_text is not None or disabled_pairs is not None
        if srdf_text:
            self.disabled_pairs |= parse_srdf(srdf_text)
        parts = [urdf_text, base, tip, repr(sorted(defaults.items())),
                 repr(sorted(tuple(sorted(p)) for p in self.disabled_pairs))]
        if any(isinstance(s, Mesh) for g in self.link_geometry for s in g.shapes):
            # the mesh covering decides collision results: its version is part of the model
            # (primitive-only robots keep their hash)
            from reachgrasp.geometry.mesh_covering import MESH_COVERING_VERSION

            parts.append(f"mesh-covering-{MESH_COVERING_VERSION}")
        self.model_hash = hashlib.sha256("\n".join(parts).encode()).hexdigest()

    # ------------------------------------------------------------------ construction
    @classmethod
    def from_urdf(cls, path: str | Path, base: str, tip: str, *, name: str | None = None,
                  srdf: str | Path | None = None, defaults: dict[str, float] | None = None
                  ) -> RobotModel:
        """Load a URDF file; ``srdf`` optionally lists disabled collision pairs."""
        p = Path(path)
        if not p.is_file():
            raise ModelError(f"URDF file not found: {p}")
        text = p.read_text(errors="replace")
        srdf_text = None
        if srdf is not None:
            sp = Path(srdf)
            if not sp.is_file():
                raise ModelError(f"SRDF file not found: {sp}")
            srdf_text = sp.read_text(errors="replace")
        return cls(name=name or p.stem, urdf_text=text, urdf_dir=p.parent.resolve(), base=base,
                   tip=tip, defaults=defaults, srdf_text=srdf_text)

    @staticmethod
    def _limits(j) -> tuple[float, float]:
        if j.type == "continuous":
            return -np.pi, np.pi
        if j.limit is None or j.limit.lower is None or j.limit.upper is None:
            raise ModelError(f"joint '{j.name}' ({j.type}) has no lower/upper limit")
        lo, hi = float(j.limit.lower), float(j.limit.upper)
        if not (np.isfinite(lo) and np.isfinite(hi)) or lo > hi:
            raise ModelError(f"joint '{j.name}' has invalid limits [{lo}, {hi}]")
        return lo, hi

    def _joint_value(self, j, joints) -> float:
        """Value of a joint held fixed (not a chain variable), mimic honoured."""
        if j.mimic is not None and j.mimic.joint in joints:
            master = self._joint_value(joints[j.mimic.joint], joints)
            return j.mimic.multiplier * master + j.mimic.offset
        v = float(self.defaults.get(j.name, 0.0))
        if j.type in ("revolute", "prismatic") and j.limit is not None \
                and j.limit.lower is not None and j.limit.upper is not None:
            v = float(np.clip(v, j.limit.lower, j.limit.upper))
        return v

    def _joint_transform(self, j, value: float) -> np.ndarray:
        T = np.eye(4) if j.origin is None else np.asarray(j.origin, float)
        if j.type in ("revolute", "continuous"):
            return T @ _rot(np.asarray(j.axis, float), value)
        if j.type == "prismatic":
            M = np.eye(4)
            a = np.asarray(j.axis, float)
            M[:3, 3] = a / np.linalg.norm(a) * value
            return T @ M
        return T

    def _attach_links(self, robot, links, joints, child_joint, path) -> None:
        chain_joint_names = {j.name for j in path if j.type != "fixed"}
        frame_of_link = {ln: k for k, ln in enumerate(self.frame_links)}
        # Pose of every link in the root frame with chain joints at zero.
        children: dict[str, list] = {}
        for j in robot.joints:
            children.setdefault(j.parent, []).append(j)
        roots = [ln for ln in links if ln not in child_joint]
        pose: dict[str, np.ndarray] = {}
        stack = [(r, np.eye(4)) for r in roots]
        while stack:
            ln, T = stack.pop()
            pose[ln] = T
            for j in children.get(ln, []):
                v = 0.0 if j.name in chain_joint_names else self._joint_value(j, joints)
                stack.append((j.child, T @ self._joint_transform(j, v)))
        from reachgrasp.transforms import invert

        self.link_geometry: list[LinkGeometry] = []
        self.link_frame: dict[str, tuple[int, np.ndarray]] = {}
        for ln in links:
            anc = ln
            while anc not in frame_of_link and anc in child_joint:
                anc = child_joint[anc].parent
            k = frame_of_link.get(anc, 0)
            ref = self.frame_links[k]
            offset = invert(pose[ref]) @ pose[ln]
            self.link_frame[ln] = (k, offset)
            shapes = [s for c in links[ln].collisions if (s := self._shape(ln, c)) is not None]
            if shapes:
                self.link_geometry.append(LinkGeometry(ln, k, offset, shapes))

    def _shape(self, link: str, col) -> Shape | None:
        g = col.geometry
        T = np.eye(4) if col.origin is None else np.asarray(col.origin, float)
        if not np.all(np.isfinite(T)):
            raise ModelError(f"link '{link}': collision origin is not finite")
        if g.box is not None:
            size = np.asarray(g.box, float)
            if size.shape != (3,):
                raise ModelError(f"link '{link}': box collision size needs 3 numbers")
            check_primitive(link, "box", size)
            return Box(pose=T, name=link, size=size)
        if g.cylinder is not None:
            radius, length = g.cylinder
            check_primitive(link, "cylinder", [radius, length])
            return Cylinder(pose=T, name=link, radius=float(radius), length=float(length))
        if g.sphere is not None:
            check_primitive(link, "sphere", [g.sphere])
            return Sphere(pose=T, name=link, radius=float(g.sphere))
        if g.mesh is not None:
            mp = _resolve_mesh(g.mesh.filename, self.urdf_dir)
            scale = 1.0 if g.mesh.scale is None else g.mesh.scale
            try:
                mesh = read_mesh(mp, scale, f"mesh of link '{link}'")
            except MeshError as exc:
                raise ModelError(str(exc)) from None
            try:
                check_size(mesh.extents, f"the mesh {mp.name} of link '{link}'",
                           MAX_LINK_SIZE, fix='give <mesh scale="0.001 0.001 0.001"/>')
            except MeshError as exc:
                raise ModelError(str(exc)) from None
            return Mesh.from_trimesh(mesh, pose=T, name=link)
        return None

    # ------------------------------------------------------------------ queries
    @property
    def dof(self) -> int:
        return len(self.joints)

    @property
    def joint_names(self) -> list[str]:
        return [j.name for j in self.joints]

    @property
    def n_frames(self) -> int:
        return len(self.frame_links)

    def link_names(self) -> list[str]:
        return list(self.link_frame)

    def frame_of(self, link: str) -> tuple[int, np.ndarray]:
        """(chain frame index, 4x4 offset of the link in that frame); ModelError if unknown."""
        if link not in self.link_frame:
            raise ModelError(f"unknown link '{link}'")
        return self.link_frame[link]

    def random_configurations(self, n: int, rng: np.random.Generator) -> np.ndarray:
        """Uniform random joint values within limits, shape ``(n, dof)``."""
        return rng.uniform(self.lower, self.upper, size=(n, self.dof))

    def within_limits(self, q: np.ndarray, tol: float = 1e-9) -> np.ndarray:
        q = np.asarray(q, float)
        return np.all((q >= self.lower - tol) & (q <= self.upper + tol), axis=-1)

    def subtree_links(self, link: str) -> list[str]:
        """Links rigidly carried by ``link``'s chain frame and below it (hand geometry)."""
        k, _ = self.frame_of(link)
        return [ln for ln, (f, _) in self.link_frame.items() if f >= k]

    def narrow_limits(self, limits: dict[str, tuple[float, float]]) -> None:
        """Narrow chain joints' limits to ``limits`` (joint -> (lower, upper), rad or m):
        each must lie within the URDF's; a continuous joint becomes bounded. The model hash
        changes with them (maps built with other limits are not reused)."""
        if not limits:
            return
        names = self.joint_names
        for jn, (lo, hi) in limits.items():
            if jn not in names:
                if jn in self.urdf_joint_names:
                    raise ModelError(f"limits: joint '{jn}' is not a joint of the chain "
                                     f"{self.base} -> {self.tip}")
                raise ModelError(f"limits: unknown joint '{jn}'")
            i = names.index(jn)
            if lo < self.lower[i] - 1e-9 or hi > self.upper[i] + 1e-9 or lo > hi:
                raise ModelError(f"limits of joint '{jn}' [{lo:g}, {hi:g}] must lie within "
                                 f"its URDF limits [{self.lower[i]:g}, {self.upper[i]:g}]")
            self.lower[i], self.upper[i] = float(lo), float(hi)
            self.continuous[i] = False
            self.joints[i] = JointInfo(jn, self.joints[i].kind, float(lo), float(hi))
        extra = repr(sorted((k, float(a), float(b)) for k, (a, b) in limits.items()))
        self.model_hash = hashlib.sha256(
            f"{self.model_hash}\nlimits {extra}".encode()).hexdigest()

    def __repr__(self) -> str:
        return (f"RobotModel({self.name!r}, base={self.base!r}, tip={self.tip!r}, "
                f"dof={self.dof})")


def parse_srdf(text: str) -> set[frozenset[str]]:
    """Disabled collision pairs ``<disable_collisions link1= link2=/>`` of an SRDF text."""
    from lxml import etree

    try:
        root = etree.fromstring(text.encode())
    except etree.XMLSyntaxError as exc:
        raise ModelError(f"malformed SRDF XML: {exc}") from None
    pairs = set()
    for el in root.iter("disable_collisions"):
        a, b = el.get("link1"), el.get("link2")
        if not a or not b:
            raise ModelError("SRDF <disable_collisions> needs link1 and link2")
        pairs.add(frozenset((a, b)))
    return pairs
