"""Output files: checked before the work, written atomically with the user's umask, locked.

* :func:`check_output` tells, in the first second of a command, whether a file can be
  written at a path (its folder exists, is a folder, accepts new files; the path is not a
  folder) by creating and removing a probe file there.
* :func:`atomic_write` writes through a temporary file in the target folder, ``fsync`` and
  ``os.replace``: readers see the old file or the complete new one, never a part. The new
  file gets the permissions of a plain ``open()``: ``0o666`` less the process umask.
* :func:`file_lock` is an exclusive advisory lock (``fcntl.flock``) on ``PATH.lock``, held by
  one process at a time; the others wait. The kernel drops it when its holder exits, even
  after ``kill -9`` (the stale file is then simply locked again). Where ``fcntl`` is missing
  (Windows) it is a no-op.
* :func:`read_yaml` reads a YAML input file with one-line errors (:func:`parse_yaml`
  parses YAML text, with the C parser where there is one).
* :func:`read_json` reads a JSON input file with one-line errors (grasp files, run files).
* :func:`jsonable` turns metadata with numpy values into plain JSON (map headers, service
  answers).
* :func:`cache_root` is the folder every cache of the package lives under.
"""

from __future__ import annotations

import contextlib
import errno
import os
import tempfile
import time
import zipfile
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import IO, Any

import numpy as np

from reachgrasp.errors import InputError

try:
    import fcntl
except ImportError:  # pragma: no cover - not POSIX
    fcntl = None  # type: ignore[assignment]

__all__ = ["check_output", "atomic_write", "file_mode", "file_lock", "LockInfo", "jsonable",
           "read_yaml", "parse_yaml", "read_json", "cache_root", "DAMAGED"]

#: What reading a damaged or partial cache file raises (``np.load`` of a truncated or
#: foreign ``.npz``, a missing member, a bad header): the caches recompute on these.
DAMAGED = (OSError, KeyError, ValueError, TypeError, EOFError, zipfile.BadZipFile)


def cache_root() -> Path:
    """The folder of reachgrasp's caches: ``$REACHGRASP_CACHE``, default
    ``~/.cache/reachgrasp`` (not created here)."""
    return Path(os.environ.get("REACHGRASP_CACHE", Path.home() / ".cache" / "reachgrasp"))


def _reason(exc: OSError) -> str:
    return {errno.EACCES: "permission denied", errno.EPERM: "permission denied",
            errno.EROFS: "read-only file system", errno.ENOSPC: "no space left on the device",
            errno.EDQUOT: "disk quota exceeded"}.get(exc.errno or 0,
                                                     exc.strerror or type(exc).__name__)


def check_output(path: str | Path, what: str = "output") -> Path:
    """``path`` as a :class:`Path` if a file can be written there, else :class:`InputError`.

    The folder must already exist (it is not created); an existing file at ``path`` is
    fine (it will be replaced), an existing folder is not.
    """
    p = Path(path)
    if str(path) == "" or p.name in ("", ".", ".."):
        raise InputError(f"{what} '{path}' is not a file name")
    if p.is_dir():
        raise InputError(f"{what} {p} is a directory")
    folder = p.parent
    if not folder.exists():
        raise InputError(f"{what} {p}: its folder {folder} does not exist")
    if not folder.is_dir():
        raise InputError(f"{what} {p}: {folder} is not a folder")
    try:
        fd, probe = tempfile.mkstemp(prefix=f".{p.name}.", suffix=".probe", dir=folder)
    except OSError as exc:
        raise InputError(f"cannot write {what} {p}: {_reason(exc)}") from None
    os.close(fd)
    os.unlink(probe)
    return p


def _umask() -> int:
    try:  # Linux: read it without changing it (os.umask is process-wide and racy)
        for line in Path("/proc/self/status").read_text().splitlines():
            if line.startswith("Umask:"):
                return int(line.split()[1], 8)
    except (OSError, ValueError, IndexError):
        pass
    mask = os.umask(0o022)
    os.umask(mask)
    return mask


def file_mode() -> int:
    """Permission bits a new file gets from ``open()``: ``0o666`` less the umask."""
    return 0o666 & ~_umask()


@contextlib.contextmanager
def atomic_write(path: str | Path, mode: str = "wb", what: str = "output") -> Iterator[IO[Any]]:
    """Write ``path`` atomically: yields an open file; on a clean exit it is flushed,
    fsynced, given :func:`file_mode` permissions and renamed over ``path``. On an error
    the temporary file is removed and ``path`` is left as it was."""
    p = Path(path)
    folder = p.parent
    if p.is_dir():
        raise InputError(f"{what} {p} is a directory")
    try:
        fd, tmp = tempfile.mkstemp(prefix=f".{p.name}.", suffix=".tmp", dir=folder)
    except FileNotFoundError:
        raise InputError(f"{what} {p}: its folder {folder} does not exist") from None
    except OSError as exc:
        raise InputError(f"cannot write {what} {p}: {_reason(exc)}") from None
    try:
        with os.fdopen(fd, mode) as fh:
            yield fh
            fh.flush()
            os.fsync(fh.fileno())
        os.chmod(tmp, file_mode())
        os.replace(tmp, p)
    except BaseException:
        with contextlib.suppress(OSError):
            os.unlink(tmp)
        raise
    with contextlib.suppress(OSError):  # make the rename durable
        dfd = os.open(folder, os.O_RDONLY)
        try:
            os.fsync(dfd)
        finally:
            os.close(dfd)


