"""The TDPA layer of each site: adaptive damping at the master, admittance correction at the slave.

See :mod:`teleop.passivity.tdpa` for the observers and controllers and docs/delay.md,
section 4.
"""

from __future__ import annotations

from teleop.jit.tdpa_kernel import E_IN
from teleop.passivity.tdpa import (
    AdmittancePassivityController,
    ImpedancePassivityController,
    TdpaParams,
)
from teleop.robot.robot_state import RobotState
from teleop.sites.passivity_base import MasterPassivity, SlavePassivity


class _TdpaPort:
    """What both sites' TDPA layers share: the port controller, its E_pc and E_in."""

    def __init__(self, pc: ImpedancePassivityController | AdmittancePassivityController):
        self.pc = pc
        self._books = pc.observer.books

    @property
    def E_pc(self) -> float:
        """Energy the port's controller dissipated (damping or velocity correction) [J]."""
        return self.pc.E_pc

    def outgoing(self, ready: bool) -> float:
        """The port's E_in so far [J]."""
        return float(self._books[E_IN])

    def reset(self) -> None:
        """A new run: the port's books at zero (and the admittance side's drift)."""
        self.pc.reset()


class TdpaMaster(_TdpaPort, MasterPassivity):
    """Impedance side: the observer on (f1_rx, xdot1), adaptive damping on a deficit."""

    def __init__(self, params: TdpaParams | None = None):
        super().__init__(ImpedancePassivityController(params))

    def applied(self, s: RobotState, f_rx, energy: float, seq: int, angles, local, limit,
                dt: float, tau_out):  # fmt: skip
        """The received force with the adaptive damping of a deficit [N], and its torque."""
        return self.pc.torque(s.J, s.xdot, f_rx, energy, dt, local, limit, tau_out)


class TdpaSlave(_TdpaPort, SlavePassivity):
    """Admittance side: the observer on (f1 held, xdot_rx), velocity correction and drift."""

    def __init__(self, params: TdpaParams | None = None):
        super().__init__(AdmittancePassivityController(params))

    def received(self, s: RobotState, f_held, energy: float, seq: int, dt: float) -> RobotState:
        """The received state moved by the admittance correction, in one compiled call.

        Task velocity xdot as the admittance controller gives it, position x + drift, joint
        velocity v + J^T (J J^T)^-1 (xdot - xdot_rx) (the smallest change that gives it;
        J^-1 for a square J). M, C, J are those of the received state (first order in the
        correction, which stays small).
        """
        v, x, xdot = self.pc.moved(s.J, s.v, s.x, s.xdot, f_held, energy, dt)
        return RobotState(s.q, v, s.M, s.C, s.g, x, xdot, s.J, s.Jdot, s.R, s.potential_energy)
