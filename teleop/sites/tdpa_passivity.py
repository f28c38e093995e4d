"""The TDPA layer of each site: adaptive damping at the master, admittance correction at the slave.

See :mod:`teleop.passivity.tdpa` for the observers and controllers and docs/delay.md,
section 4.
"""

from __future__ import annotations

from teleop.passivity.tdpa import (
    AdmittancePassivityController,
    ImpedancePassivityController,
    TdpaParams,
)
from teleop.robot.robot_state import RobotState
from teleop.sites.passivity_base import MasterPassivity, SlavePassivity


class TdpaMaster(MasterPassivity):
    """Impedance side: the observer on (f1_rx, xdot1), adaptive damping on a deficit."""

    def __init__(self, params: TdpaParams | None = None):
        self.pc = ImpedancePassivityController(params)

    @property
    def E_pc(self) -> float:
        """Energy the damping dissipated [J]."""
        return self.pc.E_pc

    def outgoing(self, ready: bool) -> float:
        """The master port's E_in so far [J]."""
        return self.pc.observer.E_in

    def force(self, s1: RobotState, f_rx, energy: float, seq: int, work: float, dt: float):
        """The received force with the adaptive damping of a deficit [N]."""
        return self.pc.force(s1.xdot, f_rx, energy, dt)


class TdpaSlave(SlavePassivity):
    """Admittance side: the observer on (f1 held, xdot_rx), velocity correction and drift."""

    def __init__(self, params: TdpaParams | None = None):
        self.pc = AdmittancePassivityController(params)

    @property
    def E_pc(self) -> float:
        """Energy the velocity correction dissipated [J]."""
        return self.pc.E_pc

    def outgoing(self, ready: bool) -> float:
        """The slave port's E_in so far [J]."""
        return self.pc.observer.E_in

    def velocity(self, xdot_rx, f_held, energy: float, seq: int, dt: float):
        """The admittance correction of the received velocity, and the drift."""
        return self.pc.velocity(xdot_rx, f_held, energy, dt), self.pc.drift
