"""The numba cache directory follows the source tree (stale kernels never run)."""

import os
import subprocess
import sys
from pathlib import Path

import numba

import reachgrasp
from reachgrasp._jit_cache import configure, copy_key, source_key


def test_key_changes_with_any_module(tmp_path):
    (tmp_path / "a.py").write_text("x = 1\n")
    (tmp_path / "sub").mkdir()
    (tmp_path / "sub" / "b.py").write_text("y = 2\n")
    k0 = source_key(tmp_path)
    assert source_key(tmp_path) == k0
    (tmp_path / "sub" / "b.py").write_text("y = 3\n")  # same size, new content and mtime
    os.utime(tmp_path / "sub" / "b.py", ns=(1, 1))
    assert source_key(tmp_path) != k0


def test_package_cache_lives_under_the_source_key():
    from pathlib import Path

    if os.environ.get("NUMBA_CACHE_DIR"):
        assert configure() is None
        return
    key = source_key(Path(reachgrasp.__file__).parent)
    assert numba.config.CACHE_DIR.endswith(key)


def test_user_cache_dir_is_respected(monkeypatch):
    monkeypatch.setenv("NUMBA_CACHE_DIR", "/tmp/somewhere")
    before = numba.config.CACHE_DIR
    assert configure() is None
    assert numba.config.CACHE_DIR == before


def test_key_ignores_where_and_when_a_copy_was_made(tmp_path):
    for name in ("one", "two"):
        (tmp_path / name / "sub").mkdir(parents=True)
        (tmp_path / name / "a.py").write_text("x = 1\n")
        (tmp_path / name / "sub" / "b.py").write_text("y = 2\n")
    os.utime(tmp_path / "two" / "a.py", ns=(1, 1))
    assert source_key(tmp_path / "one") == source_key(tmp_path / "two")
    (tmp_path / "two" / "sub" / "b.py").rename(tmp_path / "two" / "b.py")  # same bytes, moved
    assert source_key(tmp_path / "one") != source_key(tmp_path / "two")


def test_other_copies_keep_their_kernels(tmp_path, monkeypatch):
    """Pruning removes a key no existing copy records; a key another existing copy
    records, and directories of the older per-copy layout, are kept."""
    monkeypatch.delenv("NUMBA_CACHE_DIR", raising=False)
    monkeypatch.setenv("REACHGRASP_CACHE", str(tmp_path))
    before = numba.config.CACHE_DIR
    base = tmp_path / "numba"
    stale, theirs, older = base / ("0" * 16), base / ("1" * 16), base / f"{'e' * 8}-{'0' * 16}"
    for d in (stale, theirs, older):
        d.mkdir(parents=True)
        (d / "kernel.nbi").write_text("x")
    other_copy = tmp_path / "other" / "reachgrasp"
    other_copy.mkdir(parents=True)
    gone = tmp_path / "removed" / "reachgrasp"
    (base / "copies").mkdir()
    (base / "copies" / "aaaaaaaa").write_text(f"{'1' * 16}\n{other_copy}\n")
    (base / "copies" / "bbbbbbbb").write_text(f"{'0' * 16}\n{gone}\n")  # a deleted clone
    try:
        d = configure()
        root = Path(reachgrasp.__file__).resolve().parent
        assert d is not None and Path(d) == base / source_key(root)
        assert not stale.exists()  # recorded only by a copy that no longer exists
        assert not (base / "copies" / "bbbbbbbb").exists()
        assert (theirs / "kernel.nbi").exists() and (older / "kernel.nbi").exists()
        assert (base / "copies").joinpath(copy_key(root)).read_text().split() == [
            source_key(root), str(root)]
    finally:
        numba.config.CACHE_DIR = before


def _copy_package(root, name, extra: dict | None = None):
    """A minimal installed copy of the package: its cache module and ``extra`` modules."""
    import shutil

    pkg = root / name / "reachgrasp"
    pkg.mkdir(parents=True)
    shutil.copy(Path(reachgrasp.__file__).parent / "_jit_cache.py", pkg / "_jit_cache.py")
    (pkg / "__init__.py").write_text("")
    for mod, text in (extra or {}).items():
        (pkg / mod).write_text(text)
    return pkg


_CONFIGURE = """
import sys, time
sys.path.insert(0, sys.argv[1])
import numba
from reachgrasp._jit_cache import configure
d = configure()
open(d + "/kernel.nbi", "a").write(sys.argv[1] + "\\n")
print(d, flush=True)
time.sleep(float(sys.argv[2]))
"""


def test_two_copies_importing_at_once(tmp_path):
    """Two worktrees of one commit (two processes of each) configure at the same moment
    and share one directory; a third copy with other sources gets its own, and nobody's
    directory is removed."""
    env = dict(os.environ, REACHGRASP_CACHE=str(tmp_path / "cache"))
    env.pop("NUMBA_CACHE_DIR", None)
    copies = [_copy_package(tmp_path, n) for n in ("wt1", "wt2")]
    copies.append(_copy_package(tmp_path, "wt3", {"extra.py": "x = 1\n"}))
    procs = [subprocess.Popen([sys.executable, "-c", _CONFIGURE, str(c.parent), "0.5"],
                              env=env, stdout=subprocess.PIPE, text=True)
             for c in copies for _ in range(2)]
    dirs = [p.communicate(timeout=120)[0].strip() for p in procs]
    assert all(p.returncode == 0 for p in procs)
    assert len(set(dirs[:4])) == 1 and dirs[4] == dirs[5] != dirs[0]
    assert sorted(Path(dirs[0], "kernel.nbi").read_text().split()) == sorted(
        [str(copies[0].parent)] * 2 + [str(copies[1].parent)] * 2)
    assert Path(dirs[4], "kernel.nbi").read_text().split() == [str(copies[2].parent)] * 2


