"""`CommandedSlaveSite`: the slave's site when the controller runs at the master (docs/delay.md, 7).

It sends its state and the environment torque, and applies

    tau2 = J2(q2)^T f2 + tau_null(q2, v2) + g2(q2),

clipped to its effort limits, from the newest task force f2 it received (after its passivity
layer), with its own current Jacobian, its own null-space torque (37) and its own gravity.
The null-space law needs the slave alone (the slave's generalized inverse, its gradient and
damping); it is a local law of the slave site, not the link's. The link's port is the slave's
task space, with power variables (xdot2, f2): the slave site is the impedance side (it
receives a force and sends its velocity), the role the master site has when the controller
runs at the slave, so the same layers (:class:`~teleop.sites.passivity_base.MasterPassivity`
and its TDPA and tank subclasses) act here on the slave's state.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from teleop.control.null_space_controller import NullSpaceController
from teleop.decomposition.passive_decomposition import PassiveDecomposition
from teleop.jit.slave_site_kernel import slave_null_torque
from teleop.link.packet import Packet
from teleop.robot.robot import Robot
from teleop.robot.robot_state import RobotState
from teleop.sites.command_messages import SlaveStateMessage
from teleop.sites.force_port import applied_force
from teleop.sites.passivity_base import MasterPassivity


class SlaveAction(NamedTuple):
    """What the slave site applies in one tick.

    Attributes:
        tau2: Joint torque (n2,) [N m], gravity included, clipped to the effort limits.
        f2_rx: Task force received (m,) [N] (zero before the first packet).
        f2: Task force applied after the passivity layer (m,) [N].
        tau_null: The slave site's null-space torque (n2,) [N m], eq. (37).
        saturated: Some torque was clipped.
        power: f2 . xdot2, the power the slave's port takes from the link [W].
    """

    tau2: np.ndarray
    f2_rx: np.ndarray
    f2: np.ndarray
    tau_null: np.ndarray
    saturated: bool
    power: float


class CommandedSlaveSite:
    """The slave arm's site, applying the controller's task force.

    Args:
        robot: The slave arm.
        null_space: The null-space controller (its task and gains), or None.
        decomposer: The decomposition (its mode and singular threshold pick the inverse).
        passivity: The site's passivity layer (impedance side).
        effort_limit: |tau2| bound [N m], or None not to clip.
    """

    def __init__(
        self,
        robot: Robot,
        null_space: NullSpaceController | None,
        decomposer: PassiveDecomposition,
        passivity: MasterPassivity,
        effort_limit: np.ndarray | None = None,
    ):
        self.robot, self.null_space, self.passivity = robot, null_space, passivity
        self.decomposer = decomposer
        limit = np.inf if effort_limit is None else effort_limit
        self._limit = np.array(np.broadcast_to(limit, robot.nv), float)
        self._zeros = np.zeros(robot.nv)

    def start(self) -> None:
        """Forget the last sample's torque (a new run)."""
        self.passivity.reset()

    def sense(self, t: float, seq: int, s2: RobotState, tau_e, ready: bool) -> Packet:
        """The state packet of this tick (``ready``: it will go out)."""
        energy = self.passivity.outgoing(ready)
        return Packet(seq, t, SlaveStateMessage(s2, np.array(tau_e, float), energy))

    def act(self, s2: RobotState, packet: Packet | None, dt: float) -> SlaveAction:
        """The torque from the newest command packet (None before the first)."""
        tau_null = self.null_torque(s2)
        local = s2.g + tau_null  # what the slave site adds to the link's J2^T f2
        tau2, f_rx, f, saturated, power = applied_force(
            self.passivity, self.robot.angles, s2, packet, local, self._limit, dt
        )
        return SlaveAction(tau2, f_rx, f, tau_null, saturated, power)

    def null_torque(self, s2: RobotState) -> np.ndarray:
        """N (-K_null grad g - D_null v_N) at the slave's own state [N m], eq. (37)."""
        null = self.null_space
        if null is None:
            return self._zeros
        d = self.decomposer
        out = np.empty(self.robot.nv)
        slave_null_torque(
            s2.J, s2.Jdot, s2.M, s2.C, s2.v, null.gradient_torque(s2), null.gains.damping,
            d.mode_code, d.singular_threshold, out,
        )  # fmt: skip
        return out
