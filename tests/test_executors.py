"""Task pools without a cluster: the local pool, and the Ray pool's one-line errors."""

from __future__ import annotations

import sys

import pytest

from reachgrasp.errors import ClusterError
from reachgrasp.executors import LocalPool, RayPool


def test_local_pool_yields_every_index_in_order():
    assert list(LocalPool().imap_unordered(lambda x: x * x, [3, 1, 2])) == \
        [(0, 9), (1, 1), (2, 4)]


def test_ray_pool_without_ray_says_how_to_install_it(monkeypatch):
    monkeypatch.setitem(sys.modules, "ray", None)  # import ray -> ImportError
    with pytest.raises(ClusterError, match=r"pip install 'reachgrasp\[ray\]'"):
        list(RayPool().imap_unordered(abs, [1]))


def test_unreachable_address_fails_fast():
    ray = pytest.importorskip("ray")
    if ray.is_initialized():
        pytest.skip("this process is already connected to Ray")
    with pytest.raises(ClusterError, match="cannot connect to Ray at '127.0.0.1:1'"):
        list(RayPool(address="127.0.0.1:1").imap_unordered(abs, [1]))
    assert not ray.is_initialized()


def test_local_pool_runs_numba_with_its_thread_count_and_restores_it():
    import numba

    from reachgrasp.executors import LocalPool

    n = numba.get_num_threads()
    seen = [r for _, r in LocalPool(threads=1).imap_unordered(
        lambda _: numba.get_num_threads(), range(3))]
    assert seen == [1, 1, 1] and numba.get_num_threads() == n
    big = [r for _, r in LocalPool(threads=10_000).imap_unordered(
        lambda _: numba.get_num_threads(), [0])]
    assert big == [numba.config.NUMBA_NUM_THREADS]
    assert [i for i, _ in LocalPool().imap_unordered(abs, [-1, 2])] == [0, 1]
