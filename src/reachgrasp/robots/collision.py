"""Batched collision checking of a robot chain: self-collision and fixtures.

Every primitive link shape (sphere, box, cylinder, capsule) is kept twice: as an exact
primitive and as a set of *covering spheres* generated from it, each grown by ``margin``
(m). A mesh becomes spheres whose union contains its whole surface
(:mod:`reachgrasp.geometry.mesh_covering`), used on both sides: as elements, and grown by
``margin`` as probes. A link pair collides when a covering sphere of one link comes closer
than its radius to an element of the other; because the spheres contain the shapes, no
configuration whose exact geometry intersects is ever accepted (the covering's excess and
the margin cost a small false-rejection rate, measured in the tests and in
``benchmarks/mesh_collision.py``). Each link pair first tests two bounding spheres (one of
its probes, one of its elements), then each probe against the elements' bounding sphere and
each element's own, before the exact distance; a chain frame's spheres and elements are
placed in the world only when a pair on it gets past the first test.

Checked pairs: links of different chain frames, minus URDF parent/child pairs across a joint,
minus the SRDF's ``disable_collisions`` when the model has an SRDF; without one, minus the
pairs already touching at the default configuration (MoveIt's "Default" rule); plus every
link not on the base frame against each fixture (shapes in the base frame such as tables,
walls, floor). All in metres, base frame.
"""

from __future__ import annotations

import copy
import logging
from dataclasses import dataclass
from typing import NamedTuple

import numba as nb
import numpy as np

from reachgrasp.geometry.covering import covering_spheres
from reachgrasp.geometry.kernels import BOX, SPHERE, local_sdf
from reachgrasp.geometry.packing import primitive_of, primitive_reach
from reachgrasp.geometry.rigid import invert_composed
from reachgrasp.geometry.shapes import Mesh, Shape
from reachgrasp.robots.kinematics import chain_arrays, chain_frames, configurations
from reachgrasp.robots.model import RobotModel

__all__ = ["CollisionModel", "CollisionArrays", "collides"]

log = logging.getLogger(__name__)


class CollisionArrays(NamedTuple):
    """A checker as arrays for the kernels: covering spheres (chain frame ``s_frame (S,)``,
    centre in that frame ``s_centre (S, 3)``, radius with margin ``s_radius (S,)``), exact
    elements (chain frame ``e_frame (E,)``, shape code ``e_kind (E,)``, ``e_params (E, 3)``,
    pose in the chain frame ``e_pose (E, 4, 4)``; fixtures on frame 0, the base) and the
    checked (sphere, element) pairs ``pair_s``, ``pair_e (P,)``, grouped by link pair:
    group g holds entries ``g_start[g]:g_start[g + 1]`` (``g_start (G + 1,)``) and has a
    bounding sphere of its spheres (chain frame ``g_fa (G,)``, centre ``g_ca (G, 3)``,
    radius ``g_ra (G,)``) and one of its elements (``g_fb``, ``g_cb``, ``g_rb``), the
    broad phase of :func:`collides`. Pairs with a mesh link also hold the other direction
    (spheres of the second link against elements of the first), entries ``c_s``, ``c_e``
    ``c_start[g]:c_start[g + 1]`` with a bounding sphere of their elements (``c_fb``,
    ``c_cb``, ``c_rb``): such a pair collides only when both directions hit. The spheres
    on chain frame f are ``fs_idx[fs_start[f]:fs_start[f + 1]]``, its elements
    ``fe_idx[fe_start[f]:fe_start[f + 1]]``; ``e_reach (E,)`` bounds each element's extent
    from its origin (m)."""

    s_frame: np.ndarray
    s_centre: np.ndarray
    s_radius: np.ndarray
    e_frame: np.ndarray
    e_kind: np.ndarray
    e_params: np.ndarray
    e_pose: np.ndarray
    pair_s: np.ndarray
    pair_e: np.ndarray
    g_start: np.ndarray
    g_fa: np.ndarray
    g_ca: np.ndarray
    g_ra: np.ndarray
    g_fb: np.ndarray
    g_cb: np.ndarray
    g_rb: np.ndarray
    c_s: np.ndarray
    c_e: np.ndarray
    c_start: np.ndarray
    c_fb: np.ndarray
    c_cb: np.ndarray
    c_rb: np.ndarray
    fs_idx: np.ndarray
    fs_start: np.ndarray
    fe_idx: np.ndarray
    fe_start: np.ndarray
    e_reach: np.ndarray


