"""A self-collision matrix by sampling, the way MoveIt's Setup Assistant derives one.

:func:`sample_pair_hits` runs the batched checker of :mod:`reachgrasp.robots.collision` over
many configurations and returns, per checked link pair and configuration, whether the pair
collides (covering spheres, no margin unless given). :func:`collision_matrix` turns that into
disabled pairs with MoveIt's reasons, in MoveIt's order of precedence:

* ``Adjacent``: parent and child across a URDF joint;
* ``Default``: in collision at the default configuration (zero clipped to the limits);
* ``Always``: in collision in at least ``always`` (95 %) of the samples;
* ``Never``: in collision in none of the samples.

Pairs of links on one chain frame move rigidly together and are never checked; they are not
listed. The result merges with an SRDF's own ``disable_collisions`` (their ``reason`` is
kept, ``User`` when it has none) and is written as SRDF text by :func:`srdf_text`.
Configurations in ``model.joint_names`` order (rad or m); base frame, metres.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

import numba as nb
import numpy as np

from reachgrasp.robots.collision import (
    CollisionModel,
    _entries_hit,
    _place_elements,
    _place_spheres,
)
from reachgrasp.robots.kinematics import chain_arrays, chain_frames, configurations
from reachgrasp.robots.model import RobotModel

__all__ = ["REASONS", "CollisionMatrix", "sample_pair_hits", "collision_matrix",
           "sampling_checker", "srdf_text", "srdf_reasons", "DEFAULT_SAMPLES"]

#: MoveIt's reasons, in their order of precedence (``User``: from a given SRDF).
REASONS = ("Adjacent", "Default", "Always", "Never", "User")
#: MoveIt's default sampling density.
DEFAULT_SAMPLES = 10_000


@nb.njit(cache=True, parallel=True)
def _pair_hits(Q, chain, arrays, clearance, out):
    """``out[n, g]``: link-pair group ``g`` collides at configuration ``Q[n]`` (both
    directions where the group holds two, as :func:`~reachgrasp.robots.collision.collides`)."""
    J = chain.origins.shape[0]
    S = arrays.s_frame.shape[0]
    E = arrays.e_frame.shape[0]
    F = arrays.fs_start.shape[0] - 1
    G = arrays.g_start.shape[0] - 1
    for n in nb.prange(Q.shape[0]):
        frames = np.empty((J + 1, 4, 4))
        pre = np.empty((J, 4, 4))
        chain_frames(Q[n], chain, frames, pre)
        world_c = np.empty((S, 3))
        inv_e = np.empty((E, 4, 4))
        for f in range(F):
            _place_spheres(f, frames, arrays, world_c)
            _place_elements(f, frames, arrays, inv_e)
        for g in range(G):
            fb, cb = arrays.g_fb[g], arrays.g_cb[g]
            Fb = frames[fb]
            bx = Fb[0, 0] * cb[0] + Fb[0, 1] * cb[1] + Fb[0, 2] * cb[2] + Fb[0, 3]
            by = Fb[1, 0] * cb[0] + Fb[1, 1] * cb[1] + Fb[1, 2] * cb[2] + Fb[1, 3]
            bz = Fb[2, 0] * cb[0] + Fb[2, 1] * cb[1] + Fb[2, 2] * cb[2] + Fb[2, 3]
            hit = _entries_hit(arrays.pair_s, arrays.pair_e, arrays.g_start[g],
                               arrays.g_start[g + 1], bx, by, bz, arrays.g_rb[g], world_c,
                               inv_e, arrays.s_radius, arrays.e_kind, arrays.e_params,
                               arrays.e_reach, clearance)
            c0, c1 = arrays.c_start[g], arrays.c_start[g + 1]
            if hit and c0 < c1:
                F2, c2 = frames[arrays.c_fb[g]], arrays.c_cb[g]
                qx = F2[0, 0] * c2[0] + F2[0, 1] * c2[1] + F2[0, 2] * c2[2] + F2[0, 3]
                qy = F2[1, 0] * c2[0] + F2[1, 1] * c2[1] + F2[1, 2] * c2[2] + F2[1, 3]
                qz = F2[2, 0] * c2[0] + F2[2, 1] * c2[1] + F2[2, 2] * c2[2] + F2[2, 3]
                hit = _entries_hit(arrays.c_s, arrays.c_e, c0, c1, qx, qy, qz,
                                   arrays.c_rb[g], world_c, inv_e, arrays.s_radius,
                                   arrays.e_kind, arrays.e_params, arrays.e_reach, clearance)
            out[n, g] = hit


def sampling_checker(model: RobotModel, margin: float = 0.0) -> CollisionModel:
    """A checker of every self pair of ``model`` but URDF parent/child pairs (no SRDF, no
    pairs dropped at the default configuration, no fixtures), spheres grown by ``margin`` m."""
    saved = model.disabled_pairs, model.srdf_given
    model.disabled_pairs, model.srdf_given = set(), True
    try:
        return CollisionModel(model, [], margin=margin, disable_default=False)
    finally:
        model.disabled_pairs, model.srdf_given = saved


def sample_pair_hits(col: CollisionModel, Q: np.ndarray, clearance: float = 0.0,
                     chunk: int = 500, progress: Callable[[int], None] | None = None
                     ) -> tuple[list[tuple[str, str]], np.ndarray]:
    """The checked link pairs of ``col`` and ``hits (N, P)``: pair p collides at ``Q[n]``
    (closer than the covering spheres' radii + ``clearance`` m). ``progress(k)`` is called
    after every ``chunk`` configurations with the number done."""
    Q, _ = configurations(col.model, Q)
    arrays = col.arrays()
    starts = arrays.g_start
    G = len(starts) - 1
    group_pair = col.pair_link[starts[:-1]] if G else np.zeros(0, np.int64)
    chain = chain_arrays(col.model)
    out = np.zeros((len(Q), len(col.link_pairs)), dtype=np.bool_)
    buf = np.zeros((min(chunk, len(Q)), G), dtype=np.bool_)
    for a in range(0, len(Q), chunk):
        b = min(a + chunk, len(Q))
        part = buf[:b - a]
        _pair_hits(np.ascontiguousarray(Q[a:b]), chain, arrays, float(clearance), part)
        out[a:b, group_pair] = part
        if progress is not None:
            progress(b)
    return list(col.link_pairs), out


@dataclass(frozen=True)
class CollisionMatrix:
    """Disabled self pairs with their reasons (``disabled``: sorted (link1, link2) ->
    reason), the pairs left checked (``enabled``), the number of ``samples`` and each
    sampled pair's collision fraction (``fraction``)."""

    disabled: dict[tuple[str, str], str]
    enabled: list[tuple[str, str]]
    samples: int
    fraction: dict[tuple[str, str], float] = field(default_factory=dict)

    def counts(self) -> dict[str, int]:
        """Disabled pairs per reason (every reason of :data:`REASONS` listed)."""
        out = dict.fromkeys(REASONS, 0)
        for r in self.disabled.values():
            out[r] = out.get(r, 0) + 1
        return out


def _key(a: str, b: str) -> tuple[str, str]:
    return (a, b) if a <= b else (b, a)


def collision_matrix(model: RobotModel, samples: int = DEFAULT_SAMPLES, seed: int = 0,
                     always: float = 0.95, given: dict[tuple[str, str], str] | None = None,
                     progress: Callable[[int], None] | None = None, margin: float = 0.0
                     ) -> CollisionMatrix:
    """Sample ``samples`` uniform configurations of ``model`` and disable pairs as MoveIt
    does (see module docstring), a pair colliding when closer than ``margin`` m; ``given``
    (pair -> reason) are an SRDF's own disabled pairs, kept disabled. ``progress(k)``
    reports configurations done."""
    col = sampling_checker(model, margin)
    rng = np.random.default_rng(seed)
    Q = model.random_configurations(int(samples), rng)
    pairs, hits = sample_pair_hits(col, Q, progress=progress)
    default = col.colliding_pairs(col.default_configuration())
    frac = hits.mean(axis=0) if len(Q) else np.zeros(len(pairs))
    disabled: dict[tuple[str, str], str] = {}
    geom = {g.link for g in model.link_geometry}
    for j in model._robot.joints:
        if j.parent in geom and j.child in geom:
            disabled[_key(j.parent, j.child)] = "Adjacent"
    fractions = {}
    for p, f in zip(pairs, frac, strict=True):
        k = _key(*p)
        fractions[k] = float(f)
        if k in disabled:
            continue
        if frozenset(p) in default:
            disabled[k] = "Default"
        elif f >= always:
            disabled[k] = "Always"
        elif f == 0:
            disabled[k] = "Never"
    for (a, b), r in (given or {}).items():
        disabled.setdefault(_key(a, b), r if r in REASONS else "User")
    enabled = sorted(_key(*p) for p in pairs if _key(*p) not in disabled)
    return CollisionMatrix(dict(sorted(disabled.items())), enabled, int(len(Q)), fractions)


def srdf_reasons(text: str) -> dict[tuple[str, str], str]:
    """``disable_collisions`` pairs of an SRDF text with their ``reason`` ("" if none)."""
    from lxml import etree

    from reachgrasp.robots.model import parse_srdf

    parse_srdf(text)  # validates: one-line errors for malformed XML or missing links
    root = etree.fromstring(text.encode())
    return {_key(str(el.get("link1")), str(el.get("link2"))): str(el.get("reason") or "")
            for el in root.iter("disable_collisions")}


def srdf_text(robot_name: str, matrix: CollisionMatrix, base_srdf: str | None = None) -> str:
    """SRDF text: ``base_srdf``'s elements (groups, group states, ...) but its
    ``disable_collisions``, followed by every pair of ``matrix`` with its reason."""
    from lxml import etree

    if base_srdf:
        root = etree.fromstring(base_srdf.encode())
        for el in list(root.iter("disable_collisions")):
            el.getparent().remove(el)
    else:
        root = etree.Element("robot", name=robot_name)
    root.append(etree.Comment(f" self-collision matrix: {matrix.samples} random "
                              "configurations sampled by 'reachgrasp robots init' "))
    for (a, b), r in matrix.disabled.items():
        etree.SubElement(root, "disable_collisions", link1=a, link2=b, reason=r)
    etree.indent(root, space="  ")
    return etree.tostring(root, xml_declaration=True, encoding="utf-8",
                          pretty_print=True).decode()


def blocking_pair(col: CollisionModel, Q: np.ndarray) -> tuple[tuple[str, str] | None, float]:
    """The checked pair of ``col`` (self or fixture) in collision in the most of the
    configurations ``Q (N, dof)``, and that fraction; (None, 0.0) when none collides."""
    pairs, hits = sample_pair_hits(col, Q)
    if not len(pairs) or not len(Q):
        return None, 0.0
    frac = hits.mean(axis=0)
    k = int(np.argmax(frac))
    if frac[k] == 0:
        return None, 0.0
    a, b = pairs[k]
    return (a, b.removeprefix("fixture:")), float(frac[k])


def blocking_text(col: CollisionModel, Q: np.ndarray) -> str:
    """``"X with Y in 97% of them"`` for :func:`blocking_pair` (``""`` when none)."""
    p, f = blocking_pair(col, Q)
    return "" if p is None else f"{p[0]} with {p[1]} in {f:.0%} of them"
