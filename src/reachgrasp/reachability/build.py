"""Offline build of a reachability map (the paper's Algorithm 1), chunked and resumable.

Every grid pose (the reachability link's pose in the robot base frame, metres / ZYX rpy) is
checked with the collision-aware IK of :mod:`reachgrasp.robots.ik`. The grid is cut into
independent *chunks*, one per (x, y) column (all z and orientations), so that:

* chunks run on any :class:`reachgrasp.executors.Pool` (default: in this process with every
  core through numba threads, :class:`~reachgrasp.executors.LocalPool`; on a Ray cluster,
  :class:`~reachgrasp.executors.RayPool`): the pool gets a picklable :class:`ChunkTask` that
  builds its IK solver on first use in each process, and the driver keeps its own copy of
  each result (Ray's object-store buffers are read-only and released at once);
* each finished chunk is written atomically to ``<output>.chunks/`` and a restarted build
  (after Ctrl-C or ``kill -9``) only solves the chunks that are missing;
* the result depends only on the seed: chunk ``c`` uses IK seed ``seed * 1_000_003 + c``, and
  a second pass inside the chunk retries failed cells from the joint solution of a reachable
  neighbour cell (z +- 1 and each angle +- 1, wrapped), so the map is identical whatever the
  number of workers.

After the chunks, :func:`solve_alternatives` stores up to ``alternatives`` further arm
configurations per reachable cell (random restarts, one batch per alternative with its own
seed, near-duplicates dropped), so that the scene's arm rule can usually swap a configuration
that hits an obstacle for another stored one instead of solving IK again.
"""

from __future__ import annotations

import hashlib
import json
import time
from dataclasses import asdict, dataclass, replace
from pathlib import Path

import numpy as np

from reachgrasp.errors import FileFormatError, InputError
from reachgrasp.executors import LocalPool, Pool
from reachgrasp.fileio import atomic_write
from reachgrasp.geometry.shapes import shape_to_dict
from reachgrasp.reachability.grid import GridSpec
from reachgrasp.reachability.storage import ReachabilityMap
from reachgrasp.robots.ik import IKSettings, IKSolver
from reachgrasp.robots.registry import Robot

#: IK budget of the map build: fewer random restarts than a one-off query, because the
#: propagation passes retry every failed cell from its reachable neighbours' solutions.
BUILD_IK_SETTINGS = IKSettings(restarts=6, collision_restarts=12)
#: further arm configurations stored per reachable cell, and the IK budget of each
ALTERNATIVES = 4
ALTERNATIVE_IK_SETTINGS = IKSettings(restarts=2, collision_restarts=4)
#: two configurations closer than this on every joint (rad or m) count as the same
_SAME_Q = 1e-2

__all__ = ["BUILD_IK_SETTINGS", "ALTERNATIVES", "build_key", "ChunkResult",
           "ChunkTask", "solve_chunk", "build_map", "chunk_count",
           "propagate_xy", "solve_alternatives", "with_alternatives"]


@dataclass
class ChunkResult:
    """Outcome of one (x, y) column: reachability and joint values of its cells."""

    chunk: int
    reachable: np.ndarray  # (cells_per_chunk,) bool, C order over (z, roll, pitch, yaw)
    q: np.ndarray  # (cells_per_chunk, dof) float32, NaN where unreachable
    seconds: float


@dataclass
class ChunkTask:
    """``solve_chunk`` of one build as a picklable callable: ``task(chunk_id) -> ChunkResult``.

    The IK solver is not pickled; each process builds its own on the first call.
    """

    robot: Robot
    spec: GridSpec
    seed: int
    settings: IKSettings
    solver: IKSolver | None = None

    def __call__(self, chunk: int) -> ChunkResult:
        if self.solver is None:
            self.solver = IKSolver(self.robot.model, self.robot.collision, self.settings)
        return solve_chunk(self.solver, self.spec, chunk, self.seed)

    def __getstate__(self):
        return {**self.__dict__, "solver": None}


def chunk_count(spec: GridSpec) -> int:
    nx, ny = spec.shape[:2]
    return nx * ny


def _cells_per_chunk(spec: GridSpec) -> int:
    return int(np.prod(spec.shape[2:]))