@dataclass
class _Elements:
    frame: np.ndarray  # (E,) chain frame index
    kind: np.ndarray  # (E,)
    params: np.ndarray  # (E, 3)
    pose: np.ndarray  # (E, 4, 4) in the chain frame (or base frame for fixtures)
    owner: list[str]  # link or fixture name


@nb.njit(cache=True)
def collides(frames, arrays, world_c, inv_e, clearance):
    """True if any checked (sphere, element) pair of ``arrays`` (:class:`CollisionArrays`) is
    closer than the sphere's radius + ``clearance`` (m), the chain at ``frames (F, 4, 4)``.
    ``world_c (S, 3)`` and ``inv_e (E, 4, 4)`` are scratch arrays; allocates nothing.

    The spheres and elements of a chain frame are placed in the world only when a link
    pair on that frame passes its broad phase (bit masks of the frames placed; chains of
    more than 62 frames place everything first)."""
    F = arrays.fs_start.shape[0] - 1
    done_s = 0
    done_e = 0
    if F > 62:
        for f in range(F):
            _place_spheres(f, frames, arrays, world_c)
            _place_elements(f, frames, arrays, inv_e)
        done_s = -1
        done_e = -1
    g_start = arrays.g_start
    for g in range(g_start.shape[0] - 1):
        # broad phase: the group's two bounding spheres (slack for rounding)
        fa, fb = arrays.g_fa[g], arrays.g_fb[g]
        Fa, ca = frames[fa], arrays.g_ca[g]
        Fb, cb = frames[fb], arrays.g_cb[g]
        bx = Fb[0, 0] * cb[0] + Fb[0, 1] * cb[1] + Fb[0, 2] * cb[2] + Fb[0, 3]
        by = Fb[1, 0] * cb[0] + Fb[1, 1] * cb[1] + Fb[1, 2] * cb[2] + Fb[1, 3]
        bz = Fb[2, 0] * cb[0] + Fb[2, 1] * cb[1] + Fb[2, 2] * cb[2] + Fb[2, 3]
        ax = Fa[0, 0] * ca[0] + Fa[0, 1] * ca[1] + Fa[0, 2] * ca[2] + Fa[0, 3] - bx
        ay = Fa[1, 0] * ca[0] + Fa[1, 1] * ca[1] + Fa[1, 2] * ca[2] + Fa[1, 3] - by
        az = Fa[2, 0] * ca[0] + Fa[2, 1] * ca[1] + Fa[2, 2] * ca[2] + Fa[2, 3] - bz
        d2 = ax * ax + ay * ay + az * az
        reach = arrays.g_ra[g] + arrays.g_rb[g] + clearance + 1e-9
        if d2 >= reach * reach:
            continue
        if not (done_s >> fa) & 1:
            _place_spheres(fa, frames, arrays, world_c)
            done_s |= 1 << fa
        if not (done_e >> fb) & 1:
            _place_elements(fb, frames, arrays, inv_e)
            done_e |= 1 << fb
        if not _entries_hit(arrays.pair_s, arrays.pair_e, g_start[g], g_start[g + 1], bx, by,
                            bz, arrays.g_rb[g], world_c, inv_e, arrays.s_radius,
                            arrays.e_kind, arrays.e_params, arrays.e_reach, clearance):
            continue
        c0, c1 = arrays.c_start[g], arrays.c_start[g + 1]
        if c0 == c1:
            return True
        fc = arrays.c_fb[g]
        if not (done_s >> fb) & 1:  # the other way: spheres of the second link's frame
            _place_spheres(fb, frames, arrays, world_c)
            done_s |= 1 << fb
        if not (done_e >> fc) & 1:
            _place_elements(fc, frames, arrays, inv_e)
            done_e |= 1 << fc
        F2, c2 = frames[fc], arrays.c_cb[g]
        qx = F2[0, 0] * c2[0] + F2[0, 1] * c2[1] + F2[0, 2] * c2[2] + F2[0, 3]
        qy = F2[1, 0] * c2[0] + F2[1, 1] * c2[1] + F2[1, 2] * c2[2] + F2[1, 3]
        qz = F2[2, 0] * c2[0] + F2[2, 1] * c2[1] + F2[2, 2] * c2[2] + F2[2, 3]
        if _entries_hit(arrays.c_s, arrays.c_e, c0, c1, qx, qy, qz, arrays.c_rb[g], world_c,
                        inv_e, arrays.s_radius, arrays.e_kind, arrays.e_params, arrays.e_reach,
                        clearance):
            return True
    return False


