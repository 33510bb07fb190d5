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