def _neighbour_seeds(ok: np.ndarray, q: np.ndarray, shape: tuple[int, ...],
                     fresh: np.ndarray) -> np.ndarray:
    """For each cell, the joint values of a ``fresh`` reachable neighbour (NaN row if none).

    Neighbours are z +- 1 (not wrapped) and roll / pitch / yaw +- 1 (wrapped).
    """
    dof = q.shape[1]
    src = (ok & fresh).reshape(shape)
    qg = q.reshape(shape + (dof,))
    seeds = np.full(shape + (dof,), np.nan)
    have = np.zeros(shape, dtype=bool)
    for axis in range(4):
        for step in (1, -1):
            if axis == 0:  # z is not periodic: shift without wrap
                src_ok = np.zeros_like(src)
                src_q = np.full_like(qg, np.nan)
                if step == 1:
                    src_ok[1:], src_q[1:] = src[:-1], qg[:-1]
                else:
                    src_ok[:-1], src_q[:-1] = src[1:], qg[1:]
            else:
                src_ok = np.roll(src, step, axis=axis)
                src_q = np.roll(qg, step, axis=axis)
            take = src_ok & ~have
            seeds[take] = src_q[take]
            have |= take
    return seeds.reshape(-1, dof)


def solve_chunk(solver: IKSolver, spec: GridSpec, chunk: int, seed: int,
                retry_settings: IKSettings | None = None, max_passes: int = 6) -> ChunkResult:
    """Solve every cell of one (x, y) column.

    A plain pass with random restarts, then up to ``max_passes`` propagation passes that
    retry each failed cell from the solution of a neighbour found in the previous pass.
    """
    t0 = time.perf_counter()
    m = _cells_per_chunk(spec)
    flat = np.arange(chunk * m, (chunk + 1) * m, dtype=np.int64)
    T = spec.matrices_of(flat)
    s = seed * 1_000_003 + chunk
    res = solver.solve(T, seed=s)
    ok, q = res.success.copy(), res.q.copy()
    fresh = ok.copy()
    rs = retry_settings or replace(solver.settings, restarts=0, collision_restarts=2)
    for k in range(max_passes):
        if not fresh.any() or ok.all():
            break
        seeds = _neighbour_seeds(ok, q, spec.shape[2:], fresh)
        retry = ~ok & np.all(np.isfinite(seeds), axis=1)
        if not retry.any():
            break
        r2 = solver.solve(T[retry], seeds=seeds[retry], seed=s + 7 * (k + 1), settings=rs)
        idx = np.nonzero(retry)[0]
        fresh = np.zeros_like(ok)
        fresh[idx[r2.success]] = True
        ok[idx] = r2.success
        q[idx[r2.success]] = r2.q[r2.success]
    return ChunkResult(chunk, ok, q.astype(np.float32), time.perf_counter() - t0)


def propagate_xy(solver: IKSolver, spec: GridSpec, reachable: np.ndarray, q: np.ndarray,
                 seed: int, settings: IKSettings, max_passes: int = 4) -> int:
    """Retry unreachable cells from reachable x / y neighbours (across chunks), in place.

    Runs after all chunks, on the assembled map, so it does not depend on how chunks were
    scheduled. Returns the number of cells added.
    """
    shape = spec.shape
    dof = q.shape[1]
    ok = reachable.reshape(shape)
    qg = q.reshape(shape + (dof,))
    fresh = ok.copy()
    added = 0
    for k in range(max_passes):
        seeds = np.full(shape + (dof,), np.nan)
        have = np.zeros(shape, dtype=bool)
        for axis in (0, 1):
            for step in (1, -1):
                src_ok = np.zeros_like(fresh)
                src_q = np.full_like(qg, np.nan)
                a = [slice(None)] * 6
                b = [slice(None)] * 6
                a[axis], b[axis] = (slice(1, None), slice(None, -1)) if step == 1 else \
                    (slice(None, -1), slice(1, None))
                src_ok[tuple(a)] = fresh[tuple(b)]
                src_q[tuple(a)] = qg[tuple(b)]
                take = src_ok & ~have & ~ok
                seeds[take] = src_q[take]
                have |= take
        idx = np.flatnonzero(have)
        if len(idx) == 0:
            break
        T = spec.matrices_of(idx)
        r = solver.solve(T, seeds=seeds.reshape(-1, dof)[idx], seed=seed * 31 + k,
                         settings=settings)
        fresh = np.zeros_like(ok)
        good = idx[r.success]
        fresh.ravel()[good] = True
        ok.ravel()[good] = True
        qg.reshape(-1, dof)[good] = r.q[r.success]
        added += len(good)
        if len(good) == 0:
            break
    return added