@nb.njit(cache=True)
def _place_spheres(f, frames, arrays, world_c):
    """Centres of the spheres on chain frame ``f`` in the world, into ``world_c``."""
    F = frames[f]
    for k in range(arrays.fs_start[f], arrays.fs_start[f + 1]):
        i = arrays.fs_idx[k]
        c = arrays.s_centre[i]
        for a in range(3):
            world_c[i, a] = F[a, 0] * c[0] + F[a, 1] * c[1] + F[a, 2] * c[2] + F[a, 3]


@nb.njit(cache=True)
def _place_elements(f, frames, arrays, inv_e):
    """Inverse world poses of the elements on chain frame ``f``, into ``inv_e``."""
    F = frames[f]
    for k in range(arrays.fe_start[f], arrays.fe_start[f + 1]):
        e = arrays.fe_idx[k]
        # element pose P = F G (G its pose on the frame); rows 0-2 of inv_e[e]: P^-1
        t0, t1, t2 = invert_composed(F, arrays.e_pose[e], inv_e[e])
        inv_e[e, 3, 0] = t0  # the element's origin in the world (row 3 is free)
        inv_e[e, 3, 1] = t1
        inv_e[e, 3, 2] = t2


@nb.njit(cache=True, inline="always")
def _entries_hit(pair_s, pair_e, start, end, bx, by, bz, b_radius, world_c, inv_e, s_radius,
                 e_kind, e_params, e_reach, clearance):
    """True if an entry ``start:end`` (sphere, element) is closer than the sphere's radius
    + ``clearance``; ``(bx, by, bz)`` and ``b_radius`` bound the entries' elements (world).
    An element whose bounding sphere (origin ``inv_e[e, 3, :3]``, radius ``e_reach[e]``)
    the sphere cannot reach is skipped before its exact distance."""
    rb = b_radius + clearance + 1e-9
    k = start
    while k < end:
        i = pair_s[k]
        w = world_c[i]
        dx, dy, dz = w[0] - bx, w[1] - by, w[2] - bz
        lim = s_radius[i] + rb
        if dx * dx + dy * dy + dz * dz >= lim * lim:  # this sphere misses every element
            while k < end and pair_s[k] == i:
                k += 1
            continue
        e = pair_e[k]
        M = inv_e[e]
        dx, dy, dz = w[0] - M[3, 0], w[1] - M[3, 1], w[2] - M[3, 2]
        lim = s_radius[i] + e_reach[e] + clearance + 1e-9
        if dx * dx + dy * dy + dz * dz >= lim * lim:
            k += 1
            continue
        x = M[0, 0] * w[0] + M[0, 1] * w[1] + M[0, 2] * w[2] + M[0, 3]
        y = M[1, 0] * w[0] + M[1, 1] * w[1] + M[1, 2] * w[2] + M[1, 3]
        z = M[2, 0] * w[0] + M[2, 1] * w[1] + M[2, 2] * w[2] + M[2, 3]
        if local_sdf(e_kind[e], e_params[e], x, y, z) < s_radius[i] + clearance:
            return True
        k += 1
    return False


