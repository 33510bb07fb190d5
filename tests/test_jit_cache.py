"""The numba cache directory follows the source tree (stale kernels never run)."""

import os
import subprocess
import sys
from pathlib import Path

import numba

import reachgrasp
from reachgrasp._jit_cache import configure, source_key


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


def test_other_installed_copies_keep_their_kernels(tmp_path, monkeypatch):
    """Pruning removes only older keys of the same copy (a second clone keeps its cache)."""
    from pathlib import Path

    from reachgrasp._jit_cache import copy_key

    monkeypatch.delenv("NUMBA_CACHE_DIR", raising=False)
    monkeypatch.setenv("REACHGRASP_CACHE", str(tmp_path))
    before = numba.config.CACHE_DIR
    root = Path(reachgrasp.__file__).resolve().parent
    mine = copy_key(root)
    base = tmp_path / "numba"
    stale = base / f"{mine}-0000000000000000"
    other = base / f"{'f' * 8 if mine != 'f' * 8 else 'e' * 8}-0000000000000000"
    for d in (stale, other):
        d.mkdir(parents=True)
        (d / "kernel.nbi").write_text("x")
    try:
        d = configure()
        assert d is not None and Path(d).parent == base and Path(d).name.startswith(mine)
        assert not stale.exists()  # an older key of this copy is pruned
        assert (other / "kernel.nbi").exists()  # another copy's kernels are kept
    finally:
        numba.config.CACHE_DIR = before


def _copy_package(root, name):
    """A minimal installed copy of the package: just its cache module, in its own folder."""
    import shutil

    pkg = root / name / "reachgrasp"
    pkg.mkdir(parents=True)
    shutil.copy(Path(reachgrasp.__file__).parent / "_jit_cache.py", pkg / "_jit_cache.py")
    (pkg / "__init__.py").write_text("")
    return pkg


_CONFIGURE = """
import sys, time
sys.path.insert(0, sys.argv[1])
import numba
from reachgrasp._jit_cache import configure
d = configure()
open(d + "/kernel.nbi", "w").write(sys.argv[1])
print(d, flush=True)
time.sleep(float(sys.argv[2]))
"""


def test_two_copies_importing_at_once_keep_both_caches(tmp_path):
    """Two worktrees (and two processes of each) configure at the same moment: each copy
    gets its own directory, and neither removes the other's."""
    env = dict(os.environ, REACHGRASP_CACHE=str(tmp_path / "cache"))
    env.pop("NUMBA_CACHE_DIR", None)
    copies = [_copy_package(tmp_path, n) for n in ("wt1", "wt2")]
    procs = [subprocess.Popen([sys.executable, "-c", _CONFIGURE, str(c.parent), "0.5"],
                              env=env, stdout=subprocess.PIPE, text=True)
             for c in copies for _ in range(2)]
    dirs = [p.communicate(timeout=120)[0].strip() for p in procs]
    assert all(p.returncode == 0 for p in procs)
    assert dirs[0] == dirs[1] and dirs[2] == dirs[3] and dirs[0] != dirs[2]
    for d, c in ((dirs[0], copies[0]), (dirs[2], copies[1])):
        assert Path(d, "kernel.nbi").read_text() == str(c.parent)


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
