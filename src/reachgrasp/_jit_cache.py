"""Where numba keeps the compiled kernels: one directory per installed copy and source version.

numba invalidates a cached function only when its own file changes, not when a function it
calls from another file does; a stale kernel could then run old code. Before any kernel is
compiled, :func:`configure` points numba's cache at
``$REACHGRASP_CACHE/numba/<copy>-<key>`` (default ``~/.cache/reachgrasp``): ``copy`` hashes
the package's own path (a second clone, a ``git worktree`` or a release beside a dev checkout
each get their own), ``key`` the path, size and modification time of every module. Only the
older keys of the same copy are removed, never another copy's kernels, and never a key that
a running process still uses: each process holds a shared ``flock`` on its directory for
its lifetime, and a directory is removed only under an exclusive one. A user-set
``NUMBA_CACHE_DIR`` is respected.

Processes that compile into one directory at once (``reachgrasp warmup``'s workers, two
first runs) each save their kernels there. numba's own save reads a kernel's index, picks a
free data file number and writes both, unlocked: two processes saving two specialisations
of one kernel could both pick number 1, so that one index entry named the other's machine
code. :func:`serialise_saves` makes each save hold an exclusive ``flock`` on
``.save.lock`` in that directory; loads need none (both files are replaced atomically, and
an entry whose data file is missing is a cache miss).
"""

from __future__ import annotations

import contextlib
import hashlib
import os
import shutil
from pathlib import Path

try:
    import fcntl
except ImportError:  # pragma: no cover - not POSIX
    fcntl = None  # type: ignore[assignment]

#: The directory this process uses, kept open (and share-locked) until the process exits.
_held: dict[str, int] = {}


def source_key(root: Path) -> str:
    """Hash of the package's module paths, sizes and modification times (16 hex digits)."""
    h = hashlib.sha1()
    for p in sorted(root.rglob("*.py")):
        st = p.stat()
        h.update(f"{p.relative_to(root)}:{st.st_size}:{st.st_mtime_ns};".encode())
    return h.hexdigest()[:16]


def copy_key(root: Path) -> str:
    """Hash of the package directory's resolved path (8 hex digits): one per installed copy."""
    return hashlib.sha1(str(root.resolve()).encode()).hexdigest()[:8]


def configure() -> str | None:
    """Set numba's cache directory for this source tree; returns it (None if left alone)."""
    serialise_saves()
    if os.environ.get("NUMBA_CACHE_DIR"):
        return None
    root = Path(__file__).resolve().parent
    # fileio.cache_root's rule, spelled out: this module is imported first and alone
    base = Path(os.environ.get("REACHGRASP_CACHE", Path.home() / ".cache" / "reachgrasp"))
    base = base / "numba"
    copy = copy_key(root)
    d = base / f"{copy}-{source_key(root)}"
    try:
        d.mkdir(parents=True, exist_ok=True)
    except OSError:
        return None  # read-only home: numba's default (__pycache__) stays in use
    _hold(d)
    for old in base.glob(f"{copy}-*"):
        if old.is_dir() and old != d:
            _remove_unused(old)
    import numba

    setattr(numba.config, "CACHE_DIR", str(d))  # noqa: B010 (untyped numba config)
    return str(d)


def serialise_saves() -> None:
    """Make numba's cache saves exclusive between processes (see the module docstring);
    idempotent."""
    from numba.core import caching

    cls = caching.IndexDataCacheFile
    if getattr(cls.save, "_serialised", False) or fcntl is None:
        return
    unlocked = cls.save

    def save(self, key, data):
        with _exclusive(Path(self._cache_path) / ".save.lock"):
            unlocked(self, key, data)

    save._serialised = True  # type: ignore[attr-defined]
    save.__doc__ = unlocked.__doc__
    cls.save = save


@contextlib.contextmanager
def _exclusive(lock: Path):
    """Hold an exclusive ``flock`` on ``lock`` (created if missing) meanwhile; without one
    (an unwritable directory) the block runs unlocked, as numba's save would."""
    try:
        fd = os.open(lock, os.O_RDWR | os.O_CREAT, 0o666)
    except OSError:
        yield
        return
    try:
        fcntl.flock(fd, fcntl.LOCK_EX)
        yield
    finally:
        os.close(fd)  # closing releases the lock


def _hold(d: Path) -> None:
    """Share-lock ``d`` for the rest of this process (a pruner skips it meanwhile)."""
    if fcntl is None or str(d) in _held:
        return
    try:
        fd = os.open(d, os.O_RDONLY)
        fcntl.flock(fd, fcntl.LOCK_SH)
    except OSError:
        return
    _held[str(d)] = fd


def _remove_unused(old: Path) -> bool:
    """Remove a stale key directory unless a running process holds it; True if removed."""
    if fcntl is None:  # pragma: no cover - not POSIX
        shutil.rmtree(old, ignore_errors=True)
        return True
    try:
        fd = os.open(old, os.O_RDONLY)
    except OSError:
        return False
    try:
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:
            return False  # in use by a process that imported the older source
        shutil.rmtree(old, ignore_errors=True)
        return True
    finally:
        with contextlib.suppress(OSError):
            os.close(fd)
