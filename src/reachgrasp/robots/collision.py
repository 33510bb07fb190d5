"""Batched collision checking of a robot chain: self-collision and fixtures.

Every link shape is kept twice: as an exact primitive (sphere, box, cylinder, capsule; a mesh
by its oriented bounding box) and as a set of *covering spheres* generated from it, each
grown by ``margin`` (m). A link pair collides when a covering sphere of one link comes closer
than its radius to an exact primitive of the other; because the spheres contain the shapes,
no configuration whose exact geometry intersects is ever accepted (the margin costs a small
false-rejection rate, measured in the tests).

Checked pairs: links of different chain frames, minus URDF parent/child pairs across a joint,
SRDF-disabled pairs and pairs already touching at the default configuration (MoveIt's
"Default" rule); plus every link not on the base frame against each fixture (shapes in the
base frame such as tables, walls, floor). All in metres, base frame.
"""

from __future__ import annotations

import copy
import logging
from dataclasses import dataclass

import numba as nb
import numpy as np

from reachgrasp.robots.geometry import Box, Capsule, Cylinder, Mesh, Shape, Sphere
from reachgrasp.robots.kinematics import _configs, chain_arrays, chain_frames
from reachgrasp.robots.model import RobotModel

__all__ = ["CollisionModel", "covering_spheres", "exact_primitive"]

log = logging.getLogger(__name__)

T_SPHERE, T_BOX, T_CYLINDER, T_CAPSULE = 0, 1, 2, 3


def exact_primitive(shape: Shape) -> tuple[int, np.ndarray, np.ndarray]:
    """(type, params[3], 4x4 pose in the shape's parent frame) of a shape's exact primitive.

    Meshes become their oriented bounding box (a conservative container).
    """
    if isinstance(shape, Sphere):
        return T_SPHERE, np.array([shape.radius, 0, 0], float), shape.pose
    if isinstance(shape, Box):
        return T_BOX, 0.5 * np.asarray(shape.size, float), shape.pose
    if isinstance(shape, Capsule):
        return T_CAPSULE, np.array([shape.radius, 0.5 * shape.length, 0]), shape.pose
    if isinstance(shape, Cylinder):
        return T_CYLINDER, np.array([shape.radius, 0.5 * shape.length, 0]), shape.pose
    if isinstance(shape, Mesh):
        obb = shape.mesh.bounding_box_oriented
        return T_BOX, 0.5 * np.asarray(obb.primitive.extents, float), \
            shape.pose @ np.asarray(obb.primitive.transform, float)
    raise TypeError(f"unsupported shape {type(shape).__name__}")


def _grid_centres(extent: np.ndarray, n: np.ndarray) -> np.ndarray:
    axes = [(np.arange(k) + 0.5) / k * e - 0.5 * e for e, k in zip(extent, n, strict=True)]
    return np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1).reshape(-1, 3)


