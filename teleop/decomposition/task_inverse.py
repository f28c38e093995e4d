"""One arm's generalized inverse of its task Jacobian, as the decomposition computed it.

The two variants (modes) of the decomposition differ only in this inverse:

* ``"paper"``: the Moore-Penrose inverse ``J+ = J^T (J J^T)^-1`` (eq. 9), task inertia
  ``Mb = J+^T M J+`` (eqs. 21-22), null-space projector ``I - J+ J`` (eq. 37);
* ``"consistent"``: the inertia-weighted inverse ``Jbar = M^-1 J^T Lambda``,
  ``Lambda = (J M^-1 J^T)^-1 = Mb``, projector ``I - J^T Jbar^T`` (``docs/decomposition.md``).

Both are computed, damped near singularities, by the compiled kernels only
(:mod:`teleop.jit.task_inverse`); this module names their results.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from teleop.jit.decomposition_kernel import null_torque_into
from teleop.jit.task_inverse import CONSISTENT, PAPER

MODE_CODES = {"paper": PAPER, "consistent": CONSISTENT}
"""Mode name -> the kernels' code of its inverse."""


@dataclass(frozen=True)
class TaskInverse:
    """A right inverse of J at one state and what the decomposition needs of it.

    Attributes:
        J: The task Jacobian (m, n) it inverts (the master's in mapped coordinates).
        Jinv: Right inverse (n, m), J Jinv = I (approximately while damped).
        Mb: Task-space inertia (m, m) [kg].
        Mb_dot: Its time derivative along the state's velocity [kg/s].
        N: Null-space projector (n, n) applied to joint torques, eq. (37).
        damped: Whether the inverse was damped (J close to singular).
    """

    J: np.ndarray
    Jinv: np.ndarray
    Mb: np.ndarray
    Mb_dot: np.ndarray
    N: np.ndarray
    damped: bool = False

    def null_torque(self, v: np.ndarray, tau_n: np.ndarray, damping) -> np.ndarray:
        """Projected null-space torque N (tau_n - D v_N) [N m], eq. (37).

        Args:
            v: Joint velocity (n,) [rad/s]; v_N = (I - Jinv J) v is its self-motion part.
            tau_n: Unprojected null-space torque (n,) [N m].
            damping: Diagonal of D (n,) or (1,) [N m s/rad].
        """
        out = np.empty(self.N.shape[0])
        null_torque_into(self.J, self.Jinv, self.N, v, tau_n, damping, out)
        return out
