"""The port of a site that applies a received task force to its arm (docs/delay.md, 1 and 7).

The master site with the controller at the slave site, and the slave site with the controller
at the master site, both take the newest force packet through their passivity layer (the
impedance side) and apply tau = J(q)^T f + tau_local with their own current Jacobian, clipped
to the effort limits; a layer that books the sampled work (tanks) pays for J^T f only.
"""

from __future__ import annotations

import numpy as np

from teleop.link.packet import Packet
from teleop.robot.robot_state import RobotState
from teleop.sites.passivity_base import MasterPassivity


def applied_force(layer: MasterPassivity, angles, s: RobotState, packet: Packet | None,
                  local: np.ndarray, limit: np.ndarray, dt: float):  # fmt: skip
    """The torque from the newest force packet (None before the first).

    Args:
        layer: The site's passivity layer (impedance side).
        angles: The arm's ``angles`` map (q -> joint coordinates [rad]), for a layer that
            books the sampled work.
        s: The arm's state at this tick.
        packet: The newest force packet (payload ``(f, energy)``), or None.
        local: What the site adds to J^T f [N m] (its gravity, a local null-space torque).
        limit: |tau| bound [N m] (inf: none).
        dt: The site's sample period [s].

    Returns:
        (tau [N m], f received [N], f applied after the layer [N], some entry clipped,
        port power f . xdot [W]).
    """
    if packet is None:
        f_rx, energy, seq = np.zeros(len(s.xdot)), 0.0, -1
    else:
        (f_rx, energy), seq = packet.payload, packet.seq
    tau = np.empty(len(s.v))
    q = angles(s.q) if layer.books_work else None
    f, saturated, power = layer.applied(s, f_rx, energy, seq, q, local, limit, dt, tau)
    return tau, f_rx, f, saturated, power
