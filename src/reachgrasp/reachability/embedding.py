"""Obstacles embedded in a reachability map, kept up to date as they are added, moved, removed.

The embedded map is a function of the plain map and the set of obstacles (robot base frame,
metres), whatever the order of the updates that led to it:

* position rule (the paper's): a cell whose position lies inside an obstacle grown by
  ``margin`` (signed distance < ``margin``) is unreachable for all orientations;
* arm rule (ours, with an :class:`ArmIndex`): each reachable cell has its stored arm
  configurations in a fixed order, the first found at build time and then its alternatives
  (:func:`~reachgrasp.reachability.build.solve_alternatives`). The cell keeps the first of
  them that hits no obstacle (:mod:`~reachgrasp.reachability.arm_check`) as its joint
  solution, and becomes unreachable when every one hits. A cell stays reachable only with a
  configuration checked collision-free against the obstacles; cells that have no stored
  configuration are left to the position rule, and cells the position rule already blocks
  are not checked.

The SDF (method ``"edt"``, the plain map's metric) is kept by an
:class:`~reachgrasp.reachability.sdf_update.IncrementalSdf`.

Updates touch only what can change, in one pass for all the obstacles an update removes and
adds (a move is one of each): cells one of whose configurations before the kept one hits a
removed obstacle, and cells at positions that no obstacle blocks any more, are checked again
from their first configuration; cells whose kept configuration hits an added obstacle move
on from there along their list; the positions inside obstacles follow their count. The SDF
then recomputes the columns with a change.
The result equals a new :class:`SceneEmbedding` of the same obstacles, cell for cell (a
property test checks it).
"""

from __future__ import annotations

import dataclasses
import threading
import time
from dataclasses import dataclass

import numpy as np

from reachgrasp.errors import InputError
from reachgrasp.geometry.packing import primitive_distance
from reachgrasp.geometry.shapes import Shape, shape_to_dict
from reachgrasp.reachability.arm_check import ArmChecker, ObstacleArrays, obstacle_arrays
from reachgrasp.reachability.sdf_update import IncrementalSdf
from reachgrasp.reachability.storage import ReachabilityMap

__all__ = ["ArmIndex", "SceneEmbedding", "EmbeddingUpdate", "plain_sdf"]

_BLOCKED = -2  # a row whose position the position rule blocks: configurations not checked


def plain_sdf(rmap: ReachabilityMap) -> IncrementalSdf:
    """The updatable SDF of ``rmap``'s reachability with the metric of its stored SDF."""
    info = rmap.sdf_info or {}
    return IncrementalSdf(rmap.reachable, rmap.spec, ratio=float(info.get("ratio", 1.0)),
                          res_trans=info.get("res_trans"), res_rot=info.get("res_rot"))


