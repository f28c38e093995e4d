"""The energy-tank layer of each site (docs/delay.md, section 5).

Each site's tank pays for the torque the site applies, booked from the sampled work
tau(k-1)^T (q(k) - q(k-1)), and energy packets cross the link with the state and force
packets (:class:`~teleop.passivity.energy_tank.TankInbox` credits each once, whenever it
arrives: the newest packet at the site's tick, and through :meth:`SiteTank.listen` the ones
its channel never hands out, late or passed by a newer one between two ticks). The torque
the transparency layer (the decomposed controller) asks for is applied whole unless its
draw bound over the coming sample exceeds the tank's budget (:mod:`teleop.jit.tank_kernel`):
braking, holding a press and every torque a filled tank can pay pass unchanged.
"""

from __future__ import annotations

import numpy as np

from teleop.errors import TeleopError
from teleop.jit.tank_kernel import gated_force_torque, gated_torque, withdraw_transfer
from teleop.link.channel import Channel
from teleop.link.packet import Packet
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
        self._held: np.ndarray | None = None  # held torque and sample start (tank_kernel)

    def _held_record(self, n: int) -> np.ndarray:
        """The held torque and the last joint coordinates, ``[valid, scale, tau, offset, q]``.

        Made at the first tick of a run for its arm's n joints; another n before a ``reset``
        is refused (:class:`~teleop.errors.TeleopError`), since the kernels do not check.
        """
        held = self._held
        if held is None:
            held = self._held = np.zeros(2 + 3 * n)
        elif len(held) != 2 + 3 * n:
            raise TeleopError(
                f"tank layer holds the torque of {(len(held) - 2) // 3} joints, got {n}; "
                "a layer serves one arm: reset() it before another"
            )
        return held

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

    def listen(self, channel: Channel) -> None:
        """Credit the energy of each packet ``channel`` takes in but never hands out.

        A late packet (reordered by jitter) or one that a newer packet passed before this
        site's tick carries energy its sender has already withdrawn; the inbox credits it
        once when it arrives (a duplicate, or one credited before, is rejected).
        """
        channel.passed_over = self._credit

    def _credit(self, packet: Packet) -> None:
        """Credit a packet's energy [J] (its payload: a site message, ``energy`` last)."""
        self.inbox.accept(packet.seq, packet.payload.energy)


class TankMaster(SiteTank, MasterPassivity):
    """The master's tank pays for the force it applies; energy packets to and from the slave."""

    def applied(self, s: RobotState, f_rx, energy: float, seq: int, angles, local, limit,
                dt: float, tau_out):  # fmt: skip
        """Credit the packet's energy, book the last sample, gate the force, apply it.

        The force is s f_rx, s the gate of J^T f_rx within the tank's budget; the tank pays
        for tau - local over the coming sample (one compiled call,
        :func:`teleop.jit.tank_kernel.gated_force_torque`).
        """
        t, f = self.tank, np.empty(len(f_rx))
        clipped, power = gated_force_torque(
            t.books, t.parameters, self._held_record(len(angles)), seq, energy, angles, s.M,
            s.J, s.v, s.xdot, f_rx, local, limit, dt, tau_out, f,
        )  # fmt: skip
        return f, clipped, power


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

    def gated(self, s: RobotState, tau, offset, angles, dt: float):
        """Credit the packet, book the last sample, then tau gated: s (tau - offset) + offset.

        s is the gate of tau - offset (:func:`teleop.jit.tank_kernel.gated_torque`); tau
        itself when s = 1. The site holds what this returns over the coming sample.
        """
        t = self.tank
        seq, energy = self._packet
        out = np.empty(len(tau))
        s = gated_torque(t.books, t.parameters, self._held_record(len(angles)), seq, energy,
                         angles, s.M, s.v, tau, offset, dt, out)  # fmt: skip
        return tau if s == 1.0 else out
