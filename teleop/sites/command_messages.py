"""The two messages of the split with the controller at the master site (docs/delay.md, 7).

The mirror of :mod:`teleop.sites.layouts`. Slave -> master, :class:`SlaveStateMessage`: the
slave's state as the decomposition needs it (one kinematics update at the slave: joint
state, M2, C2, g2, task position, velocity, J2, J2dot, the orientation of a pose task), the
environment torque tau_e the force cancellation uses (tau_fE, eq. 29, holds -Psi^T J2g^T
tau_e) and the slave site's passivity value. Master -> slave, :class:`CommandMessage`: the
slave's task force f2 in its own task coordinates and the controller site's passivity value.
In one process a packet carries its message as is (the arrays are never written after they
are made). This split runs in simulation only (``teleop site`` refuses it), so these messages
have no wire form yet.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from teleop.robot.robot_state import RobotState


class SlaveStateMessage(NamedTuple):
    """Slave -> master.

    Attributes:
        state: The slave's state at the send time.
        tau_e: Environment joint torque on the slave (n2,) [N m], as measured there.
        energy: The slave site's passivity value [J] (TDPA: E_in; tank: energy packet; else 0).
    """

    state: RobotState
    tau_e: np.ndarray
    energy: float


class CommandMessage(NamedTuple):
    """Master -> slave.

    Attributes:
        f2: Task force for the slave (m,) [N], in the slave's task coordinates.
        energy: The controller site's passivity value [J].
    """

    f2: np.ndarray
    energy: float
