"""`SlaveSite`: the robot's side of the split loop, where the decomposition runs (docs/delay.md).

From the newest state packet of the master it rebuilds the master's state with its own copy
of the master's model (mapped task position, velocity and task inertia follow), runs the
controller with the received human-torque estimate, applies tau2 and sends back the task
force f1 that realises the controller's master torque: J1^T f1 = tau1 - g1 (J1 square).
"""

from __future__ import annotations

import dataclasses
from typing import NamedTuple

import numpy as np

from teleop.control.teleop_controller import ControlOutput, TeleopController
from teleop.link.packet import Packet
from teleop.robot.robot import Robot
from teleop.robot.robot_state import RobotState
from teleop.sites.layouts import force_layout, state_layout
from teleop.sites.site_passivity import SlavePassivity


class SlaveStep(NamedTuple):
    """What the slave site did in one tick.

    Attributes:
        out: The controller's output (tau2 after the passivity layer's scale).
        f1: Task force for the master (m,) [N], in the master's own task coordinates.
        xdot1_used: The master's task velocity the controller used (m,) [m/s].
        f1_held: The force held at the port over the last sample (m,) [N].
    """

    out: ControlOutput
    f1: np.ndarray
    xdot1_used: np.ndarray
    f1_held: np.ndarray


class SlaveSite:
    """The slave arm's site.

    Args:
        controller: The decomposed controller, without an observer (it runs at the master).
        master_view: The slave site's own copy of the master's model.
        passivity: The site's passivity layer.
    """

    def __init__(self, controller: TeleopController, master_view: Robot, passivity):
        self.controller, self.master_view = controller, master_view
        self.passivity: SlavePassivity = passivity
        self.state_layout = state_layout(master_view.nq, master_view.nv)
        self.force_layout = force_layout(master_view.task_dim)
        self._start: tuple[np.ndarray, np.ndarray] | None = None
        self._f1 = np.zeros(master_view.task_dim)
        self._angles2: np.ndarray | None = None
        self._tau2_ctrl: np.ndarray | None = None

    def start(self, q1, v1, q2, v2) -> None:
        """Latch the controller's mapping at the initial state of both arms."""
        self.controller.start(q1, v1, q2, v2)
        self._start = (np.array(q1, float), np.zeros(self.master_view.nv))
        self._f1 = np.zeros(self.master_view.task_dim)
        self._angles2 = self._tau2_ctrl = None

    def control(self, packet: Packet | None, s2: RobotState, tau_e, dt: float) -> SlaveStep:
        """One tick on the newest state packet (None before the first: the start state)."""
        s1, tau_h, clutch, energy, seq = self._master_state(packet)
        xdot, drift = self.passivity.velocity(s1.xdot, self._f1, energy, seq, dt)
        if drift is not None or xdot is not s1.xdot:
            s1 = self._corrected(s1, xdot, drift)
        self.controller.set_clutch(clutch)
        out = self.controller.control(s1, s2, tau_e, dt, tau_h)
        g1 = s1.g if self.master_view.has_gravity else 0.0
        f1 = np.linalg.solve(out.master.J.T, out.tau1 - g1)
        out = self._scaled(out, s2, dt)
        held, self._f1 = self._f1, f1
        return SlaveStep(out, f1, s1.xdot, held)

    def packet(self, t: float, seq: int, f1: np.ndarray, ready: bool) -> Packet:
        """The force packet of this tick."""
        return self.force_layout.compose(seq, t, f1=f1, energy=self.passivity.outgoing(ready))

    def _master_state(self, packet: Packet | None):
        lay = self.state_layout
        if packet is None:
            q1, v1 = self._start
            tau_h, clutch, energy, seq = np.zeros(len(v1)), False, 0.0, -1
        else:
            q1, v1, tau_h = (lay.field(packet, k) for k in ("q1", "v1", "tau_h"))
            clutch = bool(lay.field(packet, "clutch")[0] > 0.5)
            energy, seq = float(lay.field(packet, "energy")[0]), packet.seq
        return self.master_view.update(q1, v1), tau_h, clutch, energy, seq

    def _corrected(self, s1: RobotState, xdot: np.ndarray, drift: np.ndarray | None):
        """The master's state moved by the passivity layer's task velocity and drift.

        Task-space corrections map to joints through the square J1 (first order in the
        drift, which stays small).
        """
        v = s1.v + np.linalg.solve(s1.J, xdot - s1.xdot)
        q = (
            s1.q
            if drift is None
            else self.master_view.integrate(s1.q, np.linalg.solve(s1.J, drift), 1.0)
        )
        return self.master_view.update(q, v)

    def _scaled(self, out: ControlOutput, s2: RobotState, dt: float) -> ControlOutput:
        """tau2 with its controller part scaled by the layer (tanks), gravity kept."""
        g2 = s2.g if self.controller.slave.has_gravity else 0.0
        tau2_ctrl = out.tau2 - g2
        angles = self.controller.slave.angles(s2.q)
        work = 0.0
        if self._angles2 is not None:
            work = float(self._tau2_ctrl @ (angles - self._angles2))
        scale = self.passivity.torque_scale(s2, tau2_ctrl, work, dt)
        self._angles2, self._tau2_ctrl = angles, scale * tau2_ctrl
        if scale == 1.0:
            return out
        return dataclasses.replace(out, tau2=scale * tau2_ctrl + g2)