def solve_alternatives(solver: IKSolver, spec: GridSpec, flat: np.ndarray, q: np.ndarray,
                       seed: int, alternatives: int = ALTERNATIVES,
                       settings: IKSettings | None = None) -> np.ndarray:
    """Up to ``alternatives`` further configurations ``(len(flat), A, dof)`` float32 of the
    cells ``flat`` (sorted flat indices) whose first configurations are ``q (len(flat), dof)``.

    Alternative ``a`` solves every cell from random restarts in one batch with IK seed
    ``seed * 1_000_003 + 500_000 + 977 * a``; a solution within ``_SAME_Q`` on every joint of one
    already kept becomes a NaN row, as does a failure. Deterministic for a given seed.
    """
    n, dof = len(flat), q.shape[1]
    out = np.full((n, alternatives, dof), np.nan, dtype=np.float32)
    if n == 0 or alternatives == 0:
        return out
    T = spec.matrices_of(flat)
    kept = [np.asarray(q, dtype=np.float32)]
    s = settings or ALTERNATIVE_IK_SETTINGS
    for a in range(alternatives):
        r = solver.solve(T, seed=seed * 1_000_003 + 500_000 + 977 * a, settings=s)
        qa = r.q.astype(np.float32)
        new = r.success.copy()
        for prev in kept:
            new &= ~np.all(np.abs(qa - prev) < _SAME_Q, axis=1)
        qa[~new] = np.nan
        out[:, a] = qa
        kept.append(qa)
    return out


def with_alternatives(rmap: ReachabilityMap, robot: Robot, alternatives: int = ALTERNATIVES,
                      settings: IKSettings | None = None) -> ReachabilityMap:
    """``rmap`` with :func:`solve_alternatives` added for its build seed (the same arrays a
    build with that seed stores, so an older map without them can be brought up to date)."""
    seed = int(rmap.build.get("seed", 0))
    t = time.perf_counter()
    solver = IKSolver(robot.model, robot.collision, settings or BUILD_IK_SETTINGS)
    alt = solve_alternatives(solver, rmap.spec, rmap.joint_indices,
                             rmap.joint_values.astype(np.float64), seed, alternatives)
    build = dict(rmap.build, alternatives=int(alternatives))
    timings = dict(rmap.timings, alternatives_seconds=time.perf_counter() - t)
    return replace(rmap, joint_alternatives=alt, build=build, timings=timings)


def build_key(robot: Robot, spec: GridSpec, seed: int, settings: IKSettings) -> str:
    blob = json.dumps({"model": robot.model.model_hash, "spec": spec.to_dict(), "seed": seed,
                       "ik": asdict(settings), "margin": robot.collision.margin,
                       "fixtures": [shape_to_dict(f) for f in robot.fixtures]},
                      sort_keys=True, default=str)
    return hashlib.sha256(blob.encode()).hexdigest()[:16]


def _write_chunk(d: Path, key: str, r: ChunkResult) -> None:
    with atomic_write(d / f"chunk_{r.chunk:06d}.npz", "wb", what="chunk") as f:
        np.savez(f, key=np.array(key), chunk=r.chunk, reachable=r.reachable, q=r.q,
                 seconds=r.seconds)


def _read_chunks(d: Path, key: str, m: int, dof: int) -> dict[int, ChunkResult]:
    done = {}
    for p in sorted(d.glob("chunk_*.npz")):
        try:
            with np.load(p) as z:
                if str(z["key"]) != key:
                    continue  # from another build: ignore, it will be overwritten
                r = ChunkResult(int(z["chunk"]), z["reachable"].astype(bool),
                                z["q"].astype(np.float32), float(z["seconds"]))
        except Exception:
            continue  # a damaged chunk is simply solved again
        if r.reachable.shape == (m,) and r.q.shape == (m, dof):
            done[r.chunk] = r
    return done


