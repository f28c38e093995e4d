"""Compiled finiteness check of joint vectors (divergence detection at every tick)."""

from __future__ import annotations

import numpy as np

from teleop.jit.compile import njit


@njit
def all_finite(a, b) -> bool:
    """Whether two vectors hold only finite numbers."""
    for i in range(a.shape[0]):
        if not np.isfinite(a[i]):
            return False
    for i in range(b.shape[0]):
        if not np.isfinite(b[i]):
            return False
    return True
