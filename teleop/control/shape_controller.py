"""The shape-system controller, eq. (32): coordination of the two end-effectors."""

from __future__ import annotations

import numpy as np

from teleop.decomposition.passive_decomposition import Decomposition


class ShapeController:
    """tau_E = Cbar_EL xL_dot - Kv xE_dot - Kp xE - tau_fE, eq. (32).

    Substituted in (31) it leaves Mbar_E xE_ddot + (Cbar_E + Kv) xE_dot + Kp xE = 0, (33).

    Args:
        kp: Diagonal of Kp (m,) [N/m].
        kv: Diagonal of Kv (m,) [N s/m].
    """

    def __init__(self, kp: np.ndarray, kv: np.ndarray):
        self.kp, self.kv = kp, kv

    @property
    def kp(self) -> np.ndarray:
        """Diagonal of Kp (m,) [N/m]; may be set at any time (the next tick uses it)."""
        return self._kp

    @kp.setter
    def kp(self, value) -> None:
        self._kp = np.ascontiguousarray(value, dtype=float)

    @property
    def kv(self) -> np.ndarray:
        """Diagonal of Kv (m,) [N s/m]; may be set at any time."""
        return self._kv

    @kv.setter
    def kv(self, value) -> None:
        self._kv = np.ascontiguousarray(value, dtype=float)

    def torque(self, d: Decomposition, tau_fE: np.ndarray) -> np.ndarray:
        """Shape force tau_E (m,) [N] given the external shape force tau_fE [N]."""
        return d.C_EL @ d.xL_dot - self.kv * d.xE_dot - self.kp * d.xE - tau_fE

    def potential_energy(self, d: Decomposition) -> float:
        """Energy stored in the coordination spring, 1/2 xE^T Kp xE [J]."""
        return 0.5 * float(d.xE @ (self.kp * d.xE))
