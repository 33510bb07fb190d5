"""Where numba keeps the compiled kernels: one directory per source version.

numba invalidates a cached function only when its own file changes, not when a function it
calls from another file does; a stale kernel could then run old code. Before any kernel is
compiled, :func:`configure` points numba's cache at ``$REACHGRASP_CACHE/numba/<key>``
(default ``~/.cache/reachgrasp``), ``key`` hashing the relative path and the content of
every module of the package. Copies with identical sources (a clone and a fresh clone of the
same commit, two worktrees, a CI checkout) share one directory: inside it a kernel lives
under its module's path relative to the package, not under numba's hash of the absolute
path, and its freshness stamp is its file's content, not the modification time (which
differs per clone); see :func:`_install_locator`.

Each copy records the key it last used in ``numba/copies/<copy>`` (``copy`` hashes the
package's resolved path, which the record also holds). A key directory is removed only when
no copy whose package still exists records it, and never while a running process uses it:
each process holds a shared ``flock`` on its directory for its lifetime, and a directory is
removed only under an exclusive one. Directories of the older layout (``<copy>-<key>``) are
left to the versions that made them. A user-set ``NUMBA_CACHE_DIR`` is respected (numba's
own layout there).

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
import functools
import hashlib
import os
import re
import shutil
from pathlib import Path

try:
    import fcntl
except ImportError:  # pragma: no cover - not POSIX
    fcntl = None  # type: ignore[assignment]

#: The directory this process uses, kept open (and share-locked) until the process exits.
_held: dict[str, int] = {}


def source_key(root: Path) -> str:
    """Hash of the package's module paths (relative to ``root``) and contents (16 hex
    digits): equal for copies of the same sources, wherever and whenever they were made."""
    h = hashlib.sha1()
    for p in sorted(root.rglob("*.py")):
        h.update(f"{p.relative_to(root).as_posix()}:".encode())
        h.update(hashlib.sha1(p.read_bytes()).digest())
    return h.hexdigest()[:16]


def copy_key(root: Path) -> str:
    """Hash of the package directory's resolved path (8 hex digits): one per installed copy."""
    return hashlib.sha1(str(root.resolve()).encode()).hexdigest()[:8]


_KEY_DIR = re.compile(r"^[0-9a-f]{16}$")


def configure() -> str | None:
    """Set numba's cache directory for this source tree; returns it (None if left alone)."""
    serialise_saves()
    if os.environ.get("NUMBA_CACHE_DIR"):
        return None
    root = Path(__file__).resolve().parent
    # fileio.cache_root's rule, spelled out: this module is imported first and alone
    base = Path(os.environ.get("REACHGRASP_CACHE", Path.home() / ".cache" / "reachgrasp"))
    base = base / "numba"
    key = source_key(root)
    d = base / key
    for _ in range(3):  # a pruner may remove d between mkdir and the lock: make it again
        try:
            d.mkdir(parents=True, exist_ok=True)
        except OSError:
            return None  # read-only home: numba's default (__pycache__) stays in use
        if _hold(d):
            break
    _record(base, root, key)
    _prune(base, d)
    import numba

    setattr(numba.config, "CACHE_DIR", str(d))  # noqa: B010 (untyped numba config)
    _install_locator(root, str(d))
    return str(d)


def _record(base: Path, root: Path, key: str) -> None:
    """Write ``base/copies/<copy>``: this copy's key and package path (atomically)."""
    copies = base / "copies"
    mark = copies / copy_key(root)
    text = f"{key}\n{root}\n"
    try:
        if mark.is_file() and mark.read_text() == text:
            return
        copies.mkdir(parents=True, exist_ok=True)
        tmp = copies / f".{mark.name}.{os.getpid()}.tmp"
        tmp.write_text(text)
        os.replace(tmp, mark)
    except OSError:
        pass  # unrecorded: this key may be pruned by another copy once unused


def _recorded_keys(base: Path) -> set[str]:
    """Keys recorded by copies whose package still exists (records of removed copies are
    deleted)."""
    keys = set()
    for mark in (base / "copies").glob("*"):
        if mark.name.startswith("."):
            continue
        try:
            key, where = mark.read_text().split("\n")[:2]
        except (OSError, ValueError):
            continue
        if Path(where).is_dir():
            keys.add(key)
        else:
            with contextlib.suppress(OSError):
                mark.unlink()
    return keys


def _prune(base: Path, keep: Path) -> None:
    """Remove the key directories no existing copy records and no process uses."""
    recorded = _recorded_keys(base)
    for old in base.iterdir():
        if (_KEY_DIR.match(old.name) and old.name not in recorded and old != keep
                and old.is_dir()):
            _remove_unused(old)


@functools.cache
def _content_stamp(path: str, mtime_ns: int, size: int) -> str:
    with open(path, "rb") as f:
        return hashlib.sha256(f.read()).hexdigest()


def _install_locator(root: Path, cache_dir: str) -> None:
    """Put the package's kernels at their module's relative path in ``cache_dir``, stamped
    by content (numba's locator for a user cache directory hashes the absolute path and,
    in older numba, stamps by modification time). Other files, and a cache directory
    changed later, keep numba's locators."""
    from numba.core import caching, config

    # numba 0.60 spells these with a leading underscore
    impl = getattr(caching, "CacheImpl", None) or getattr(caching, "_CacheImpl")  # noqa: B009
    if any(getattr(c, "reachgrasp_root", None) == str(root) for c in impl._locator_classes):
        return
    user = (getattr(caching, "UserProvidedCacheLocator", None)
            or getattr(caching, "_UserProvidedCacheLocator"))  # noqa: B009
    top = root.parent

    class PackageLocator(user):  # type: ignore[misc, valid-type]
        reachgrasp_root = str(root)

        def __init__(self, py_func, py_file):
            super().__init__(py_func, py_file)
            rel = Path(py_file).resolve().parent.relative_to(top)
            self._cache_path = os.path.join(config.CACHE_DIR, *rel.parts)

        def get_source_stamp(self):
            st = os.stat(self._py_file)
            return _content_stamp(self._py_file, st.st_mtime_ns, st.st_size)

        @classmethod
        def from_function(cls, py_func, py_file):
            if config.CACHE_DIR != cache_dir:
                return None
            try:
                Path(py_file).resolve().relative_to(root)
            except (ValueError, OSError):
                return None
            return super().from_function(py_func, py_file)

    impl._locator_classes.insert(0, PackageLocator)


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
    cls.save = save  # type: ignore[method-assign]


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


def _hold(d: Path) -> bool:
    """Share-lock ``d`` for the rest of this process (a pruner skips it meanwhile); False
    if ``d`` was removed before the lock was granted."""
    if fcntl is None or str(d) in _held:
        return True
    try:
        fd = os.open(d, os.O_RDONLY)
        fcntl.flock(fd, fcntl.LOCK_SH)
    except OSError:
        return True  # unlockable: used unlocked, as before
    try:
        same = os.fstat(fd).st_ino == os.stat(d).st_ino
    except OSError:
        same = False
    if not same:
        os.close(fd)
        return False
    _held[str(d)] = fd
    return True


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
