"""The IK prefilter's masks on disk: the same masks whether built or read, damaged entries
rebuilt (through reachgrasp.disk_cache)."""

from __future__ import annotations

import numpy as np

from reachgrasp.robots import reach_prefilter as rp


def _masks(p: rp.ReachPrefilter) -> list[np.ndarray]:
    out = [np.asarray(p._ws[0]), np.asarray([p._ws[1]]), np.asarray(p._ws[2])]
    if p._dws is not None:
        out += [np.asarray(p._dws[0]), np.asarray(p._dws[1][0]), np.asarray(p._dws[1][2])]
    return out


def test_masks_read_from_disk_equal_the_built_ones(fetch, tmp_path, monkeypatch):
    monkeypatch.setenv("REACHGRASP_CACHE", str(tmp_path))
    monkeypatch.setattr(rp, "_WS_CACHE", {})
    built = rp.ReachPrefilter(fetch.model, samples=3000)
    files = list((tmp_path / "prefilter").glob("*.npz"))
    assert len(files) == 1
    monkeypatch.setattr(rp, "_WS_CACHE", {})
    read = rp.ReachPrefilter(fetch.model, samples=3000)
    for a, b in zip(_masks(built), _masks(read), strict=True):
        np.testing.assert_array_equal(a, b)
    rng = np.random.default_rng(0)
    pos = rng.uniform(-1.2, 1.2, (500, 3))
    np.testing.assert_array_equal(built.maybe_reachable(pos), read.maybe_reachable(pos))
    files[0].write_bytes(files[0].read_bytes()[:100])  # damaged: built again, same masks
    monkeypatch.setattr(rp, "_WS_CACHE", {})
    again = rp.ReachPrefilter(fetch.model, samples=3000)
    for a, b in zip(_masks(built), _masks(again), strict=True):
        np.testing.assert_array_equal(a, b)
    assert files[0].stat().st_size > 100