class ArmIndex:
    """The stored configurations of a map's cells for the arm rule, with their links'
    bounding-sphere centres computed once (first configurations at construction, the
    alternatives of a cell when it first needs them).

    Configuration ``k`` of row ``r`` (row = position in ``rmap.joint_indices``) is
    ``joint_values[r]`` for ``k = 0`` and ``joint_alternatives[r, k - 1]`` after that.
    """

    def __init__(self, checker: ArmChecker, rmap: ReachabilityMap) -> None:
        if rmap.joint_values.shape[1] != checker.model.dof:
            raise InputError(f"map joint values have {rmap.joint_values.shape[1]} columns, "
                             f"the robot has {checker.model.dof} joints")
        self.checker = checker
        self.q0 = np.ascontiguousarray(rmap.joint_values, dtype=np.float32)
        alt = rmap.joint_alternatives
        if alt.ndim != 3 or alt.shape[0] != len(self.q0):  # no alternatives stored
            alt = np.zeros((len(self.q0), 0, checker.model.dof), dtype=np.float32)
        self.alt = np.ascontiguousarray(alt, dtype=np.float32)
        self.n_rows = len(self.q0)
        self.n_configs = 1 + self.alt.shape[1]
        self._centres = [checker.link_centres(self.q0)]
        self._grid = checker.centre_grid(self._centres[0])
        L = checker.n_links
        # alternatives' centres on demand (np.empty does not touch memory until written)
        self._alt_centres = np.empty((self.n_rows, max(self.alt.shape[1], 1), L, 3),
                                     dtype=np.float32)
        self._alt_done = np.zeros(self.n_rows, dtype=bool)
        self._lock = threading.Lock()  # the alternatives' centres are filled in lazily
        self.alt_ok = np.ascontiguousarray(np.isfinite(self.alt).all(axis=2)).reshape(
            self.n_rows, self.alt.shape[1])

    def _configs(self, rows: np.ndarray, k: int) -> np.ndarray:
        return self.q0[rows] if k == 0 else self.alt[rows, k - 1]

    def _centres_of(self, rows: np.ndarray, k: int) -> np.ndarray:
        """Bounding-sphere centres of configuration ``k`` of ``rows`` ((n, L, 3))."""
        if k == 0:
            return self._centres[0]
        with self._lock:
            self._fill_alternatives(rows)
        return self._alt_centres[:, k - 1]

    def _fill_alternatives(self, rows: np.ndarray) -> None:
        new = rows[~self._alt_done[rows]]
        if len(new):
            A = self.alt.shape[1]
            Q = self.alt[new].reshape(-1, self.alt.shape[2])
            ok = np.isfinite(Q).all(axis=1)
            c = np.zeros((len(Q), self.checker.n_links, 3), dtype=np.float32)
            c[ok] = self.checker.link_centres(Q[ok].astype(np.float64))
            self._alt_centres[new] = c.reshape(len(new), A, self.checker.n_links, 3)
            self._alt_done[new] = True

    def may_hit_first(self, rows: np.ndarray, obs: ObstacleArrays) -> np.ndarray:
        """Boolean ``(len(rows),)``: configuration 0 of each row may hit an obstacle of
        ``obs`` (False: surely not; the bounding-sphere cull of precomputed centres)."""
        rows = np.asarray(rows, dtype=np.int64)
        if not len(rows) or not len(obs.kind):
            return np.zeros(len(rows), dtype=bool)
        centres = self._centres[0]
        if len(rows) > self.n_rows // 8:  # many rows: visit only those near
            return self.checker.grid_candidates(centres, self._grid, obs)[rows]
        return self.checker.candidates(centres, rows, obs)

    def first_free(self, rows: np.ndarray, start: np.ndarray,
                   obs: ObstacleArrays) -> np.ndarray:
        """For each row, the first configuration ``k >= start`` that exists and hits nothing
        in ``obs`` (-1: none), in one compiled pass."""
        rows = np.asarray(rows, dtype=np.int64)
        start = np.asarray(start, dtype=np.int64)
        cand0 = np.zeros(len(rows), dtype=bool)
        first = start == 0
        if first.any():
            cand0[first] = self.may_hit_first(rows[first], obs)
        return self.checker.first_free(rows, start, cand0, self.q0, self.alt, self.alt_ok,
                                       obs).astype(np.int16)

    def hits(self, rows: np.ndarray, k: int, obs: ObstacleArrays) -> np.ndarray:
        """Boolean ``(len(rows),)``: configuration ``k`` of each row hits an obstacle of
        ``obs``, or does not exist (a missing alternative counts as hitting)."""
        rows = np.asarray(rows, dtype=np.int64)
        out = np.zeros(len(rows), dtype=bool)
        if len(rows) == 0:
            return out
        valid = np.ones(len(rows), dtype=bool) if k == 0 else self.alt_ok[rows, k - 1]
        out[~valid] = True
        if not len(obs.kind):
            return out
        vr = np.flatnonzero(valid)
        centres = self._centres_of(rows[vr], k)
        if k == 0 and len(rows) > self.n_rows // 8:  # many rows: visit only those near
            cand = vr[self.checker.grid_candidates(centres, self._grid, obs)[rows[vr]]]
        else:
            cand = vr[self.checker.candidates(centres, rows[vr], obs)]
        if len(cand):
            Q = self._configs(rows[cand], k).astype(np.float64)
            out[cand] = self.checker.hits(Q, obs)
        return out


@dataclass(frozen=True)
class EmbeddingUpdate:
    """What one update did: cells whose reachability changed, (x, y) columns whose SDF
    passes ran again (of ``columns``), and the wall time (s)."""

    cells_changed: int
    columns_recomputed: int
    columns: int
    seconds: float


