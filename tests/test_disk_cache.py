"""The one disk-cache helper: key, atomic write, damaged entries read as missing."""

from __future__ import annotations

import hashlib
import os

import numpy as np
import pytest

from reachgrasp.disk_cache import DiskCache, cache_key


@pytest.fixture
def cache(tmp_path, monkeypatch):
    monkeypatch.setenv("REACHGRASP_CACHE", str(tmp_path))
    return DiskCache("things", "thing cache")


def test_the_key_hashes_the_parts_in_order():
    assert cache_key("a", b"bc") == hashlib.sha256(b"abc").hexdigest()[:32]
    assert cache_key("ab", digits=20) == hashlib.sha256(b"ab").hexdigest()[:20]
    assert cache_key("a", "b") != cache_key("b", "a")


def test_round_trip_and_damaged_entries_are_rebuilt(cache, tmp_path):
    a = np.arange(6.0).reshape(2, 3)
    assert cache.read("k", lambda z: z["a"]) is None  # absent
    assert cache.write("k", {"a": a, "v": 3})
    p = cache.path("k")
    assert p == tmp_path / "things" / "k.npz" and p.is_file()
    got = cache.read("k", lambda z: (np.array(z["a"]), int(z["v"])))
    np.testing.assert_array_equal(got[0], a)
    assert got[1] == 3 and got[0].dtype == a.dtype
    assert cache.read("k", lambda z: None) is None  # decode refuses (another version)
    assert cache.read("k", lambda z: z["missing"]) is None  # a member missing
    raw = p.read_bytes()
    for damaged in (raw[: len(raw) // 2], b"", b"not an npz at all"):
        p.write_bytes(damaged)
        assert cache.read("k", lambda z: np.array(z["a"])) is None
    assert cache.write("k", {"a": a + 1})  # rebuilt in place
    np.testing.assert_array_equal(cache.read("k", lambda z: np.array(z["a"])), a + 1)
    assert not [f for f in p.parent.iterdir() if f.suffix == ".tmp"]


@pytest.mark.skipif(os.geteuid() == 0, reason="root writes into read-only folders")
def test_an_unwritable_cache_is_no_error(cache, tmp_path):
    (tmp_path / "things").mkdir()
    (tmp_path / "things").chmod(0o500)
    try:
        assert cache.write("k", {"a": np.zeros(2)}) is False
    finally:
        (tmp_path / "things").chmod(0o700)


def test_a_cache_root_that_is_a_file_is_no_error(tmp_path, monkeypatch):
    (tmp_path / "file").write_text("x")
    monkeypatch.setenv("REACHGRASP_CACHE", str(tmp_path / "file"))
    c = DiskCache("things", "thing cache")
    assert c.write("k", {"a": np.zeros(2)}) is False
    assert c.read("k", lambda z: z["a"]) is None
