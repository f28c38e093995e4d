"""The passivity layer of each site: ``none``, ``tdpa`` or ``tank`` (docs/delay.md, 4-5).

Each site's layer gives the energy value its packets carry, and corrects what the site
takes from the link: at the master the received task force (TDPA: adaptive damping; tank:
a scale), at the slave site the received task velocity (TDPA: the admittance correction
with its drift) and its own torque (tank: a scale). Tanks book the sampled work of the
torque each site applied, tau(k-1)^T (q(k) - q(k-1)).
"""

from __future__ import annotations

import numpy as np

from teleop.errors import ConfigError, listing
from teleop.passivity.energy_tank import EnergyTank, TankInbox, TankParams
from teleop.passivity.tdpa import (
    AdmittancePassivityController,
    ImpedancePassivityController,
    TdpaParams,
)
from teleop.robot.robot_state import RobotState

PASSIVITY = ("none", "tdpa", "tank")


def predicted_draw(state: RobotState, tau: np.ndarray, dt: float) -> float:
    """Work [J] a torque tau held over dt would do from ``state``: tau^T (v dt + a dt^2 / 2).

    a = M^-1 tau is the acceleration tau adds (the rest of the dynamics is not the
    controller's): exact to second order in dt.
    """
    return float(tau @ (state.v * dt + 0.5 * dt * dt * np.linalg.solve(state.M, tau)))


class MasterPassivity:
    """``none``: the master applies the received force as is."""

    E_pc = 0.0
    level = float("nan")
    books_work = False  # whether ``force`` needs the last sample's work

    def outgoing(self, ready: bool) -> float:
        """The energy value of the next state packet [J] (``ready``: it will go out)."""
        return 0.0

    def force(self, s1: RobotState, f_rx, energy: float, seq: int, work: float, dt: float):
        """The task force to apply [N] from the received one (``work``: last sample's [J])."""
        return f_rx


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
        return self.pc.step(s1.xdot, f_rx, energy, dt).value


class SiteTank:
    """A site's energy tank and its inbox of energy packets (what both sites' tanks share)."""

    books_work = True

    def __init__(self, params: TankParams | None = None):
        self.tank = EnergyTank(params)
        self.inbox = TankInbox(self.tank)

    @property
    def E_pc(self) -> float:
        """Overflow above H_max plus sent minus received [J].

        Summed over both sites: the overflow and the energy lost in transit or in flight.
        """
        t = self.tank
        return t.overflow_J + t.sent_J - t.received_J

    @property
    def level(self) -> float:
        """The tank's level, H_master or H_slave [J]."""
        return self.tank.level

    def outgoing(self, ready: bool) -> float:
        """The energy packet withdrawn from the tank when a packet goes out [J]."""
        return self.tank.withdraw_transfer() if ready else 0.0


class TankMaster(SiteTank, MasterPassivity):
    """The master's tank pays for the force it applies; energy packets to and from the slave."""

    def force(self, s1: RobotState, f_rx, energy: float, seq: int, work: float, dt: float):
        """Credit the packet's energy, book the last sample, scale the force [N]."""
        if seq >= 0:
            self.inbox.accept(seq, energy)
        self.tank.add(-work)
        return self.tank.scaling(predicted_draw(s1, s1.J.T @ f_rx, dt)) * f_rx


class SlavePassivity:
    """``none``: the slave site uses the received velocity and its own torque as they are."""

    E_pc = 0.0
    level = float("nan")
    books_work = False  # whether ``torque_scale`` needs the last sample's work

    def outgoing(self, ready: bool) -> float:
        """The energy value of the next force packet [J]."""
        return 0.0

    def velocity(self, xdot_rx, f_held, energy: float, seq: int, dt: float):
        """(task velocity to use [m/s], position drift [m] or None) from the received one."""
        return xdot_rx, None

    def torque_scale(self, s2: RobotState, tau2, work: float, dt: float) -> float:
        """Scale of the slave's controller torque tau2 (``work``: last sample's [J])."""
        return 1.0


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
        corr = self.pc.step(xdot_rx, f_held, energy, dt)
        return corr.value, self.pc.drift


class TankSlave(SiteTank, SlavePassivity):
    """The slave site's tank pays for the slave's controller torque."""

    def velocity(self, xdot_rx, f_held, energy: float, seq: int, dt: float):
        """Credit the packet's energy; the velocity is used as received."""
        if seq >= 0:
            self.inbox.accept(seq, energy)
        return xdot_rx, None

    def torque_scale(self, s2: RobotState, tau2, work: float, dt: float) -> float:
        """Book the last sample's work, then the tank's scale for tau2."""
        self.tank.add(-work)
        return self.tank.scaling(predicted_draw(s2, tau2, dt))


def passivity_layers(
    kind: str, tdpa: TdpaParams | None = None, tank: TankParams | None = None
) -> tuple[MasterPassivity, SlavePassivity]:
    """The (master, slave) layers of ``[link] passivity``."""
    if kind == "none":
        return MasterPassivity(), SlavePassivity()
    if kind == "tdpa":
        return TdpaMaster(tdpa), TdpaSlave(tdpa)
    if kind == "tank":
        return TankMaster(tank), TankSlave(tank)
    raise ConfigError(f"link passivity = {kind!r} is not known; use {listing(PASSIVITY)}")