def covering_spheres(kind: int, params: np.ndarray, max_spheres: int = 48
                     ) -> tuple[np.ndarray, np.ndarray]:
    """Spheres (centres (K, 3) in the primitive's frame, radii (K,)) whose union contains it."""
    if kind == T_SPHERE:
        return np.zeros((1, 3)), np.array([params[0]])
    if kind == T_BOX:
        ext = 2.0 * np.asarray(params, float)
        t = ext.min()
        cell = t / 2.0
        while True:
            n = np.maximum(1, np.ceil(ext / cell - 1e-9)).astype(int)
            n[np.argmin(ext)] = 1  # one layer across the thinnest side
            if n.prod() <= max_spheres:
                break
            cell *= 1.25
        c = _grid_centres(ext, n)
        return c, np.full(len(c), 0.5 * np.linalg.norm(ext / n))
    r, hl = float(params[0]), float(params[1])
    if kind == T_CAPSULE:
        n = min(max_spheres - 1, max(1, int(np.ceil(2 * hl / r))))
        z = np.linspace(-hl, hl, n + 1)
        h = 2 * hl / n  # neighbouring spheres overlap enough to cover the swept side
        return (np.stack([np.zeros_like(z), np.zeros_like(z), z], axis=1),
                np.full(n + 1, np.hypot(r, 0.5 * h)))
    # cylinder
    L = 2 * hl
    if r <= L:
        n = min(max_spheres, max(1, int(np.ceil(L / r))))
        h = L / n
        z = (np.arange(n) + 0.5) * h - hl
        c = np.stack([np.zeros(n), np.zeros(n), z], axis=1)
        return c, np.full(n, np.hypot(r, 0.5 * h))
    # flat disk: square columns across the face, one layer through the height
    m = max(1, int(np.ceil(2 * r / L)))
    while m * m > max_spheres:
        m -= 1
    side = 2 * r / m
    xy = (np.arange(m) + 0.5) * side - r
    X, Y = np.meshgrid(xy, xy, indexing="ij")
    pts = np.stack([X.ravel(), Y.ravel(), np.zeros(X.size)], axis=1)
    # keep columns whose square touches the disk
    near = np.hypot(np.maximum(np.abs(pts[:, 0]) - side / 2, 0),
                    np.maximum(np.abs(pts[:, 1]) - side / 2, 0)) <= r
    pts = pts[near]
    return pts, np.full(len(pts), np.sqrt(2 * (side / 2) ** 2 + hl ** 2))


@dataclass
class _Elements:
    frame: np.ndarray  # (E,) chain frame index
    kind: np.ndarray  # (E,)
    params: np.ndarray  # (E, 3)
    pose: np.ndarray  # (E, 4, 4) in the chain frame (or base frame for fixtures)
    owner: list[str]  # link or fixture name


@nb.njit(cache=True, inline="always")
def _prim_sdf(kind, prm, x, y, z):
    if kind == 0:
        return np.sqrt(x * x + y * y + z * z) - prm[0]
    if kind == 1:
        qx, qy, qz = abs(x) - prm[0], abs(y) - prm[1], abs(z) - prm[2]
        ox, oy, oz = max(qx, 0.0), max(qy, 0.0), max(qz, 0.0)
        return np.sqrt(ox * ox + oy * oy + oz * oz) + min(max(qx, max(qy, qz)), 0.0)
    if kind == 2:
        d1 = np.sqrt(x * x + y * y) - prm[0]
        d2 = abs(z) - prm[1]
        o1, o2 = max(d1, 0.0), max(d2, 0.0)
        return np.sqrt(o1 * o1 + o2 * o2) + min(max(d1, d2), 0.0)
    zc = min(max(z, -prm[1]), prm[1])
    dz = z - zc
    return np.sqrt(x * x + y * y + dz * dz) - prm[0]


@nb.njit(cache=True)
def _collides_one(frames, s_frame, s_centre, s_radius, e_frame, e_kind, e_params, e_pose,
                  pair_s, pair_e, world_c, inv_e, clearance):
    """True if any checked (sphere, element) pair is closer than its radius + clearance."""
    S = s_frame.shape[0]
    for i in range(S):
        F = frames[s_frame[i]]
        c = s_centre[i]
        for a in range(3):
            world_c[i, a] = F[a, 0] * c[0] + F[a, 1] * c[1] + F[a, 2] * c[2] + F[a, 3]
    E = e_frame.shape[0]
    for e in range(E):
        F = frames[e_frame[e]]
        G = e_pose[e]
        # element pose P = F G; its inverse (R^T, -R^T t) goes to inv_e[e] (column b of P
        # becomes row b of the inverse), written without a temporary
        t0 = F[0, 0] * G[0, 3] + F[0, 1] * G[1, 3] + F[0, 2] * G[2, 3] + F[0, 3]
        t1 = F[1, 0] * G[0, 3] + F[1, 1] * G[1, 3] + F[1, 2] * G[2, 3] + F[1, 3]
        t2 = F[2, 0] * G[0, 3] + F[2, 1] * G[1, 3] + F[2, 2] * G[2, 3] + F[2, 3]
        for b in range(3):
            p0 = F[0, 0] * G[0, b] + F[0, 1] * G[1, b] + F[0, 2] * G[2, b]
            p1 = F[1, 0] * G[0, b] + F[1, 1] * G[1, b] + F[1, 2] * G[2, b]
            p2 = F[2, 0] * G[0, b] + F[2, 1] * G[1, b] + F[2, 2] * G[2, b]
            inv_e[e, b, 0] = p0
            inv_e[e, b, 1] = p1
            inv_e[e, b, 2] = p2
            inv_e[e, b, 3] = -(p0 * t0 + p1 * t1 + p2 * t2)
    for k in range(pair_s.shape[0]):
        i = pair_s[k]
        e = pair_e[k]
        w = world_c[i]
        M = inv_e[e]
        x = M[0, 0] * w[0] + M[0, 1] * w[1] + M[0, 2] * w[2] + M[0, 3]
        y = M[1, 0] * w[0] + M[1, 1] * w[1] + M[1, 2] * w[2] + M[1, 3]
        z = M[2, 0] * w[0] + M[2, 1] * w[1] + M[2, 2] * w[2] + M[2, 3]
        if _prim_sdf(e_kind[e], e_params[e], x, y, z) < s_radius[i] + clearance:
            return True
    return False