class LockInfo:
    """What :func:`file_lock` found: ``waited`` is True when another process held the lock
    (so ``path`` may have been written meanwhile), ``seconds`` the time spent waiting."""

    def __init__(self) -> None:
        self.waited = False
        self.seconds = 0.0


@contextlib.contextmanager
def file_lock(path: str | Path, on_wait: Callable[[], None] | None = None
              ) -> Iterator[LockInfo]:
    """Hold an exclusive lock on ``PATH.lock``; blocks while another process holds it,
    after calling ``on_wait()`` once. The holder removes the lock file when it is done; a
    process that locked a file removed meanwhile (its inode is no longer the path's) opens
    the path again, so two holders can never coexist."""
    info = LockInfo()
    if fcntl is None:  # pragma: no cover - not POSIX
        yield info
        return
    lock = Path(str(path) + ".lock")
    t0 = time.perf_counter()
    while True:
        try:
            fd = os.open(lock, os.O_RDWR | os.O_CREAT, file_mode())
        except OSError as exc:
            raise InputError(f"cannot create the lock file {lock}: {_reason(exc)}") from None
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            if not info.waited and on_wait is not None:
                on_wait()
            info.waited = True
            fcntl.flock(fd, fcntl.LOCK_EX)
        try:
            same = os.stat(lock).st_ino == os.fstat(fd).st_ino
        except FileNotFoundError:
            same = False
        if same:
            break
        os.close(fd)  # the previous holder removed that file: lock the new one
    info.seconds = time.perf_counter() - t0 if info.waited else 0.0
    try:
        yield info
    finally:
        with contextlib.suppress(OSError):
            os.unlink(lock)
        os.close(fd)  # releases the lock


def jsonable(obj: Any) -> Any:
    """Plain-JSON copy of ``obj``: mapping keys as strings, tuples and arrays as lists, numpy
    scalars as Python numbers, and non-finite floats as None."""
    if isinstance(obj, dict):
        return {str(k): jsonable(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [jsonable(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return jsonable(obj.tolist())
    if isinstance(obj, np.generic):
        return obj.item()
    if isinstance(obj, float) and not np.isfinite(obj):
        return None
    return obj


def parse_yaml(text: str) -> Any:
    """``yaml.safe_load(text)``, with libyaml's C parser where PyYAML was built with it (the
    same documents, an order of magnitude faster)."""
    import yaml

    return yaml.load(text, Loader=getattr(yaml, "CSafeLoader", yaml.SafeLoader))  # noqa: S506


def read_yaml(path: str | Path, what: str, error: type[Exception] = InputError) -> Any:
    """The parsed YAML file at ``path`` (every YAML input of the package is read here);
    ``error`` with one line naming ``what`` (e.g. ``"grid file"``) when the file is missing,
    unreadable, not UTF-8 text or not valid YAML."""
    import yaml

    p = Path(path)
    if not p.is_file():
        raise error(f"{what} not found: {p}")
    try:
        return parse_yaml(p.read_text(encoding="utf-8"))
    except (yaml.YAMLError, UnicodeDecodeError) as exc:
        first = (str(exc).splitlines() or [type(exc).__name__])[0]
        raise error(f"cannot parse {what} {p}: not valid YAML: {first}") from None
    except RecursionError:
        raise error(f"cannot parse {what} {p}: nested too deeply") from None
    except OSError as exc:
        raise error(f"cannot read {what} {p}: {_reason(exc)}") from None


def read_json(path: str | Path, what: str, error: type[Exception] = InputError) -> Any:
    """The parsed JSON file at ``path``; one line naming ``what`` when the file is missing
    (``error``), unreadable, not UTF-8 text, not valid JSON or nested too deeply
    (:class:`~reachgrasp.errors.FileFormatError`)."""
    import json

    from reachgrasp.errors import FileFormatError

    p = Path(path)
    if not p.is_file():
        raise error(f"{what} not found: {p}")
    try:
        return json.loads(p.read_bytes().decode("utf-8-sig"))
    except json.JSONDecodeError as exc:
        raise FileFormatError(f"{what} {p} is not valid JSON: {exc.msg} (line {exc.lineno})"
                              ) from None
    except UnicodeDecodeError:
        raise FileFormatError(f"{what} {p} is not a JSON text file (not UTF-8)") from None
    except RecursionError:
        raise FileFormatError(f"{what} {p} is nested too deeply") from None
    except OSError as exc:
        raise error(f"cannot read {what} {p}: {_reason(exc)}") from None
