"""Gains of the standard law as plain dataclasses (any field may be reassigned at any time)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


def _vector(value) -> np.ndarray:
    """A gain as the contiguous float vector the compiled law takes (a scalar: length 1)."""
    return np.ascontiguousarray(value, dtype=float).reshape(-1)


class _Vectors:
    """Coerces every field assigned (in ``__init__`` or later) to a contiguous float vector."""

    def __setattr__(self, name: str, value) -> None:
        object.__setattr__(self, name, _vector(value))


@dataclass
class ShapeGains(_Vectors):
    """Gains of the shape controller, eq. (32): Kp = diag(kp), Kv = diag(kv).

    The next control tick uses whatever the fields hold (e.g. ``gains.kp = 2 * gains.kp``).

    Attributes:
        kp: Diagonal of Kp (m,) [N/m] ([N m/rad] on the rotation axes of a pose).
        kv: Diagonal of Kv (m,) [N s/m] ([N m s/rad] on the rotation axes).
    """

    kp: np.ndarray
    kv: np.ndarray


@dataclass
class NullSpaceGains(_Vectors):
    """Gains of the slave's null-space controller, eqs. (37)-(38).

    Attributes:
        gain: Diagonal of K_null (n2,), or (1,) for the same on every joint [N m per unit of
            the secondary task's gradient].
        damping: Diagonal of D_null on the self-motion velocity (n2,) or (1,) [N m s/rad].
    """

    gain: np.ndarray
    damping: np.ndarray