@nb.njit(cache=True, parallel=True)
def _batch_collides(Q, chain, arrays, out):
    J = chain.origins.shape[0]
    S = arrays.s_frame.shape[0]
    E = arrays.e_frame.shape[0]
    for n in nb.prange(Q.shape[0]):
        frames = np.empty((J + 1, 4, 4))
        pre = np.empty((J, 4, 4))
        chain_frames(Q[n], chain, frames, pre)
        world_c = np.empty((S, 3))
        inv_e = np.empty((E, 4, 4))
        out[n] = collides(frames, arrays, world_c, inv_e, 0.0)


@nb.njit(cache=True)
def _group_spheres(start, members, frame, centre, radius, out_frame, out_centre, out_radius):
    """Per run ``start[g]:start[g + 1]`` of ``members`` (indices of spheres or elements):
    the frame of its lowest member, and a sphere (mean centre, m) holding every distinct
    member's sphere (``centre``, ``radius``). An empty run keeps its zeros."""
    for g in range(start.shape[0] - 1):
        if start[g + 1] == start[g]:
            continue
        u = np.unique(members[start[g]:start[g + 1]])
        out_frame[g] = frame[u[0]]
        cx = cy = cz = 0.0
        for i in u:
            cx += centre[i, 0]
            cy += centre[i, 1]
            cz += centre[i, 2]
        cx, cy, cz = cx / u.shape[0], cy / u.shape[0], cz / u.shape[0]
        r = 0.0
        for i in u:
            dx, dy, dz = centre[i, 0] - cx, centre[i, 1] - cy, centre[i, 2] - cz
            r = max(r, np.sqrt(dx * dx + dy * dy + dz * dz) + radius[i])
        out_centre[g, 0], out_centre[g, 1], out_centre[g, 2] = cx, cy, cz
        out_radius[g] = r