class SceneEmbedding:
    """``base`` (a plain map, with its SDF) with ``obstacles`` embedded (see module
    docstring); ``arm`` enables the arm rule; ``sdf``, the plain map's
    :class:`IncrementalSdf` (copied, not changed), saves recomputing its unchanged columns.
    :attr:`rmap` is the embedded map (with SDF).
    Obstacle names must be unique (an unnamed obstacle gets ``obstacle<i>``)."""

    def __init__(self, base: ReachabilityMap, obstacles: list[Shape] | tuple = (),
                 margin: float = 0.0, arm: ArmIndex | None = None,
                 sdf: IncrementalSdf | None = None) -> None:
        if not np.isfinite(margin) or margin < 0:
            raise InputError(f"margin must be a non-negative number, got {margin}")
        t0 = time.perf_counter()
        self.base = base
        self.margin = float(margin)
        self.arm = arm
        spec = base.spec
        shape = spec.shape
        self._n_rot = int(np.prod(shape[3:]))
        ax = spec.axes()
        self._P = np.stack(np.meshgrid(*ax[:3], indexing="ij"), axis=-1).reshape(-1, 3)
        self._shapes: dict[str, Shape] = {}
        self._inside: dict[str, np.ndarray] = {}
        self._count = np.zeros(len(self._P), dtype=np.int32)
        rows = len(base.joint_indices)
        if arm is not None and arm.n_rows != rows:
            raise InputError("the arm index was built for another map")
        # per row: the configuration kept (0 = first), -1 none free, -2 position blocked
        self._choice = np.zeros(rows, dtype=np.int16)
        self._row_pos = base.joint_indices // self._n_rot
        self._arm_ok = np.ones(spec.n_cells, dtype=bool)
        for o in obstacles:
            self._insert(o)
        if arm is not None and self._shapes:
            blocked = self._count[self._row_pos] > 0
            self._set_choice(np.flatnonzero(blocked), np.full(int(blocked.sum()), _BLOCKED,
                                                              np.int16))
            free = np.flatnonzero(~blocked)
            self._set_choice(free, self._first_free(free, np.zeros(len(free), np.int64),
                                                    self._obstacles(), one_pass=True))
        self.reachable = self._reach()
        if sdf is not None:
            if sdf.spec != spec:
                raise InputError("the SDF state belongs to another grid")
            self._sdf = sdf.copy()
            self._sdf.update(self.reachable)
        else:
            info = base.sdf_info or {}
            self._sdf = IncrementalSdf(self.reachable, spec, ratio=float(info.get("ratio", 1.0)),
                                       res_trans=info.get("res_trans"),
                                       res_rot=info.get("res_rot"))
        self.seconds = time.perf_counter() - t0
        self._map: ReachabilityMap | None = None

    # ------------------------------------------------------------------ state
    def copy(self) -> SceneEmbedding:
        """An independent copy (the plain map and the arm index are shared, read-only)."""
        new = object.__new__(SceneEmbedding)
        new.__dict__.update(self.__dict__)
        new._shapes = dict(self._shapes)
        new._inside = dict(self._inside)
        for name in ("_count", "_choice", "_arm_ok", "reachable"):
            setattr(new, name, getattr(self, name).copy())
        new._sdf = self._sdf.copy()
        return new

    @property
    def sdf(self) -> np.ndarray:
        """The embedded map's SDF (float32, grid shape)."""
        return self._sdf.sdf

    @property
    def sdf_info(self) -> dict:
        return dict(self._sdf.info)

    @property
    def obstacles(self) -> list[Shape]:
        """The embedded obstacles, in the order they were added."""
        return list(self._shapes.values())

    def _obstacles(self, shapes: list[Shape] | None = None) -> ObstacleArrays:
        return obstacle_arrays(self.obstacles if shapes is None else shapes)

    def _insert(self, o: Shape) -> Shape:
        if not isinstance(o, Shape):
            raise InputError(f"obstacles must be shapes, got {type(o).__name__}")
        if not o.name:
            o = dataclasses.replace(o, name=f"obstacle{len(self._shapes)}")
        if o.name in self._shapes:
            raise InputError(f"an obstacle named '{o.name}' is already in the scene")
        inside = np.flatnonzero(primitive_distance(o, self._P) < self.margin)
        self._shapes[o.name] = o
        self._inside[o.name] = inside
        self._count[inside] += 1
        return o

    def _reach(self) -> np.ndarray:
        free = np.repeat(self._count == 0, self._n_rot)
        return (self.base.reachable.ravel() & free & self._arm_ok).reshape(self.base.spec.shape)

    def _first_free(self, rows: np.ndarray, start: np.ndarray, obs: ObstacleArrays,
                    one_pass: bool = False) -> np.ndarray:
        """For each row, the first configuration ``k >= start`` that hits nothing (-1: none).

        ``one_pass``: :meth:`ArmIndex.first_free` (one compiled pass, the exact test for
        every alternative), faster for a whole scene, whose rows near the table hit with most
        of their configurations; otherwise one culled pass per configuration index, faster
        for an update, where the bounding-sphere cull of a small obstacle drops most rows."""
        arm = self.arm
        assert arm is not None
        if one_pass:
            return arm.first_free(rows, start, obs)
        out = np.full(len(rows), -1, dtype=np.int16)
        todo = np.ones(len(rows), dtype=bool)
        for k in range(arm.n_configs):
            sel = np.flatnonzero(todo & (start <= k))
            if not len(sel):
                continue
            free = ~arm.hits(rows[sel], k, obs)
            out[sel[free]] = k
            todo[sel[free]] = False
        return out

    # ------------------------------------------------------------------ updates
    def add(self, obstacle: Shape) -> EmbeddingUpdate:
        """Embed one more obstacle."""
        return self.update(add=[obstacle])

    def remove(self, name: str) -> EmbeddingUpdate:
        """Take the obstacle ``name`` out again."""
        return self.update(remove=[name])

    def move(self, name: str, pose: np.ndarray) -> EmbeddingUpdate:
        """Give the obstacle ``name`` a new pose (4x4, robot base frame)."""
        T = np.asarray(pose, dtype=float)
        if T.shape != (4, 4) or not np.all(np.isfinite(T)):
            raise InputError("an obstacle pose must be a finite 4x4 matrix")
        o = self._get(name)
        return self.update(remove=[name], add=[dataclasses.replace(o, pose=T)])

    def _get(self, name: str) -> Shape:
        if name not in self._shapes:
            known = ", ".join(self._shapes) or "none"
            raise InputError(f"no obstacle named '{name}' in the scene (known: {known})")
        return self._shapes[name]

    def update(self, remove: list[str] = (), add: list[Shape] = ()  # type: ignore[assignment]
               ) -> EmbeddingUpdate:
        """Remove the obstacles named ``remove``, then add ``add``; one SDF update."""
        t0 = time.perf_counter()
        gone = [self._get(n) for n in remove]
        if len(set(remove)) != len(remove):
            raise InputError("an obstacle is named twice in one update")
        names = [n for n in self._shapes if n not in set(remove)]
        for o in add:  # check the names before changing anything
            if not isinstance(o, Shape):
                raise InputError(f"obstacles must be shapes, got {type(o).__name__}")
            if o.name and o.name in names:
                raise InputError(f"an obstacle named '{o.name}' is already in the scene")
            names.append(o.name)
        old = self.reachable
        if self.arm is not None:
            self._update_arm(gone, add)
        else:
            for o in gone:
                self._count[self._inside.pop(o.name)] -= 1
                del self._shapes[o.name]
            for o in add:
                self._insert(o)
        self.reachable = self._reach()
        up = self._sdf.update(self.reachable)
        self._map = None
        changed = int(np.count_nonzero(old != self.reachable))
        return EmbeddingUpdate(changed, up.columns_recomputed, up.columns,
                               time.perf_counter() - t0)

    def _set_choice(self, rows: np.ndarray, choice: np.ndarray) -> None:
        self._choice[rows] = choice
        self._arm_ok[self.base.joint_indices[rows]] = choice >= 0

    def _rows_at(self, positions: np.ndarray) -> np.ndarray:
        """Rows whose cell lies at one of the grid ``positions``."""
        if not len(positions):
            return np.zeros(0, np.int64)
        mark = np.zeros(len(self._count), dtype=bool)
        mark[positions] = True
        return np.flatnonzero(mark[self._row_pos])

    def _update_arm(self, gone: list[Shape], add: list[Shape]) -> None:
        """The arm rule after removing ``gone`` and adding ``add``, in one pass.

        With ``c`` a row's kept configuration before the update: its configurations before
        ``c`` all hit a kept obstacle unless one of them hit a removed one, so only rows
        with such a hit (and rows at positions freed) are solved again from their first
        configuration; configuration ``c`` misses every kept obstacle, so a row goes on from
        ``c + 1`` only if ``c`` hits an added one. Rows at blocked positions are blocked."""
        arm = self.arm
        assert arm is not None
        ch = self._choice.astype(np.int64)
        # configurations tried before the one kept (all when none is free; none if blocked)
        tried = np.where(ch == _BLOCKED, 0, np.where(ch < 0, arm.n_configs, ch))
        was_blocked = self._count > 0
        for o in gone:
            self._count[self._inside.pop(o.name)] -= 1
            del self._shapes[o.name]
        added = [self._insert(o) for o in add]
        blocked = self._count > 0
        redo = np.zeros(len(ch), dtype=bool)
        if gone:
            rem = self._obstacles(gone)
            for k in range(arm.n_configs):
                rows = np.flatnonzero((tried > k) & ~redo)
                if len(rows):
                    exists = np.ones(len(rows), bool) if k == 0 else arm.alt_ok[rows, k - 1]
                    redo[rows[arm.hits(rows, k, rem) & exists]] = True
        redo[self._rows_at(np.flatnonzero(was_blocked & ~blocked))] = True
        row_blocked = blocked[self._row_pos]
        newly = np.flatnonzero(row_blocked & (self._choice != _BLOCKED))
        self._set_choice(newly, np.full(len(newly), _BLOCKED, np.int16))
        redo &= ~row_blocked
        more = np.zeros(len(ch), dtype=bool)
        if added:
            new = self._obstacles(added)
            for k in range(arm.n_configs):
                rows = np.flatnonzero((self._choice == k) & ~redo)
                if len(rows):
                    more[rows[arm.hits(rows, k, new)]] = True
        obs = self._obstacles()
        rows = np.flatnonzero(redo)
        if len(rows):
            self._set_choice(rows, self._first_free(rows, np.zeros(len(rows), np.int64), obs))
        rows = np.flatnonzero(more)
        if len(rows):
            self._set_choice(rows, self._first_free(rows, self._choice[rows].astype(np.int64)
                                                    + 1, obs))

    # ------------------------------------------------------------------ result
    @property
    def rmap(self) -> ReachabilityMap:
        """The embedded map: reachability, SDF, and per reachable cell the configuration the
        arm rule kept (no alternatives)."""
        if self._map is None:
            self._map = self._build_map()
        return self._map

    def _build_map(self) -> ReachabilityMap:
        base = self.base
        ji = base.joint_indices
        keep = self.reachable.ravel()[ji] if len(ji) else np.zeros(0, bool)
        rows = np.flatnonzero(keep)
        # np.take: a row gather several times faster than fancy indexing here (a new array)
        q = np.take(base.joint_values, rows, axis=0)
        if self.arm is not None and len(rows):
            ch = self._choice[rows].astype(np.int64)
            alt_rows = np.flatnonzero(ch > 0)
            if len(alt_rows):
                q[alt_rows] = base.joint_alternatives[rows[alt_rows], ch[alt_rows] - 1]
        gone = base.reachable & ~self.reachable
        by_pos = np.repeat(self._count > 0, self._n_rot).reshape(base.spec.shape)
        record = {"obstacles": [shape_to_dict(o) for o in self.obstacles],
                  "margin": self.margin, "hand_spheres": 0,
                  "arm_rule": "stored configurations" if self.arm is not None else None,
                  "cells_removed": int(np.count_nonzero(gone)),
                  "cells_removed_by_arm": int(np.count_nonzero(gone & ~by_pos))}
        build = dict(base.build)
        build["embedded_obstacles"] = list(build.get("embedded_obstacles", [])) + [record]
        dof = base.joint_values.shape[1]
        return dataclasses.replace(
            base, reachable=self.reachable, sdf=self.sdf.copy(), sdf_info=self.sdf_info,
            joint_indices=ji[rows], joint_values=q,
            joint_alternatives=np.zeros((len(rows), 0, dof), np.float32), build=build,
            timings=dict(base.timings, embed_seconds=self.seconds))
