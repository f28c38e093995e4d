"""The null-space law's energy tank: its gradient torque may only inject energy the tank holds.

In the spirit of Dietrich, Ott & Albu-Schaeffer, "Passive Hierarchical Impedance Control Via
Energy Tanks", IEEE RA-L 2(2), 2017 (``docs/energy.md``, section 4). The tank (the shared
:class:`~teleop.passivity.EnergyTank`) books, per control period, the exact work of the
null-space torque it let through, gradient and damping together (the sampled power of a
zero-order-hold torque):

    H(k) = H(k-1) - (tau_grad(k-1) + tau_damp(k-1))^T (q(k) - q(k-1))

so the damping's dissipation fills it and the gradient's work draws on it. The coming
period's projected gradient torque N tau_n is scaled by s = tank.scaling(draw) in [0, 1]:
C1 to 0 as H falls to H_low, and limited so that its predicted draw (N tau_n)^T v2 dt stays
within H - H_low. Then the null-space law's work is W_null(t) = H(0) - H(t) - spilled(t) <=
H(0) - H_min, and eq. (15) holds with W_ctrl <= H(0) + E_shape(0) (+ the force
cancellation's and, in mode ``paper``, the couplings' work, which the tank does not guard).
"""

from __future__ import annotations

import numpy as np

from teleop.passivity.energy_tank import EnergyTank, TankParams


class NullSpaceTank:
    """A tank guarding the null-space gradient torque (see the module).

    Args:
        params: The tank's levels [J] (``desired_J`` and ``transfer_fraction`` are unused:
            this tank sends nothing).
        period_s: The control period [s], for the predicted draw of a period.

    Attributes:
        scale: The factor s applied at the last tick, in [0, 1].
    """

    def __init__(self, params: TankParams, period_s: float):
        self.params, self.period_s = params, float(period_s)
        self.reset()

    def reset(self) -> None:
        """A full restart: the initial level, books emptied, s = 1."""
        self.tank = EnergyTank(self.params)
        self.scale = 1.0

    @property
    def level_J(self) -> float:
        """H_null [J]."""
        return self.tank.level

    def book(self, work_J: float) -> None:
        """The null-space torque's work over the last period [J] (> 0 drawn, < 0 stored)."""
        self.tank.add(-work_J)

    def scaled(self, gradient: np.ndarray, damping: np.ndarray, v2: np.ndarray) -> np.ndarray:
        """The guarded null-space torque s N tau_n + (-N D v_N) [N m]; sets :attr:`scale`.

        Args:
            gradient: The projected gradient torque N tau_n (n2,) [N m]; scaled in place.
            damping: The projected damping torque -N D v_N (n2,) [N m].
            v2: The slave's joint velocity (n2,) [rad/s].
        """
        draw = float(gradient @ v2) * self.period_s
        self.scale = self.tank.scaling(max(draw, 0.0))
        gradient *= self.scale
        return gradient + damping