class CollisionModel:
    """Self- and fixture-collision checker for a :class:`RobotModel`.

    Parameters
    ----------
    model: the robot chain.
    fixtures: shapes in the base frame (tables, walls, floor, runtime obstacles).
    margin: clearance (m) added to every covering sphere.
    disable_default: without an SRDF, drop pairs that already collide at the default
        configuration (with an SRDF, its ``disable_collisions`` decide alone).
    ignore: (link, link) or (link, ``"fixture:NAME"``) pairs that are not checked.
    mesh_spheres: at most this many covering spheres per mesh
        (:func:`~reachgrasp.geometry.mesh_covering.mesh_covering_spheres`); 0 keeps a mesh
        as its oriented bounding box and that box's covering spheres.
    """

    def __init__(self, model: RobotModel, fixtures: list[Shape] | None = None,
                 margin: float = 0.01, disable_default: bool = True,
                 ignore: set[frozenset[str]] | None = None, mesh_spheres: int = 16) -> None:
        self.model = model
        self.mesh_spheres = int(mesh_spheres)
        self.fixtures = list(fixtures or [])
        self.ignore = set(ignore or set())
        self.margin = float(margin)
        el_frame, el_kind, el_params, el_pose, el_owner = [], [], [], [], []
        sp_frame, sp_centre, sp_radius, sp_owner = [], [], [], []
        for g in model.link_geometry:
            for shp in g.shapes:
                if isinstance(shp, Mesh) and self.mesh_spheres > 0:  # spheres on both sides
                    c, r, box_pose, box_half = shp.covering(self.mesh_spheres)
                    pose_f = g.offset @ shp.pose
                    cf = c @ pose_f[:3, :3].T + pose_f[:3, 3]
                    for ck, rk, bp, bh in zip(cf, r, box_pose, box_half, strict=True):
                        # as an element, each part of the surface takes the smaller of its
                        # sphere and its box
                        T = np.eye(4)
                        T[:3, 3] = ck
                        box = 8 * np.prod(bh) < 4 / 3 * np.pi * rk ** 3
                        el_frame.append(g.frame)
                        el_kind.append(BOX if box else SPHERE)
                        el_params.append(bh.copy() if box else np.array([rk, 0.0, 0.0]))
                        el_pose.append(pose_f @ bp if box else T)
                        el_owner.append(g.link)
                    sp_frame += [g.frame] * len(c)
                    sp_centre.append(cf)
                    sp_radius.append(r + self.margin)
                    sp_owner += [g.link] * len(c)
                    continue
                kind, prm, pose = primitive_of(shp)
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
            kind, prm, pose = primitive_of(fx)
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
        if disable_default and not model.srdf_given:
            q0 = self.default_configuration()
            # a pair whose covering touches one way at the zero pose counts as touching
            hits = self.colliding_pairs(q0, both_ways=False)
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
        meshy = {g.link for g in self.model.link_geometry
                 if self.mesh_spheres > 0 and any(isinstance(x, Mesh) for x in g.shapes)}
        ps, pe, pair_id, cs, ce, conf_id = [], [], [], [], [], []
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
            if not b.startswith("fixture:") and (a in meshy or b in meshy):
                # the other way round too: both directions are conservative, so a pair
                # collides only when both find a hit
                for i in s_by_owner.get(target, []):
                    for e in e_by_owner.get(probe, []):
                        cs.append(i)
                        ce.append(e)
                        conf_id.append(k)
        self.pair_s = np.array(ps, dtype=np.int64)
        self.pair_e = np.array(pe, dtype=np.int64)
        self.pair_link = np.array(pair_id, dtype=np.int64)
        self.conf_s = np.array(cs, dtype=np.int64)
        self.conf_e = np.array(ce, dtype=np.int64)
        self.conf_link = np.array(conf_id, dtype=np.int64)

    # ---------------------------------------------------------------- queries
    def default_configuration(self) -> np.ndarray:
        """Zero joint values clipped to the limits (the URDF's reference pose)."""
        return np.clip(np.zeros(self.model.dof), self.model.lower, self.model.upper)

    def arrays(self) -> CollisionArrays:
        """This checker's arrays for :func:`collides`."""
        return CollisionArrays(self.s_frame, self.s_centre, self.s_radius, self.e.frame,
                               self.e.kind, self.e.params, self.e.pose, self.pair_s,
                               self.pair_e, *self._group_arrays(), *self._element_index())

    def _element_index(self) -> tuple[np.ndarray, ...]:
        """Spheres and elements by chain frame, and the elements' reach (see
        :class:`CollisionArrays`), computed once per element set."""
        if getattr(self, "_eidx_for", None) is not self.e:
            F = self.model.n_frames
            out = []
            for frame in (np.asarray(self.s_frame, np.int64),
                          np.asarray(self.e.frame, np.int64)):
                idx = np.argsort(frame, kind="stable").astype(np.int64)
                start = np.searchsorted(frame[idx], np.arange(F + 1)).astype(np.int64)
                out += [idx, start]
            out.append(primitive_reach(self.e.kind, self.e.params))
            self._eidx = tuple(out)
            self._eidx_for = self.e  # held: identity stays valid while cached
        return self._eidx

    def _group_arrays(self) -> tuple[np.ndarray, ...]:
        key = (id(self.pair_link), len(self.pair_link))
        if getattr(self, "_garr_key", None) != key:
            self._garr = self._groups()
            self._garr_key = key
        return self._garr

    def _groups(self) -> tuple[np.ndarray, ...]:
        """Runs of equal ``pair_link`` and their two bounding spheres (see
        :class:`CollisionArrays`)."""
        pl = self.pair_link
        cut = np.flatnonzero(np.diff(pl)) + 1 if len(pl) else np.zeros(0, np.int64)
        start = np.concatenate([[0], cut, [len(pl)]]).astype(np.int64) if len(pl) \
            else np.zeros(1, np.int64)
        G = len(start) - 1
        reach = primitive_reach(self.e.kind, self.e.params)
        t = np.ascontiguousarray(self.e.pose[:, :3, 3])
        e_frame = np.asarray(self.e.frame, np.int64)
        s_frame = np.asarray(self.s_frame, np.int64)
        fa, fb = np.zeros(G, np.int64), np.zeros(G, np.int64)
        ca, cb = np.zeros((G, 3)), np.zeros((G, 3))
        ra, rb = np.zeros(G), np.zeros(G)
        _group_spheres(start, self.pair_s, s_frame, self.s_centre, self.s_radius, fa, ca, ra)
        _group_spheres(start, self.pair_e, e_frame, t, reach, fb, cb, rb)
        # the other direction's entries of each group's link pair, in entry order
        conf_link = np.asarray(getattr(self, "conf_link", np.zeros(0, np.int64)), np.int64)
        c_s = np.asarray(getattr(self, "conf_s", np.zeros(0, np.int64)), np.int64)
        c_e = np.asarray(getattr(self, "conf_e", np.zeros(0, np.int64)), np.int64)
        order = np.argsort(conf_link, kind="stable")
        keys = pl[start[:-1]] if G else np.zeros(0, np.int64)
        lo = np.searchsorted(conf_link[order], keys, side="left")
        hi = np.searchsorted(conf_link[order], keys, side="right")
        c_start = np.concatenate([[0], np.cumsum(hi - lo)]).astype(np.int64)
        sel = (np.concatenate([order[a:b] for a, b in zip(lo, hi, strict=True)])
               if G else np.zeros(0, np.int64)).astype(np.int64)
        cs, ce = c_s[sel], c_e[sel]
        c_fb, c_cb, c_rb = np.zeros(G, np.int64), np.zeros((G, 3)), np.zeros(G)
        _group_spheres(c_start, ce, e_frame, t, reach, c_fb, c_cb, c_rb)
        return start, fa, ca, ra, fb, cb, rb, cs, ce, c_start, c_fb, c_cb, c_rb

    def in_collision(self, q) -> np.ndarray | bool:
        """Boolean ``(N,)`` (or scalar for one configuration): any checked pair collides."""
        Q, single = configurations(self.model, q)
        out = np.zeros(Q.shape[0], dtype=np.bool_)
        _batch_collides(Q, chain_arrays(self.model), self.arrays(), out)
        return bool(out[0]) if single else out

    def colliding_pairs(self, q, both_ways: bool = True) -> set[frozenset[str]]:
        """Names of the link pairs that collide for one configuration (slow path, diagnostics).

        ``both_ways=False``: a pair that holds both directions counts on its first one alone
        (the zero-pose rule's looser reading of "touching")."""
        from reachgrasp.robots.kinematics import frame_poses

        Q, _ = configurations(self.model, q)
        F = frame_poses(self.model, Q[0])
        wc = np.einsum("sij,sj->si", F[self.s_frame][:, :3, :3], self.s_centre) \
            + F[self.s_frame][:, :3, 3]
        P = F[self.e.frame] @ self.e.pose

        def hit_ids(ps, pe, link):
            out = set()
            for k in range(len(ps)):
                i, e = ps[k], pe[k]
                p = np.linalg.solve(P[e], np.append(wc[i], 1.0))[:3]
                if local_sdf(int(self.e.kind[e]), self.e.params[e], p[0], p[1], p[2]) \
                        < self.s_radius[i]:
                    out.add(int(link[k]))
            return out

        one_way = hit_ids(self.pair_s, self.pair_e, self.pair_link)
        if not both_ways:
            return {frozenset(self.link_pairs[k]) for k in one_way}
        both = set(self.conf_link.tolist())
        other_way = hit_ids(self.conf_s, self.conf_e, self.conf_link)
        return {frozenset(self.link_pairs[k]) for k in one_way
                if k not in both or k in other_way}

    def with_fixtures(self, extra: list[Shape], margin: float | None = None,
                      ignore: set[frozenset[str]] | None = None) -> CollisionModel:
        """A new checker with ``extra`` fixtures (e.g. runtime obstacles) added.

        ``ignore`` adds (link, ``"fixture:NAME"``) pairs that are not checked, e.g. the hand's
        links against the object it grasps. With the same margin the link spheres and the
        pairs disabled at the default configuration are reused (fixture pairs are never
        disabled), so the result equals a new model built with all the fixtures.
        """
        if margin is not None and float(margin) != self.margin:
            return CollisionModel(self.model, self.fixtures + list(extra), margin,
                                  ignore=self.ignore | set(ignore or set()),
                                  mesh_spheres=self.mesh_spheres)
        new = copy.copy(self)
        new.fixtures = self.fixtures + list(extra)
        new.ignore = self.ignore | set(ignore or set())
        frames, kinds, params, poses, owners = [], [], [], [], []
        for i, fx in enumerate(extra, start=len(self.fixtures)):
            kind, prm, pose = primitive_of(fx)
            frames.append(0)
            kinds.append(kind)
            params.append(prm)
            poses.append(pose)
            owners.append(f"fixture:{fx.name or i}")
        e = self.e
        new.e = _Elements(np.concatenate([e.frame, np.array(frames, dtype=np.int64)]),
                          np.concatenate([e.kind, np.array(kinds, dtype=np.int64)]),
                          np.concatenate([e.params, np.array(params, float).reshape(-1, 3)]),
                          np.concatenate([e.pose, np.array(poses, float).reshape(-1, 4, 4)]),
                          e.owner + owners)
        new.link_pairs = [p for p in new._candidate_pairs()
                          if frozenset(p) not in self.default_disabled]
        new._build_pairs()
        return new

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
        sub.conf_s = sub.conf_e = sub.conf_link = np.zeros(0, np.int64)  # fixtures: one way
        sub._garr_key = (-1, -1)
        return sub

    def tip_static_pairs(self) -> tuple[np.ndarray, ...]:
        """Checked pairs between the last chain frame and the base frame (fixtures and the
        robot's own base-fixed links).

        Their outcome depends only on the tip pose, not on the joint values, so IK can
        reject a target before solving. Returns ``(sphere idx, element idx)`` for spheres on
        the last frame against base-frame elements, the same for base-frame spheres against
        elements on the last frame, and the inverse of every element's pose in its own frame
        ``(E, 4, 4)``. Link pairs checked both ways (a mesh link) are left out: one
        direction's hit alone does not make them collide, so :func:`collides` decides them.
        """
        last = self.model.n_frames - 1
        sf, ef = self.s_frame[self.pair_s], self.e.frame[self.pair_e]
        one_way = ~np.isin(self.pair_link, self.conf_link)
        fwd = (sf == last) & (ef == 0) & one_way
        rev = (sf == 0) & (ef == last) & one_way
        from reachgrasp.transforms import invert

        inv = invert(self.e.pose) if len(self.e.pose) else np.zeros((0, 4, 4))
        return (self.pair_s[fwd], self.pair_e[fwd], self.pair_s[rev], self.pair_e[rev],
                np.ascontiguousarray(inv))

    def spheres_of(self, links: list[str]) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(frame indices, centres in frame, radii) of the covering spheres of ``links``."""
        idx = [i for i, o in enumerate(self.s_owner) if o in set(links)]
        return self.s_frame[idx], self.s_centre[idx], self.s_radius[idx]
