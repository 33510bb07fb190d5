"""numba decorator shared by the allocation-free kernels."""

from __future__ import annotations

from typing import Any

import numba as nb

__all__ = ["njit_nrt_free"]


def njit_nrt_free(**options: Any):
    """``numba.njit`` without numba's reference counting (``_nrt=False``): the kernel (and
    every callee first compiled from it) must allocate nothing; it saves the atomic
    reference-count updates around every array passed or sliced in a hot loop."""
    return nb.njit(_nrt=False, **options)  # type: ignore[call-overload]
