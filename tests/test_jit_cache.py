"""The numba cache directory follows the source tree (stale kernels never run)."""

import os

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