_KERNEL_USE = """
import sys
sys.path.insert(0, sys.argv[1])
import reachgrasp
from reachgrasp import kern
assert kern.twice_plus_one(2.5) == 6.0
print(sorted(kern.twice_plus_one.stats.cache_hits.values()),
      sorted(kern.twice_plus_one.stats.cache_misses.values()))
"""


def test_a_clone_loads_the_kernels_another_clone_compiled(tmp_path):
    """A second copy of the same sources, made later (other paths, other modification
    times), loads the first copy's kernel instead of compiling it; after an edit of the
    kernel's module it compiles again."""
    env = dict(os.environ, REACHGRASP_CACHE=str(tmp_path / "cache"))
    env.pop("NUMBA_CACHE_DIR", None)
    init = "from reachgrasp._jit_cache import configure\nconfigure()\n"
    first, second = (_copy_package(tmp_path, n, {"kern.py": _KERNEL}) for n in ("a", "b"))
    for pkg in (first, second):
        (pkg / "__init__.py").write_text(init)
    os.utime(second / "kern.py", ns=(10**18, 10**18))

    def run(pkg):
        p = subprocess.run([sys.executable, "-c", _KERNEL_USE, str(pkg.parent)], env=env,
                           capture_output=True, text=True, timeout=120)
        assert p.returncode == 0, p.stderr
        return p.stdout.strip()

    assert run(first) == "[] [1]"  # compiled
    assert run(second) == "[1] []"  # loaded
    (second / "kern.py").write_text(_KERNEL.replace("x * 2 + 1", "x * 2 + 1.0"))
    assert run(second) == "[] [1]"


def test_a_key_in_use_is_not_pruned(tmp_path):
    """A process still running an older source version keeps its kernels until it exits."""
    env = dict(os.environ, REACHGRASP_CACHE=str(tmp_path / "cache"))
    env.pop("NUMBA_CACHE_DIR", None)
    pkg = _copy_package(tmp_path, "wt")
    old = subprocess.Popen([sys.executable, "-c", _CONFIGURE, str(pkg.parent), "30"],
                           env=env, stdout=subprocess.PIPE, text=True)
    try:
        old_dir = Path(old.stdout.readline().strip())
        (pkg / "new_module.py").write_text("x = 1\n")  # the source changes: a new key
        new = subprocess.run([sys.executable, "-c", _CONFIGURE, str(pkg.parent), "0"],
                             env=env, capture_output=True, text=True, timeout=120)
        assert Path(new.stdout.strip()) != old_dir
        assert (old_dir / "kernel.nbi").exists()  # in use: kept
    finally:
        old.kill()
        old.wait(30)
    again = subprocess.run([sys.executable, "-c", _CONFIGURE, str(pkg.parent), "0"],
                           env=env, capture_output=True, text=True, timeout=120)
    assert again.returncode == 0 and not old_dir.exists()  # unused now: pruned


_KERNEL = """
import numba

@numba.njit(cache=True)
def twice_plus_one(x):
    return x * 2 + 1
"""

_SAVE_ONE = """
import sys, time
from numba.core import caching
loaded = caching.IndexDataCacheFile._load_index
def slow(self):  # every process reads the index before any writes it back
    out = loaded(self)
    time.sleep(0.6)
    return out
caching.IndexDataCacheFile._load_index = slow
import reachgrasp  # noqa: F401 (configures the cache, serialising its saves)
sys.path.insert(0, sys.argv[1])
import kern
kern.twice_plus_one({"i": 3, "f": 3.5, "c": 3j}[sys.argv[2]])
"""

_LOAD_ALL = """
import sys
sys.path.insert(0, sys.argv[1])
import kern
out = [kern.twice_plus_one(3), kern.twice_plus_one(3.5), kern.twice_plus_one(3j)]
assert out == [7, 8.0, 1 + 6j] and [type(v) for v in out] == [int, float, complex], out
assert not kern.twice_plus_one.stats.cache_misses, kern.twice_plus_one.stats
print("ok")
"""


def test_processes_saving_one_kernel_at_once_keep_every_specialisation(tmp_path):
    """Three processes compile three specialisations of one cached kernel into one
    directory at the same moment: each is saved under its own data file (numba alone would
    number all three 1 and index them to one another's machine code)."""
    (tmp_path / "kern.py").write_text(_KERNEL)
    env = dict(os.environ, NUMBA_CACHE_DIR=str(tmp_path / "cache"))
    procs = [subprocess.Popen([sys.executable, "-c", _SAVE_ONE, str(tmp_path), t], env=env,
                              stderr=subprocess.PIPE, text=True) for t in "ifc"]
    errs = [p.communicate(timeout=120)[1] for p in procs]
    assert all(p.returncode == 0 for p in procs), errs
    assert len(list((tmp_path / "cache").rglob("*.nbc"))) == 3
    check = subprocess.run([sys.executable, "-c", _LOAD_ALL, str(tmp_path)], env=env,
                           capture_output=True, text=True, timeout=120)
    assert check.stdout.strip() == "ok", check.stderr
