"""The locked-system controller, eq. (35): the pair moves as one body under the forces."""

from __future__ import annotations

import numpy as np

from teleop.decomposition.passive_decomposition import Decomposition


class LockedController:
    """tau_L = Cbar_LE xE_dot, eq. (35).

    Substituted in (30) it leaves Mbar_L xL_ddot + Cbar_L xL_dot = tau_fL, (36): the
    operator feels the locked inertia M1b + M2b and the environment's locked force.
    """

    def torque(self, d: Decomposition) -> np.ndarray:
        """Locked force tau_L (m,) [N]."""
        return d.C_LE @ d.xE_dot
