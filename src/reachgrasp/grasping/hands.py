"""Hands as data: a YAML description read by one generic loader, plus batched kinematics.

File format (units metres and radians; see ``grasping/hands/*.yaml``)::

    name: barrett
    root: palm                      # root link; "the hand pose" is this link's frame
    approach: {xyz: [...], direction: [...]}   # approach frame in the root frame
    mount: {xyz: [...], rpy: [...]} # arm flange in the root frame (optional): where
                                    # ``robots init --hand`` without --hand-link mounts it
    sample_spacing: 0.006           # collision sample spacing on link surfaces (m)
    min_epsilon: 0.0                # optional: the 6-D epsilon a grasp needs to hold
    links:   [{name, material, collision: [shape mappings as geometry.shapes],
              sample_spacing?}]   # per-link override
    joints:  [{name, type: revolute|prismatic|fixed, parent, child, xyz, rpy, axis,
               dof, ratio, offset, limits}]      # joint = ratio * dof + offset
    dofs:    [{name, limits, default, closing, centring?}]  # closing: +1/-1 autograsp
                                                 # direction, 0 held; centring: see below
    eigengrasps: {origin, vectors, limits?, max_jump?, closing}
    virtual_contacts: [{link, xyz, normal}]      # in the link frame, normal out of the link

A joint's child frame is ``parent @ Trans(xyz) Rot(rpy) @ Motion(axis, q)``. Every problem in a
file raises :class:`~reachgrasp.errors.ModelError` with a one-line message.

``centring: true`` marks a DOF that drives two prismatic jaws on the root link moving in
opposite directions along one axis with the same ratio and offset (one motor, both jaws
close symmetrically, like the Fetch gripper). Autograsp then re-centres the hand on the
object: the jaws stop where they touch, and the hand slides along the jaw axis until both
joints have the same value (:func:`reachgrasp.grasping.autograsp.autograsp`).

Joint order: :attr:`Hand.joints` (and every joint-value vector, ``joints`` in a grasps.json,
with names :attr:`Hand.joint_names`) is the file's joints in topological order, parents
before children, the file's order kept among joints whose parents are placed.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from reachgrasp.errors import InputError, ModelError
from reachgrasp.geometry.shapes import Shape, shape_from_dict
from reachgrasp.grasping.hand_arrays import JOINT_TYPES, HandArrays, cluster_points, pack_hand
from reachgrasp.grasping.limits import check_min_epsilon
from reachgrasp.grasping.objects import MATERIALS
from reachgrasp.grasping.sampling import surface_points
from reachgrasp.transforms import axis_angle_to_matrix, pose_from_xyz_rpy

__all__ = ["Hand", "HandLink", "HandJoint", "Centring", "load_hand", "available_hands",
           "HANDS_DIR"]

HANDS_DIR = Path(__file__).parent / "hands"


@dataclass
class HandLink:
    """A rigid link: collision shapes and surface samples in the link frame (m); the samples
    are in cluster order (:func:`~reachgrasp.grasping.hand_arrays.cluster_points`)."""

    name: str
    material: str
    shapes: list[Shape]
    points: np.ndarray
    sphere_center: np.ndarray
    sphere_radius: float


@dataclass
class HandJoint:
    """A joint moving ``child`` relative to ``parent`` (link indices); value = ratio*dof+offset."""

    name: str
    type: str
    parent: int
    child: int
    origin: np.ndarray
    axis: np.ndarray
    dof: int
    ratio: float
    offset: float
    limits: np.ndarray


@dataclass(frozen=True)
class Centring:
    """A centring DOF (see the module doc): ``dof`` drives jaw joints ``first`` and
    ``second``; ``axis`` (3,) is the first jaw's motion direction in the root frame (the
    second moves along ``-axis``)."""

    dof: int
    first: int
    second: int
    axis: np.ndarray


@dataclass
class Hand:
    """A hand description with its DOFs, eigengrasps and virtual contacts (see module doc)."""

    name: str
    links: list[HandLink]
    joints: list[HandJoint]
    dof_names: list[str]
    dof_limits: np.ndarray
    dof_default: np.ndarray
    dof_closing: np.ndarray
    eigengrasps: np.ndarray
    eg_origin: np.ndarray
    eg_limits: np.ndarray
    eg_max_jump: np.ndarray
    eg_closing: int
    vc_link: np.ndarray
    vc_point: np.ndarray
    vc_normal: np.ndarray
    approach: np.ndarray
    mount: np.ndarray = field(default_factory=lambda: np.eye(4))
    source: str = ""
    centring: list[Centring] = field(default_factory=list)
    #: the smallest 6-D epsilon of a grasp this hand holds (``PlannerConfig.min_epsilon``
    #: None uses it; 0: force closure is enough)
    min_epsilon: float = 0.0
    #: the kernels' view of the hand (set by :func:`load_hand`)
    arrays: HandArrays = field(default=None, repr=False)  # type: ignore[assignment]

    @property
    def n_dofs(self) -> int:
        return len(self.dof_names)

    @property
    def n_eigengrasps(self) -> int:
        return self.eigengrasps.shape[0]

    @property
    def link_names(self) -> list[str]:
        return [lk.name for lk in self.links]

    @property
    def joint_names(self) -> list[str]:
        """Names of :attr:`joints`, the order of every joint-value vector (see module doc)."""
        return [j.name for j in self.joints]

    def link_index(self, name: str) -> int:
        for i, lk in enumerate(self.links):
            if lk.name == name:
                return i
        raise InputError(f"hand {self.name} has no link '{name}'")

    def vc_materials(self) -> list[str]:
        return [self.links[i].material for i in self.vc_link]

    def dofs_from_eigen(self, amplitudes: np.ndarray) -> np.ndarray:
        """DOF values ``(..., ndof)`` = origin + E^T a, clamped to DOF limits."""
        a = np.asarray(amplitudes, dtype=float)
        d = self.eg_origin + a @ self.eigengrasps
        return np.clip(d, self.dof_limits[:, 0], self.dof_limits[:, 1])

    def joint_values(self, dofs: np.ndarray) -> np.ndarray:
        """Joint values ``(..., nj)`` from DOF values ``(..., ndof)`` (couplings, clamped)."""
        d = np.asarray(dofs, dtype=float)
        c = self.arrays.coupling
        q = c.ratio * d[..., self.arrays.dof_safe] + c.offset
        q = np.where(c.dof >= 0, q, 0.0)
        return np.clip(q, c.limits[:, 0], c.limits[:, 1])

    def link_poses(self, T_root: np.ndarray, q: np.ndarray) -> np.ndarray:
        """Link frames ``(..., nl, 4, 4)`` for root poses ``(..., 4, 4)``, joints ``(..., nj)``."""
        T_root = np.asarray(T_root, dtype=float)
        q = np.asarray(q, dtype=float)
        batch = np.broadcast_shapes(T_root.shape[:-2], q.shape[:-1])
        out = np.zeros(batch + (len(self.links), 4, 4))
        out[..., 0, :, :] = T_root
        for j, jt in enumerate(self.joints):
            M = np.broadcast_to(np.eye(4), batch + (4, 4)).copy()
            if jt.type == "revolute":
                M[..., :3, :3] = axis_angle_to_matrix(jt.axis, q[..., j])
            elif jt.type == "prismatic":
                M[..., :3, 3] = q[..., j, None] * jt.axis
            out[..., jt.child, :, :] = out[..., jt.parent, :, :] @ jt.origin @ M
        return out

    def fk(self, T_root: np.ndarray, dofs: np.ndarray) -> np.ndarray:
        """Link frames for DOF values (couplings applied)."""
        return self.link_poses(T_root, self.joint_values(dofs))


def available_hands() -> list[str]:
    """Names of the hands shipped in ``grasping/hands``."""
    return sorted(p.stem for p in HANDS_DIR.glob("*.yaml"))


def _vec(src: str, what: str, value, n: int) -> np.ndarray:
    try:
        v = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise ModelError(f"{src}: {what} must be {n} numbers") from None
    if v.shape != (n,) or not np.all(np.isfinite(v)):
        raise ModelError(f"{src}: {what} must be {n} finite numbers")
    return v


def load_hand(name_or_path: str | Path) -> Hand:
    """Load a hand by shipped name (``barrett``, ``fetch_gripper``, ...) or YAML path.

    Example::

        import reachgrasp as rg

        hand = rg.load_hand("barrett")           # or a hand file, "my_hand.yaml"
        hand.joint_names                         # topological order: the `joints` of a grasp
    """
    from reachgrasp.fileio import read_yaml

    p = Path(name_or_path)
    if not p.suffix:
        p = HANDS_DIR / f"{name_or_path}.yaml"
    if not p.is_file():
        raise ModelError(f"unknown hand '{name_or_path}' "
                         f"(available: {', '.join(available_hands())})")
    data = read_yaml(p, "hand file", ModelError)
    try:
        return _build_hand(data, str(p), p.parent)
    except ModelError:
        raise
    except InputError as exc:
        raise ModelError(f"{p}: {exc}") from None
    except (KeyError, TypeError, ValueError, AttributeError) as exc:
        raise ModelError(f"{p}: malformed hand description ({type(exc).__name__}: {exc})") from None


#: the top-level keys of a hand file (module docstring)
_HAND_KEYS = {"name", "root", "approach", "mount", "sample_spacing", "min_epsilon", "links",
              "joints", "dofs", "eigengrasps", "virtual_contacts"}


def _build_hand(data, src: str, base: Path) -> Hand:
    if not isinstance(data, dict):
        raise ModelError(f"{src}: expected a mapping at the top level")
    for key in ("name", "links", "joints", "dofs", "eigengrasps", "virtual_contacts"):
        if key not in data:
            raise ModelError(f"{src}: missing '{key}'")
    unknown = set(data) - _HAND_KEYS
    if unknown:
        raise ModelError(f"{src}: unknown keys: {', '.join(sorted(map(str, unknown)))} "
                         f"(known: {', '.join(sorted(_HAND_KEYS))})")
    spacing = float(data.get("sample_spacing", 0.005))
    if not spacing > 0:
        raise ModelError(f"{src}: sample_spacing must be positive")
    raw_links = data["links"]
    if not isinstance(raw_links, list) or not raw_links:
        raise ModelError(f"{src}: 'links' must be a non-empty list")
    names = [str(lk.get("name", "")) for lk in raw_links]
    if len(set(names)) != len(names) or "" in names:
        raise ModelError(f"{src}: link names must be unique and non-empty")
    root = str(data.get("root", names[0]))
    if root not in names:
        raise ModelError(f"{src}: root link '{root}' is not among the links")
    order = [root] + [n for n in names if n != root]
    by_name = {str(lk["name"]): lk for lk in raw_links}
    links = []
    for n in order:
        lk = by_name[n]
        mat = str(lk.get("material", "plastic"))
        if mat not in MATERIALS:
            raise ModelError(f"{src}: link '{n}' has unknown material '{mat}'")
        shapes = [shape_from_dict(d, base) for d in (lk.get("collision") or [])]
        lsp = float(lk.get("sample_spacing", spacing))
        if not lsp > 0:
            raise ModelError(f"{src}: link '{n}' sample_spacing must be positive")
        _check_link_size(src, n, shapes, lsp)
        pts = (np.vstack([surface_points(s, lsp) for s in shapes]) if shapes
               else np.zeros((0, 3)))
        pts = cluster_points(pts)[0]
        if len(pts):
            c = 0.5 * (pts.min(axis=0) + pts.max(axis=0))
            r = float(np.linalg.norm(pts - c, axis=1).max()) + 1e-4
        else:
            c, r = np.zeros(3), 0.0
        links.append(HandLink(n, mat, shapes, np.ascontiguousarray(pts), c, r))
    lidx = {n: i for i, n in enumerate(order)}

    raw_dofs = data["dofs"]
    if not isinstance(raw_dofs, list) or not raw_dofs:
        raise ModelError(f"{src}: 'dofs' must be a non-empty list")
    dof_names = [str(d["name"]) for d in raw_dofs]
    if len(set(dof_names)) != len(dof_names):
        raise ModelError(f"{src}: DOF names must be unique")
    dlim = np.array([_vec(src, f"dof '{d['name']}' limits", d["limits"], 2) for d in raw_dofs])
    if np.any(dlim[:, 0] > dlim[:, 1]):
        raise ModelError(f"{src}: a DOF has lower limit above its upper limit")
    ddef = np.array([float(d.get("default", lo))
                     for d, (lo, _) in zip(raw_dofs, dlim, strict=True)])
    if not np.all((ddef >= dlim[:, 0]) & (ddef <= dlim[:, 1])):
        raise ModelError(f"{src}: a DOF default lies outside its limits (or is not finite)")
    dclose = np.array([float(d.get("closing", 0)) for d in raw_dofs])
    if not np.all(np.isfinite(dclose)):
        raise ModelError(f"{src}: a DOF 'closing' direction is not a finite number")
    dclose = np.sign(dclose)
    dcentre = [bool(d.get("centring", False)) for d in raw_dofs]

    joints: list[HandJoint] = []
    child_seen: dict[int, int] = {}
    for jd in data["joints"]:
        jn = str(jd.get("name", ""))
        jtype = str(jd.get("type", "fixed"))
        if jtype not in JOINT_TYPES:
            raise ModelError(f"{src}: joint '{jn}' has unknown type '{jtype}'")
        for key in ("parent", "child"):
            if str(jd.get(key)) not in lidx:
                raise ModelError(f"{src}: joint '{jn}' {key} link '{jd.get(key)}' is not defined")
        par, ch = lidx[str(jd["parent"])], lidx[str(jd["child"])]
        if ch == 0 or ch in child_seen:
            raise ModelError(f"{src}: link '{jd['child']}' has more than one parent joint")
        child_seen[ch] = len(joints)
        origin = pose_from_xyz_rpy(_vec(src, f"joint '{jn}' xyz", jd.get("xyz", [0, 0, 0]), 3),
                                   _vec(src, f"joint '{jn}' rpy", jd.get("rpy", [0, 0, 0]), 3))
        axis = _vec(src, f"joint '{jn}' axis", jd.get("axis", [0, 0, 1]), 3)
        if jtype != "fixed":
            if np.linalg.norm(axis) < 1e-9:
                raise ModelError(f"{src}: joint '{jn}' has a zero axis")
            axis = axis / np.linalg.norm(axis)
        dof = -1
        if jtype != "fixed":
            dn = str(jd.get("dof", ""))
            if dn not in dof_names:
                raise ModelError(f"{src}: joint '{jn}' is driven by unknown DOF '{dn}'")
            dof = dof_names.index(dn)
        ratio, offset = float(jd.get("ratio", 1.0)), float(jd.get("offset", 0.0))
        if not (np.isfinite(ratio) and np.isfinite(offset)):
            raise ModelError(f"{src}: joint '{jn}' ratio and offset must be finite numbers")
        if dof >= 0:
            ends = ratio * dlim[dof] + offset
            lim = np.array([ends.min(), ends.max()])
        else:
            lim = np.zeros(2)
        if "limits" in jd:
            lim = _vec(src, f"joint '{jn}' limits", jd["limits"], 2)
            if lim[0] > lim[1]:
                raise ModelError(f"{src}: joint '{jn}' has lower limit above its upper limit")
        joints.append(HandJoint(jn, jtype, par, ch, origin, axis, dof, ratio, offset, lim))
    for k, dn in enumerate(dof_names):  # a finger that slides only below zero never opens
        slides = [j for j in joints if j.dof == k and j.type == "prismatic"]
        if slides and all(j.limits[1] < 0 for j in slides):
            raise ModelError(f"{src}: dof '{dn}' moves its prismatic finger joints only to "
                             "negative positions (limits below zero, metres): the fingers "
                             "would pass each other and hold nothing; use a range from 0 "
                             "(closed) to the opening")
    missing = [order[i] for i in range(1, len(order)) if i not in child_seen]
    if missing:
        raise ModelError(f"{src}: link '{missing[0]}' is not attached by any joint")
    # topological order: parents before children
    ordered, placed = [], {0}
    pending = list(joints)
    while pending:
        ready = [j for j in pending if j.parent in placed]
        if not ready:
            raise ModelError(f"{src}: the joints form a cycle")
        for j in ready:
            ordered.append(j)
            placed.add(j.child)
            pending.remove(j)
    joints = ordered

    eg = data["eigengrasps"]
    E = np.asarray(eg.get("vectors"), dtype=float)
    if E.ndim != 2 or E.shape[1] != len(dof_names) or not np.all(np.isfinite(E)):
        raise ModelError(f"{src}: eigengrasp vectors must be rows of {len(dof_names)} numbers")
    nrm = np.linalg.norm(E, axis=1, keepdims=True)
    if np.any(nrm < 1e-12):
        raise ModelError(f"{src}: an eigengrasp vector is zero")
    E = E / nrm
    origin = _vec(src, "eigengrasp origin", eg.get("origin", ddef), len(dof_names))
    if "limits" in eg:
        elim = np.asarray(eg["limits"], dtype=float)
        if elim.shape != (E.shape[0], 2) or np.any(elim[:, 0] >= elim[:, 1]):
            raise ModelError(f"{src}: eigengrasp limits must be one [min, max] per eigengrasp")
    else:
        elim = np.tile([-4.0, 4.0], (E.shape[0], 1))
    if "max_jump" in eg:
        mj = _vec(src, "eigengrasp max_jump", eg["max_jump"], E.shape[0])
    else:
        mj = (elim[:, 1] - elim[:, 0]) / 4.0  # GraspIt: 2.0 on [-4, 4]
    closing = int(eg.get("closing", E.shape[0] - 1))
    if not 0 <= closing < E.shape[0]:
        raise ModelError(f"{src}: eigengrasp 'closing' index out of range")

    vcs = data["virtual_contacts"]
    if not isinstance(vcs, list) or not vcs:
        raise ModelError(f"{src}: 'virtual_contacts' must be a non-empty list")
    vl, vp, vn = [], [], []
    for v in vcs:
        if str(v.get("link")) not in lidx:
            raise ModelError(f"{src}: virtual contact on unknown link '{v.get('link')}'")
        vl.append(lidx[str(v["link"])])
        vp.append(_vec(src, "virtual contact xyz", v.get("xyz"), 3))
        nv = _vec(src, "virtual contact normal", v.get("normal"), 3)
        if np.linalg.norm(nv) < 1e-9:
            raise ModelError(f"{src}: virtual contact normal is zero")
        vn.append(nv / np.linalg.norm(nv))
    ap = data.get("approach", {}) or {}
    direction = _vec(src, "approach direction", ap.get("direction", [0, 0, 1]), 3)
    if np.linalg.norm(direction) < 1e-9:
        raise ModelError(f"{src}: approach direction is zero")
    A = _frame_with_z(direction / np.linalg.norm(direction))
    A[:3, 3] = _vec(src, "approach xyz", ap.get("xyz", [0, 0, 0]), 3)

    mt = data.get("mount", {}) or {}
    mount = pose_from_xyz_rpy(_vec(src, "mount xyz", mt.get("xyz", [0, 0, 0]), 3),
                              _vec(src, "mount rpy", mt.get("rpy", [0, 0, 0]), 3))
    centring = [_centring(src, joints, dof_names, i) for i, c in enumerate(dcentre) if c]
    if not isinstance(data["name"], str) or not data["name"]:
        raise ModelError(f"{src}: 'name' must be a non-empty string")
    min_eps = check_min_epsilon(data.get("min_epsilon", 0.0))
    hand = Hand(name=str(data["name"]), links=links, joints=joints, dof_names=dof_names,
                dof_limits=dlim, dof_default=ddef, dof_closing=dclose, eigengrasps=E,
                eg_origin=origin, eg_limits=elim, eg_max_jump=mj, eg_closing=closing,
                vc_link=np.array(vl, dtype=np.int64), vc_point=np.array(vp),
                vc_normal=np.array(vn), approach=A, mount=mount, source=src,
                centring=centring, min_epsilon=min_eps)
    hand.arrays = pack_hand(hand)
    return hand


def _centring(src: str, joints: list[HandJoint], dof_names: list[str], dof: int) -> Centring:
    """The :class:`Centring` of DOF ``dof``, checked against the rule of the module doc."""
    jaws = [j for j, jt in enumerate(joints) if jt.dof == dof]
    bad = f"{src}: centring DOF '{dof_names[dof]}' must drive two prismatic jaws"
    if len(jaws) != 2 or any(joints[j].type != "prismatic" or joints[j].parent != 0
                             for j in jaws):
        raise ModelError(bad + " on the root link")
    a, b = (joints[j] for j in jaws)
    axis_a, axis_b = a.origin[:3, :3] @ a.axis, b.origin[:3, :3] @ b.axis
    if np.dot(axis_a, axis_b) > -1 + 1e-6 or a.ratio != b.ratio or a.offset != b.offset:
        raise ModelError(bad + " moving in opposite directions with one ratio and offset")
    return Centring(dof, jaws[0], jaws[1], axis_a)


#: Most surface samples of one hand link, and the largest link (m): beyond either, the
#: spacing is mistyped or the sizes are not in metres.
MAX_LINK_SAMPLES = 50_000
MAX_LINK_SIZE = 1.0


def _area(s: Shape) -> float:
    """Surface area (m^2) of a collision shape, for the sample count."""
    from reachgrasp.geometry.shapes import Box, Capsule, Cylinder, Mesh, Sphere

    if isinstance(s, Box):
        x, y, z = np.asarray(s.size, float)
        return float(2 * (x * y + y * z + z * x))
    if isinstance(s, Sphere):
        return float(4 * np.pi * s.radius**2)
    if isinstance(s, Capsule):
        return float(2 * np.pi * s.radius * s.length + 4 * np.pi * s.radius**2)
    if isinstance(s, Cylinder):
        return float(2 * np.pi * s.radius * (s.length + s.radius))
    if isinstance(s, Mesh):
        return 0.0  # meshes are sampled with at most 5,000 points
    return 0.0


def _check_link_size(src: str, link: str, shapes: list[Shape], spacing: float) -> None:
    for s in shapes:
        size = 2.0 * s.support_radius()
        if size > MAX_LINK_SIZE:
            raise ModelError(f"{src}: link '{link}' has a collision shape {size:.3g} m across "
                             f"(limit {MAX_LINK_SIZE:g} m); sizes are metres")
    n = sum(_area(s) for s in shapes) / spacing**2
    if n > MAX_LINK_SAMPLES:
        raise ModelError(f"{src}: link '{link}' would get {n:,.0f} surface samples at "
                         f"spacing {spacing:g} m (limit {MAX_LINK_SAMPLES:,}); raise "
                         "sample_spacing")


def _frame_with_z(z: np.ndarray) -> np.ndarray:
    """A 4x4 frame whose z axis is ``z`` (deterministic choice of x)."""
    ref = np.array([1.0, 0, 0]) if abs(z[0]) < 0.9 else np.array([0, 1.0, 0])
    x = ref - z * (ref @ z)
    x /= np.linalg.norm(x)
    y = np.cross(z, x)
    T = np.eye(4)
    T[:3, 0], T[:3, 1], T[:3, 2] = x, y, z
    return T
