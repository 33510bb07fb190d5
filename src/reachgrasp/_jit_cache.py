"""Where numba keeps the compiled kernels: one directory per version of the source tree.

numba invalidates a cached function only when its own file changes, not when a function it
calls from another file does; a stale kernel could then run old code. Before any kernel is
compiled, :func:`configure` points numba's cache at ``$REACHGRASP_CACHE/numba/<key>``
(default ``~/.cache/reachgrasp``), the key hashing the path, size and modification time of
every module of the package, and removes the directories of older keys. A user-set
``NUMBA_CACHE_DIR`` is respected.
"""

from __future__ import annotations

import hashlib
import os
import shutil
from pathlib import Path


def source_key(root: Path) -> str:
    """Hash of the package's module paths, sizes and modification times (16 hex digits)."""
    h = hashlib.sha1()
    for p in sorted(root.rglob("*.py")):
        st = p.stat()
        h.update(f"{p.relative_to(root)}:{st.st_size}:{st.st_mtime_ns};".encode())
    return h.hexdigest()[:16]


def configure() -> str | None:
    """Set numba's cache directory for this source tree; returns it (None if left alone)."""
    if os.environ.get("NUMBA_CACHE_DIR"):
        return None
    root = Path(__file__).resolve().parent
    base = Path(os.environ.get("REACHGRASP_CACHE", Path.home() / ".cache" / "reachgrasp"))
    base = base / "numba"
    d = base / source_key(root)
    try:
        d.mkdir(parents=True, exist_ok=True)
    except OSError:
        return None  # read-only home: numba's default (__pycache__) stays in use
    for old in base.iterdir():
        if old.is_dir() and old != d:
            shutil.rmtree(old, ignore_errors=True)
    import numba

    numba.config.CACHE_DIR = str(d)
    return str(d)
