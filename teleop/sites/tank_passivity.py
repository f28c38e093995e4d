"""The energy-tank layer of each site (docs/delay.md, section 5).

Each site's tank pays for the torque the site applies, booked from the sampled work
tau(k-1)^T (q(k) - q(k-1)), and energy packets cross the link with the state and force
packets (:class:`~teleop.passivity.energy_tank.TankInbox` credits each once). The torque
the transparency layer (the decomposed controller) asks for is applied whole unless its
draw bound over the coming sample exceeds the tank's budget (:mod:`teleop.jit.tank_kernel`):
braking, holding a press and every torque a filled tank can pay pass unchanged.
"""

from __future__ import annotations

import numpy as np

from teleop.jit.tank_kernel import gated_force, gated_torque, withdraw_transfer
from teleop.passivity.energy_tank import EnergyTank, TankInbox, TankParams
from teleop.robot.robot_state import RobotState
from teleop.sites.passivity_base import MasterPassivity, SlavePassivity


class SiteTank:
    """A site's energy tank and its inbox of energy packets (what both sites' tanks share)."""

    books_work = True

    def __init__(self, params: TankParams | None = None):
        self.tank = EnergyTank(params)
        self.inbox = TankInbox(self.tank)
        self.reset()

    def reset(self) -> None:
        """A new run: the tank refilled, no sample booked yet (the first tick books no work)."""
        self.tank.reset()
        self._angles: np.ndarray | None = None  # joint coordinates at the last tick [rad]
        self._held: tuple | None = None  # (tau, offset, scale) held since then

    def hold(self, tau: np.ndarray, offset: np.ndarray) -> None:
        """The site holds tau [N m] over the coming sample, of which the tank pays tau - offset."""
        self._held = (tau, offset, 1.0)

    def _sample(self, angles: np.ndarray) -> tuple[tuple, np.ndarray]:
        """(held torque, last joint coordinates) of the sample ending at ``angles``.

        Before the first held torque: none (no work); the coordinates move on.
        """
        held, previous = self._held, self._angles
        self._angles = angles
        if held is None or previous is None:
            zeros = np.zeros(len(angles))
            return (zeros, zeros, 0.0), angles
        return held, previous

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
        t = self.tank
        return withdraw_transfer(t.books, t.parameters) if ready else 0.0


class TankMaster(SiteTank, MasterPassivity):
    """The master's tank pays for the force it applies; energy packets to and from the slave."""

    def force(self, s1: RobotState, f_rx, energy: float, seq: int, angles, dt: float):
        """Credit the packet's energy, book the last sample, gate the force [N].

        The force is s f_rx, s the gate of tau1 = J1^T f_rx within the tank's budget.
        """
        t = self.tank
        held, previous = self._sample(angles)
        s = gated_force(t.books, t.parameters, seq, energy, held, angles, previous, s1.M, s1.J,
                        s1.v, f_rx, dt)  # fmt: skip
        return f_rx if s == 1.0 else s * f_rx


class TankSlave(SiteTank, SlavePassivity):
    """The slave site's tank pays for the slave's controller torque."""

    def reset(self) -> None:
        """A new run (see :meth:`SiteTank.reset`), no packet seen yet."""
        super().reset()
        self._packet = (-1, 0.0)  # (seq, energy [J]) of the newest packet, credited at the gate

    def received(self, s: RobotState, f_held, energy: float, seq: int, dt: float) -> RobotState:
        """The state is used as received; the packet's energy is credited by the gate."""
        self._packet = (seq, energy)
        return s

    def torque_scale(self, s2: RobotState, tau2, offset, angles, dt: float) -> float:
        """Credit the packet, book the last sample, then the gate s of tau2 - offset.

        The site then holds s (tau2 - offset) + offset.

        (One compiled call; nothing touches the tank between :meth:`received` and this.)
        """
        t = self.tank
        seq, energy = self._packet
        held, previous = self._sample(angles)
        s = gated_torque(t.books, t.parameters, seq, energy, held, angles, previous, s2.M, s2.v,
                         tau2, offset, dt)  # fmt: skip
        self._held = (tau2, offset, s)
        return s
