"""The one decorator every kernel uses: numba's ``njit`` with an on-disk cache."""

from __future__ import annotations

from collections.abc import Callable

import numba


def njit(function: Callable) -> Callable:
    """Compile ``function`` in nopython mode, cached on disk, no fast-math (IEEE results)."""
    return numba.njit(cache=True, nogil=True)(function)
