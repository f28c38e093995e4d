"""The one decorator every kernel uses: numba's ``njit`` with an on-disk cache."""

from __future__ import annotations

from collections.abc import Callable

import numba


def njit(function: Callable) -> Callable:
    """Compile ``function`` in nopython mode, cached on disk, no fast-math (IEEE results)."""
    return numba.njit(cache=True, nogil=True)(function)


def njit_inline(function: Callable) -> Callable:
    """As :func:`njit`, and inlined into its compiled callers at numba's IR level.

    For small helpers that hot kernels call many times: a call that is not inlined costs more,
    per array argument, than the few products such a helper computes.
    """
    return numba.njit(cache=True, nogil=True, inline="always")(function)
