"""Output files: checked before the work, written atomically with the user's umask, locked.

* :func:`check_output` tells, in the first second of a command, whether a file can be
  written at a path (its folder exists, is a folder, accepts new files; the path is not a
  folder) by creating and removing a probe file there.
* :func:`output_target` is the rule both apply to the path itself: a name ending in ``/``
  names a folder; devices, FIFOs and sockets are refused (the rename would replace the
  special file); a symbolic link is refused unless :func:`follow_symlinks` is on (the
  CLI's ``--follow-symlinks``), and then its final target is written, the link kept.
* :func:`atomic_write` writes through a temporary file in the target folder, ``fsync`` and
  ``os.replace``: readers see the old file or the complete new one, never a part. The new
  file gets the permissions of a plain ``open()``: ``0o666`` less the process umask. The
  temporary file's name carries the host and process id
  (``.NAME.HOST-PID.RANDOM.tmp``); a later writer of ``NAME`` removes the ones whose
  process on this host is gone (left by ``kill -9`` or a power cut), and unmarked ones
  older than a day.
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
import re
import socket
import stat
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

__all__ = ["check_output", "output_target", "follow_symlinks", "remove_stale_temps",
           "atomic_write", "file_mode", "file_lock", "LockInfo", "jsonable",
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


_FOLLOW = [False]


@contextlib.contextmanager
def follow_symlinks(on: bool = True) -> Iterator[None]:
    """Within the block, outputs that are symbolic links are written through (their final
    target is replaced, the link kept) instead of refused."""
    old = _FOLLOW[0]
    _FOLLOW[0] = bool(on)
    try:
        yield
    finally:
        _FOLLOW[0] = old


_KINDS = ((stat.S_ISCHR, "character device"), (stat.S_ISBLK, "block device"),
          (stat.S_ISFIFO, "FIFO"), (stat.S_ISSOCK, "socket"))


def output_target(path: str | os.PathLike, what: str = "output",
                  follow: bool | None = None) -> Path:
    """The file an output ``path`` writes (see the module docstring), else
    :class:`InputError` naming ``what``; ``follow`` (default: :func:`follow_symlinks`'
    setting) writes through a symbolic link."""
    raw = os.fspath(path)
    if not isinstance(raw, str):
        raw = os.fsdecode(raw)
    p = Path(raw)
    if raw == "" or p.name in ("", ".", ".."):
        raise InputError(f"{what} '{raw}' is not a file name")
    if raw.endswith(("/", os.sep)):
        raise InputError(f"{what} '{raw}' ends with '/': that names a folder, not a file")
    try:
        st = os.lstat(p)
    except (FileNotFoundError, NotADirectoryError):
        return p
    except OSError:
        return p  # unreadable: the folder checks below give the reason
    if stat.S_ISLNK(st.st_mode):
        if not (_FOLLOW[0] if follow is None else follow):
            raise InputError(f"{what} {p} is a symbolic link (give --follow-symlinks to write "
                             "the file it points to)")
        target = Path(os.path.realpath(p))
        if target == p:  # a loop
            raise InputError(f"{what} {p} is a symbolic link that loops")
        return output_target(target, what, follow=True)
    if stat.S_ISDIR(st.st_mode):
        raise InputError(f"{what} {p} is a directory")
    for test, kind in _KINDS:
        if test(st.st_mode):
            raise InputError(f"{what} {p} is a {kind}, not a regular file")
    return p


def _host_tag() -> str:
    host = re.sub(r"[^A-Za-z0-9]", "_", socket.gethostname())[:40] or "host"
    return f"{host}-{os.getpid()}"


def _alive(pid: int) -> bool:
    if pid == os.getpid():
        return True
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except OSError:  # another user's process (EPERM): alive
        return True
    return True


#: an unmarked temporary file (an older version's) is stale after this many seconds
STALE_UNMARKED_S = 86_400.0


def remove_stale_temps(path: str | Path) -> list[Path]:
    """Remove the temporary files :func:`atomic_write` and :func:`check_output` left beside
    ``path`` when their process died (see the module docstring); returns those removed."""
    p = Path(path)
    prefix = f".{p.name}."
    host = _host_tag().rsplit("-", 1)[0]
    removed: list[Path] = []
    try:
        entries = list(os.scandir(p.parent))
    except OSError:
        return removed
    now = time.time()
    for e in entries:
        n = e.name
        if not n.startswith(prefix) or not n.endswith((".tmp", ".probe")):
            continue
        middle = n[len(prefix):].rsplit(".", 1)[0]  # HOST-PID.RANDOM or RANDOM
        tag = middle.rsplit(".", 1)[0] if "." in middle else ""
        m = re.fullmatch(r"(.+)-(\d+)", tag)
        try:
            if m is not None:
                if m.group(1) != host or _alive(int(m.group(2))):
                    continue  # another host's, or a live writer's
            elif now - e.stat(follow_symlinks=False).st_mtime < STALE_UNMARKED_S:
                continue
            if not e.is_file(follow_symlinks=False):
                continue
            os.unlink(e.path)
            removed.append(Path(e.path))
        except OSError:
            continue
    return removed


def check_output(path: str | Path, what: str = "output") -> Path:
    """``path`` (or, following a link, its target: :func:`output_target`) as a
    :class:`Path` if a file can be written there, else :class:`InputError`.

    The folder must already exist (it is not created); an existing file at ``path`` is
    fine (it will be replaced), an existing folder or special file is not.
    """
    p = output_target(path, what)
    folder = p.parent
    if not folder.exists():
        raise InputError(f"{what} {p}: its folder {folder} does not exist")
    if not folder.is_dir():
        raise InputError(f"{what} {p}: {folder} is not a folder")
    try:
        fd, probe = tempfile.mkstemp(prefix=f".{p.name}.{_host_tag()}.", suffix=".probe",
                                     dir=folder)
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
    the temporary file is removed and ``path`` is left as it was. ``path`` must pass
    :func:`output_target` (not a special file; a link only when following links)."""
    p = output_target(path, what)
    folder = p.parent
    remove_stale_temps(p)
    try:
        fd, tmp = tempfile.mkstemp(prefix=f".{p.name}.{_host_tag()}.", suffix=".tmp",
                                   dir=folder)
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