def build_map(robot: Robot, spec: GridSpec, *, seed: int = 0, workers: int | None = None,
              settings: IKSettings | None = None, chunk_dir: str | Path | None = None,
              executor: Pool | None = None, progress: bool = True,
              sdf_method: str = "edt", ratio: float = 1.0,
              alternatives: int = ALTERNATIVES) -> ReachabilityMap:
    """Build the reachability map of ``robot`` over ``spec`` (see module docstring); an
    unbound ``spec`` is bound to the robot's base and reachability link.

    ``chunk_dir`` holds finished chunks for resuming (None: no resume, nothing on disk).
    The returned map carries the SDF (``sdf_method``, ``ratio``), ``alternatives`` further
    configurations per reachable cell and build metadata.
    """
    if alternatives < 0:
        raise InputError(f"alternatives must not be negative, got {alternatives}")
    model = robot.model
    spec = spec.bind_default(model.base, model.tip)  # a preset: this robot's frames
    if spec.link != model.tip or spec.frame != model.base:
        raise InputError(f"grid is for link '{spec.link}' in frame '{spec.frame}' but the robot "
                         f"model is {model.base} -> {model.tip}")
    settings = settings or BUILD_IK_SETTINGS
    t_start = time.perf_counter()
    solver = IKSolver(model, robot.collision, settings)
    n_chunks = chunk_count(spec)
    m = _cells_per_chunk(spec)
    key = build_key(robot, spec, seed, settings)
    done: dict[int, ChunkResult] = {}
    cdir = Path(chunk_dir) if chunk_dir is not None else None
    if cdir is not None:
        if cdir.exists() and not cdir.is_dir():
            raise FileFormatError(f"chunk directory {cdir} exists and is not a directory")
        cdir.mkdir(parents=True, exist_ok=True)
        done = _read_chunks(cdir, key, m, model.dof)
    todo = [c for c in range(n_chunks) if c not in done]
    bar = None
    if progress:
        from tqdm import tqdm

        # one unit more than the cells: the steps after the chunks (xy propagation,
        # alternatives, SDF), so that the bar is full only when the map is
        bar = tqdm(total=n_chunks * m + 1, initial=len(done) * m, unit="cell",
                   unit_scale=True, desc=f"reach {robot.name}", smoothing=0.1)
        bar.set_postfix(reachable=sum(int(r.reachable.sum()) for r in done.values()))
    import numba

    ex = executor or LocalPool(
        getattr(numba.config, "NUMBA_NUM_THREADS") if workers is None else workers)  # noqa: B009
    n_reach = sum(int(r.reachable.sum()) for r in done.values())
    try:
        for _, got in ex.imap_unordered(ChunkTask(robot, spec, seed, settings, solver), todo):
            r = ChunkResult(got.chunk, np.array(got.reachable), np.array(got.q), got.seconds)
            done[r.chunk] = r
            n_reach += int(r.reachable.sum())
            if cdir is not None:
                _write_chunk(cdir, key, r)
            if bar is not None:
                bar.update(m)
                bar.set_postfix(reachable=n_reach)
    except BaseException:
        if bar is not None:
            bar.close()
        raise
    reachable = np.concatenate([done[c].reachable for c in range(n_chunks)])
    q = np.concatenate([done[c].q for c in range(n_chunks)])
    t_xy = time.perf_counter()
    prev = numba.get_num_threads()
    if workers is not None:
        n_max = getattr(numba.config, "NUMBA_NUM_THREADS")  # noqa: B009 (untyped config)
        numba.set_num_threads(max(1, min(int(workers), n_max)))
    try:
        if bar is not None:
            bar.set_description(f"reach {robot.name} (xy propagation)")
        added = propagate_xy(solver, spec, reachable, q, seed,
                             replace(settings, restarts=0, collision_restarts=2))
        if bar is not None:
            bar.set_postfix(reachable=int(reachable.sum()))
            bar.set_description(f"reach {robot.name} (alternatives)")
        flat = np.nonzero(reachable)[0]
        t_alt = time.perf_counter()
        alt = solve_alternatives(solver, spec, flat, q[flat].astype(np.float64), seed,
                                 alternatives)
        alt_seconds = time.perf_counter() - t_alt
    except BaseException:
        if bar is not None:
            bar.close()
        raise
    finally:
        numba.set_num_threads(prev)
    xy_seconds = time.perf_counter() - t_xy
    reachable = reachable.reshape(spec.shape)
    build_seconds = time.perf_counter() - t_start
    rmap = ReachabilityMap(
        spec=spec, reachable=reachable, joint_indices=flat, joint_values=q[flat],
        joint_alternatives=alt,
        joint_names=model.joint_names, robot=robot.name, model_hash=model.model_hash,
        fixtures=[shape_to_dict(f) for f in robot.fixtures],
        build={"seed": seed, "workers": workers, "executor": type(ex).__name__,
               "ik": asdict(settings),
               "collision_margin": robot.collision.margin, "chunks": n_chunks,
               "resumed_chunks": n_chunks - len(todo), "key": key,
               "cells_added_by_xy_propagation": added, "alternatives": int(alternatives)},
        timings={"build_seconds": build_seconds, "alternatives_seconds": alt_seconds,
                 "chunk_seconds_sum": float(sum(r.seconds for r in done.values())),
                 "xy_propagation_seconds": xy_seconds,
                 "cells_per_second": spec.n_cells / build_seconds})
    if bar is None:
        return rmap.with_sdf(method=sdf_method, ratio=ratio)
    try:
        bar.set_description(f"reach {robot.name} (SDF)")
        rmap = rmap.with_sdf(method=sdf_method, ratio=ratio)
        bar.set_description(f"reach {robot.name}")
        bar.set_postfix(reachable=rmap.n_reachable)
        bar.update(bar.total - bar.n)
    finally:
        bar.close()
    return rmap