@nb.njit(cache=True, parallel=True)
def _batch_collides(Q, origins, axes, kinds, var, mult, offset, s_frame, s_centre, s_radius,
                    e_frame, e_kind, e_params, e_pose, pair_s, pair_e, out):
    J = origins.shape[0]
    S = s_frame.shape[0]
    E = e_frame.shape[0]
    for n in nb.prange(Q.shape[0]):
        frames = np.empty((J + 1, 4, 4))
        pre = np.empty((J, 4, 4))
        chain_frames(Q[n], origins, axes, kinds, var, mult, offset, frames, pre)
        world_c = np.empty((S, 3))
        inv_e = np.empty((E, 4, 4))
        out[n] = _collides_one(frames, s_frame, s_centre, s_radius, e_frame, e_kind, e_params,
                               e_pose, pair_s, pair_e, world_c, inv_e, 0.0)


class CollisionModel:
    """Self- and fixture-collision checker for a :class:`RobotModel`.

    Parameters
    ----------
    model: the robot chain.
    fixtures: shapes in the base frame (tables, walls, floor, runtime obstacles).
    margin: clearance (m) added to every covering sphere.
    disable_default: drop pairs that already collide at the default configuration.
    """

    def __init__(self, model: RobotModel, fixtures: list[Shape] | None = None,
                 margin: float = 0.01, disable_default: bool = True,
                 ignore: set[frozenset[str]] | None = None) -> None:
        self.model = model
        self.fixtures = list(fixtures or [])
        self.ignore = set(ignore or set())
        self.margin = float(margin)
        el_frame, el_kind, el_params, el_pose, el_owner = [], [], [], [], []
        sp_frame, sp_centre, sp_radius, sp_owner = [], [], [], []
        for g in model.link_geometry:
            for shp in g.shapes:
                kind, prm, pose = exact_primitive(shp)
                pose_f = g.offset @ pose
                el_frame.append(g.frame)
                el_kind.append(kind)
                el_params.append(prm)
                el_pose.append(pose_f)
                el_owner.append(g.link)
                c, r = covering_spheres(kind, prm)
                sp_frame += [g.frame] * len(c)
                sp_centre.append(c @ pose_f[:3, :3].T + pose_f[:3, 3])
                sp_radius.append(r + self.margin)
                sp_owner += [g.link] * len(c)
        n_link_el = len(el_frame)
        for i, fx in enumerate(self.fixtures):
            kind, prm, pose = exact_primitive(fx)
            el_frame.append(0)
            el_kind.append(kind)
            el_params.append(prm)
            el_pose.append(pose)
            el_owner.append(f"fixture:{fx.name or i}")
        self.s_frame = np.array(sp_frame, dtype=np.int64)
        self.s_centre = np.concatenate(sp_centre) if sp_centre else np.zeros((0, 3))
        self.s_radius = np.concatenate(sp_radius) if sp_radius else np.zeros(0)
        self.s_owner = sp_owner
        self.e = _Elements(np.array(el_frame, dtype=np.int64), np.array(el_kind, dtype=np.int64),
                           np.array(el_params, dtype=float).reshape(-1, 3),
                           np.array(el_pose, dtype=float).reshape(-1, 4, 4), el_owner)
        self._n_link_el = n_link_el
        self.link_pairs = self._candidate_pairs()
        self._build_pairs()
        self.default_disabled: set[frozenset[str]] = set()
        if disable_default:
            q0 = self.default_configuration()
            hits = self.colliding_pairs(q0)
            hits = {p for p in hits if not any(n.startswith("fixture:") for n in p)}
            if hits:
                log.info("disabling pairs in contact at the default configuration: %s",
                         sorted(tuple(sorted(p)) for p in hits))
                self.default_disabled = hits
                self.link_pairs = [p for p in self.link_pairs if frozenset(p) not in hits]
                self._build_pairs()

    # ---------------------------------------------------------------- pair selection
    def _candidate_pairs(self) -> list[tuple[str, str]]:
        m = self.model
        frame = {g.link: g.frame for g in m.link_geometry}
        parent_child = set()
        for j in m._robot.joints:
            parent_child.add(frozenset((j.parent, j.child)))
        links = [g.link for g in m.link_geometry]
        pairs = []
        for i, a in enumerate(links):
            for b in links[i + 1:]:
                if frame[a] == frame[b]:
                    continue
                if frozenset((a, b)) in parent_child or frozenset((a, b)) in m.disabled_pairs:
                    continue
                pairs.append((a, b))
        for i in range(self._n_link_el, len(self.e.owner)):
            fx = self.e.owner[i]
            for a in dict.fromkeys(links):
                if frame[a] != 0:
                    pairs.append((a, fx))
        pairs = [p for p in pairs if frozenset(p) not in self.ignore]
        return list(dict.fromkeys(pairs))

    def _build_pairs(self) -> None:
        s_by_owner: dict[str, list[int]] = {}
        for i, o in enumerate(self.s_owner):
            s_by_owner.setdefault(o, []).append(i)
        e_by_owner: dict[str, list[int]] = {}
        for i, o in enumerate(self.e.owner):
            e_by_owner.setdefault(o, []).append(i)
        ps, pe, pair_id = [], [], []
        for k, (a, b) in enumerate(self.link_pairs):
            if b.startswith("fixture:"):
                probe, target = a, b
            else:  # probe with the link that has fewer spheres
                probe, target = (a, b) if len(s_by_owner.get(a, [])) <= len(
                    s_by_owner.get(b, [])) else (b, a)
            for i in s_by_owner.get(probe, []):
                for e in e_by_owner.get(target, []):
                    ps.append(i)
                    pe.append(e)
                    pair_id.append(k)
        self.pair_s = np.array(ps, dtype=np.int64)
        self.pair_e = np.array(pe, dtype=np.int64)
        self.pair_link = np.array(pair_id, dtype=np.int64)

    # ---------------------------------------------------------------- queries
    def default_configuration(self) -> np.ndarray:
        """Zero joint values clipped to the limits (the URDF's reference pose)."""
        return np.clip(np.zeros(self.model.dof), self.model.lower, self.model.upper)

    def kernel_args(self) -> tuple:
        """Arrays for :func:`_collides_one`, in order (after the frames argument)."""
        return (self.s_frame, self.s_centre, self.s_radius, self.e.frame, self.e.kind,
                self.e.params, self.e.pose, self.pair_s, self.pair_e)

    def in_collision(self, q) -> np.ndarray:
        """Boolean ``(N,)`` (or scalar for one configuration): any checked pair collides."""
        Q, single = _configs(self.model, q)
        out = np.zeros(Q.shape[0], dtype=np.bool_)
        o, a, kd, v, m, of, _ = chain_arrays(self.model)
        _batch_collides(Q, o, a, kd, v, m, of, *self.kernel_args(), out)
        return bool(out[0]) if single else out

    def colliding_pairs(self, q) -> set[frozenset[str]]:
        """Names of the link pairs that collide for one configuration (slow path, diagnostics)."""
        from reachgrasp.robots.kinematics import frame_poses

        Q, _ = _configs(self.model, q)
        F = frame_poses(self.model, Q[0])
        wc = np.einsum("sij,sj->si", F[self.s_frame][:, :3, :3], self.s_centre) \
            + F[self.s_frame][:, :3, 3]
        P = F[self.e.frame] @ self.e.pose
        hits = set()
        for k in range(len(self.pair_s)):
            i, e = self.pair_s[k], self.pair_e[k]
            p = np.linalg.solve(P[e], np.append(wc[i], 1.0))[:3]
            d = _prim_sdf(int(self.e.kind[e]), self.e.params[e], p[0], p[1], p[2])
            if d < self.s_radius[i]:
                hits.add(frozenset(self.link_pairs[self.pair_link[k]]))
        return hits

    def with_fixtures(self, extra: list[Shape], margin: float | None = None,
                      ignore: set[frozenset[str]] | None = None) -> CollisionModel:
        """A new checker with ``extra`` fixtures (e.g. runtime obstacles) added.

        ``ignore`` adds (link, ``"fixture:NAME"``) pairs that are not checked, e.g. the hand's
        links against the object it grasps.
        """
        return CollisionModel(self.model, self.fixtures + list(extra),
                              self.margin if margin is None else margin,
                              ignore=self.ignore | set(ignore or set()))

    def against_fixtures(self, names: list[str]) -> CollisionModel:
        """A copy that checks only the robot against the named fixtures (no self pairs):
        a fast first pass for "does this configuration hit the runtime obstacles"."""
        want = {f"fixture:{n}" for n in names}
        sub = copy.copy(self)
        keep = np.array([self.e.owner[e] in want for e in self.pair_e], dtype=bool)
        # only the spheres and elements of the kept pairs (the kernel places all it is given)
        s_idx = np.unique(self.pair_s[keep])
        e_idx = np.unique(self.pair_e[keep])
        sub.s_frame = self.s_frame[s_idx]
        sub.s_centre = self.s_centre[s_idx]
        sub.s_radius = self.s_radius[s_idx]
        sub.s_owner = [self.s_owner[i] for i in s_idx]
        sub.e = _Elements(self.e.frame[e_idx], self.e.kind[e_idx], self.e.params[e_idx],
                          self.e.pose[e_idx], [self.e.owner[i] for i in e_idx])
        sub.pair_s = np.searchsorted(s_idx, self.pair_s[keep]).astype(np.int64)
        sub.pair_e = np.searchsorted(e_idx, self.pair_e[keep]).astype(np.int64)
        sub.pair_link = self.pair_link[keep]
        return sub

    def tip_static_pairs(self) -> tuple[np.ndarray, ...]:
        """Checked pairs between the last chain frame and the base frame (fixtures and the
        robot's own base-fixed links).

        Their outcome depends only on the tip pose, not on the joint values, so IK can
        reject a target before solving. Returns ``(sphere idx, element idx)`` for spheres on
        the last frame against base-frame elements, the same for base-frame spheres against
        elements on the last frame, and the inverse of every element's pose in its own frame
        ``(E, 4, 4)``.
        """
        last = self.model.n_frames - 1
        sf, ef = self.s_frame[self.pair_s], self.e.frame[self.pair_e]
        fwd = (sf == last) & (ef == 0)
        rev = (sf == 0) & (ef == last)
        from reachgrasp.transforms import invert

        inv = invert(self.e.pose) if len(self.e.pose) else np.zeros((0, 4, 4))
        return (self.pair_s[fwd], self.pair_e[fwd], self.pair_s[rev], self.pair_e[rev],
                np.ascontiguousarray(inv))

    def spheres_of(self, links: list[str]) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(frame indices, centres in frame, radii) of the covering spheres of ``links``."""
        idx = [i for i, o in enumerate(self.s_owner) if o in set(links)]
        return self.s_frame[idx], self.s_centre[idx], self.s_radius[idx]
