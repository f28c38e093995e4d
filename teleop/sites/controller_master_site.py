"""`ControllerMasterSite`: the master's site when the decomposition runs there (docs/delay.md, 7).

It runs the human-torque observer (it knows the torque it applies) and the controller on its
own current state and the newest slave state packet (the slave's state and its environment
torque), applies the controller's master torque tau1 at once and sends the slave's task force
f2, the one solution of

    J2^T f2 = tau2 - g2 - tau_null,   i.e. f2 = Phi^T tau_L - tau_E

(the slave rows of S^T [tau_L; tau_E], eq. 19; while clutched, the hold's task force), for the
slave site to apply with its own Jacobian, null-space torque and gravity. The force comes
from the controller's slave torque before its clipping: the slave site clips what it applies.
The site is the admittance side of the link's port (it receives a velocity, xdot2, and sends
a force): the role of the slave site when the controller runs at the slave, so the same layers
(:class:`~teleop.sites.passivity_base.SlavePassivity` and its TDPA and tank subclasses) act
here; a tank pays for the master torque it applies.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from teleop.control.teleop_controller import ControlOutput, TeleopController
from teleop.jit.slave_site_kernel import transpose_solve
from teleop.link.packet import Packet
from teleop.observer.human_torque_observer import HumanTorqueObserver
from teleop.robot.robot_state import RobotState
from teleop.sites.command_messages import CommandMessage, SlaveStateMessage
from teleop.sites.passivity_base import SlavePassivity


class ControllerStep(NamedTuple):
    """What the controller site did in one tick.

    Attributes:
        out: The controller's output (tau1 after the passivity layer's scale; its slave side
            is the received state).
        f2: Task force for the slave (m,) [N], in the slave's task coordinates.
        xdot2_used: The slave's task velocity the controller used (m,) [m/s].
        f2_held: The force held at the port over the last sample (m,) [N].
        f1: The task force of the master torque applied, J1^T f1 = tau1 - g1 (m,) [N], in
            the master's own task coordinates.
        master_saturated: The master torque was clipped to its effort limits.
    """

    out: ControlOutput
    f2: np.ndarray
    xdot2_used: np.ndarray
    f2_held: np.ndarray
    f1: np.ndarray
    master_saturated: bool


class ControllerMasterSite:
    """The master arm's site, running the decomposed controller.

    Args:
        controller: The decomposed controller, without an observer of its own.
        observer: The human-torque observer, or None (the true torque is used).
        passivity: The site's passivity layer (admittance side).
        effort_limits: (master, slave) |tau| bounds [N m] the controller clips to, or None.
    """

    def __init__(
        self,
        controller: TeleopController,
        observer: HumanTorqueObserver | None,
        passivity: SlavePassivity,
        effort_limits: tuple[np.ndarray, np.ndarray] | None = None,
    ):
        self.controller, self.observer, self.passivity = controller, observer, passivity
        self.robot = controller.master
        self.effort_limits = effort_limits
        m, n2 = self.robot.task_dim, controller.slave.nv
        self._f2 = np.zeros(m)
        self._start: SlaveStateMessage | None = None
        self._zeros = np.zeros(n2)

    def start(self, q1, v1, q2, v2) -> RobotState:
        """Latch the controller's mapping; until the first packet the slave is at rest at q2.

        Returns:
            The master's state at the start.
        """
        controller = self.controller
        controller.start(q1, v1, q2, v2)
        s1 = controller.master_state
        if self.observer is not None:
            self.observer.reset(s1.v)
        s2 = controller.slave.update(q2, np.zeros(controller.slave.nv))
        self._start = SlaveStateMessage(s2, self._zeros, 0.0)
        self._f2 = np.zeros(self.robot.task_dim)
        self.passivity.reset()
        return s1

    def control(self, packet: Packet | None, s1: RobotState, dt: float, tau_h_true,
                clutch: bool) -> ControllerStep:  # fmt: skip
        """One tick on the newest slave state packet (None before the first: the start)."""
        (s2, tau_e, energy), seq = (
            (self._start, -1) if packet is None else (packet.payload, packet.seq)
        )
        tau_h = tau_h_true if self.observer is None else self.observer.update(s1, dt)
        s2 = self.passivity.received(s2, self._f2, energy, seq, dt)
        controller = self.controller
        controller.set_clutch(clutch)
        out = controller.control(s1, s2, tau_e, dt, tau_h)
        f2 = self._slave_force(out)
        clipped = self._clipped(out, 0)
        if self.passivity.books_work:
            out = self._scaled(out, s1, dt)
        if self.observer is not None:
            self.observer.commit(out.tau1)
        held, self._f2 = self._f2, f2
        f1 = _task_force(s1.J, out.tau1, s1.g)
        return ControllerStep(out, f2, s2.xdot, held, f1, clipped)

    def packet(self, t: float, seq: int, f2: np.ndarray, ready: bool) -> Packet:
        """The command packet of this tick."""
        return Packet(seq, t, CommandMessage(f2, self.passivity.outgoing(ready)))

    def _slave_force(self, out: ControlOutput) -> np.ndarray:
        """f2 [N] of the controller's slave torque before clipping (see the module)."""
        if self._clipped(out, 1) and not out.clutched:  # the clipped torque lost its f2
            return out.decomposition.Phi.T @ out.tau_L - out.tau_E
        s2 = out.slave
        return _task_force(s2.J, out.tau2 - out.tau_null, s2.g)

    def _clipped(self, out: ControlOutput, arm: int) -> bool:
        """Whether the controller clipped the torque of ``arm`` (0 master, 1 slave)."""
        if not out.saturated or self.effort_limits is None:
            return False
        tau = out.tau1 if arm == 0 else out.tau2
        return bool(np.any(np.abs(tau) >= self.effort_limits[arm]))

    def _scaled(self, out: ControlOutput, s1: RobotState, dt: float) -> ControlOutput:
        """tau1 with its controller part scaled by the layer (tanks), gravity kept."""
        tau1 = self.passivity.gated(s1, out.tau1, s1.g, self.robot.angles(s1.q), dt)
        if tau1 is out.tau1:
            return out
        return out.with_master_side(tau1, out.master, out.xE, out.saturated)


def _task_force(J: np.ndarray, tau: np.ndarray, g: np.ndarray) -> np.ndarray:
    """The f [N] with J^T f = tau - g [N m] (full row rank J; least squares if J is singular)."""
    f = transpose_solve(J, tau - g)
    if np.isnan(f[0]):
        return np.linalg.lstsq(J.T, tau - g, rcond=None)[0]
    return f
