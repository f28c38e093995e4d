"""`SlaveSite`: the robot's side of the split loop, where the decomposition runs (docs/delay.md).

It takes the master's state from the newest state packet (mapped task position, velocity and
task inertia follow from it), runs the controller with the received human-torque estimate,
applies tau2 and sends back the task force f1 that realises the controller's master torque:
J1^T f1 = tau1 - g1 (J1 square).
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from teleop.control.teleop_controller import ControlOutput, TeleopController
from teleop.jit.site_kernel import task_force
from teleop.link.packet import Packet
from teleop.robot.robot_state import RobotState
from teleop.sites.layouts import ForceMessage, StateMessage, force_codec, state_codec
from teleop.sites.passivity_base import SlavePassivity


class SlaveStep(NamedTuple):
    """What the slave site did in one tick.

    Attributes:
        out: The controller's output (tau2 after the passivity layer's scale).
        f1: Task force for the master (m,) [N], in the master's own task coordinates.
        xdot1_used: The master's task velocity the controller used (m,) [m/s].
        f1_held: The force held at the port over the last sample (m,) [N].
        power: f1_held . xdot1_used, the power the slave site's port puts into the link [W].
    """

    out: ControlOutput
    f1: np.ndarray
    xdot1_used: np.ndarray
    f1_held: np.ndarray
    power: float


class SlaveSite:
    """The slave arm's site.

    Args:
        controller: The decomposed controller, without an observer (it runs at the master).
        passivity: The site's passivity layer.
    """

    def __init__(self, controller: TeleopController, passivity: SlavePassivity):
        self.controller, self.passivity = controller, passivity
        self.force_codec = force_codec(controller.master.task_dim)
        self.state_codec = None
        self._start: StateMessage | None = None
        self._f1 = np.zeros(controller.master.task_dim)

    def start(self, q1, v1, q2, v2) -> None:
        """Latch the controller's mapping; until the first packet the master is at rest at q1."""
        self.controller.start(q1, v1, q2, v2)
        master = self.controller.master
        s1 = master.update(q1, np.zeros(master.nv))
        self._start = StateMessage(s1, np.zeros(master.nv), False, 0.0)
        self.state_codec = state_codec(s1)
        self._f1 = np.zeros(master.task_dim)
        self.passivity.reset()

    def control(self, packet: Packet | None, s2: RobotState, tau_e, dt: float) -> SlaveStep:
        """One tick on the newest state packet (None before the first: the start state)."""
        (s1, tau_h, clutch, energy), seq = (
            (self._start, -1) if packet is None else (packet.payload, packet.seq)
        )
        s1 = self.passivity.received(s1, self._f1, energy, seq, dt)
        controller = self.controller
        controller.set_clutch(clutch)
        out = controller.control(s1, s2, tau_e, dt, tau_h)
        held = self._f1
        f1 = np.empty(len(held))
        power = task_force(s1.J, out.tau1, s1.g, held, s1.xdot, f1)
        if f1[0] != f1[0]:  # J1 exactly singular: least squares
            f1 = np.linalg.lstsq(s1.J.T, out.tau1 - s1.g, rcond=None)[0]
        if self.passivity.books_work:
            out = self._scaled(out, s2, dt)
        self._f1 = f1
        return SlaveStep(out, f1, s1.xdot, held, power)

    def packet(self, t: float, seq: int, f1: np.ndarray, ready: bool) -> Packet:
        """The force packet of this tick."""
        return Packet(seq, t, ForceMessage(f1, self.passivity.outgoing(ready)))

    def _scaled(self, out: ControlOutput, s2: RobotState, dt: float) -> ControlOutput:
        """tau2 with its controller part scaled by the layer (tanks), gravity kept."""
        angles = self.controller.slave.angles(s2.q)
        tau2 = self.passivity.gated(s2, out.tau2, s2.g, angles, dt)
        if tau2 is out.tau2:
            return out
        return out.with_slave_side(tau2, out.tau_null, s2, out.xE, out.saturated)
