"""The two packet layouts of the site split (docs/delay.md, section 1).

Master -> slave: the master's state as the decomposition needs it, from one kinematics
update at the master (joint state, M1, C1, g1, task position, velocity, J1, J1dot and the
orientation for a pose task: the task inertia M1b = (J1 M1^-1 J1^T)^-1 and its rate follow
at the slave site), the human-torque estimate (the observer runs at the master, where tau1
is known), the clutch, and the passivity layer's energy value (TDPA: the master port's
E_in; tanks: the energy packet). Slave -> master: the task force f1 in the master's own task
coordinates and the slave site's energy value.
"""

from __future__ import annotations

import numpy as np

from teleop.link.packet import Packet, PacketLayout
from teleop.robot.robot_state import RobotState

STATE_KIND = 1
FORCE_KIND = 2
_MATRICES = ("M", "C", "J", "Jdot")
_NO_R = np.zeros(0)


def state_layout(s: RobotState) -> PacketLayout:
    """Master -> slave layout for states shaped like ``s`` (then tau_h, clutch, energy)."""
    fields = [(name, np.size(getattr(s, name))) for name in ("q", "v", "g", "x", "xdot")]
    fields += [(name, np.size(getattr(s, name))) for name in _MATRICES]
    fields += [("R", 0 if s.R is None else 9), ("potential_energy", 1)]
    fields += [("tau_h", len(s.v)), ("clutch", 1), ("energy", 1)]
    return PacketLayout(STATE_KIND, tuple(fields))


def state_packet(layout: PacketLayout, seq: int, t: float, s: RobotState, tau_h, clutch: bool,
                 energy: float) -> Packet:  # fmt: skip
    """The master's state packet at time t [s] (the fields in :func:`state_layout`'s order)."""
    R = _NO_R if s.R is None else s.R.ravel()
    tail = np.array((s.potential_energy, *tau_h, float(clutch), energy))
    payload = np.concatenate(
        (s.q, s.v, s.g, s.x, s.xdot, s.M.ravel(), s.C.ravel(), s.J.ravel(), s.Jdot.ravel(), R, tail)
    )
    return layout.packet(seq, t, payload)


def packet_state(layout: PacketLayout, packet: Packet) -> tuple[RobotState, dict]:
    """The master's state carried by a state packet, and all its fields (views)."""
    p = layout.split(packet)
    nv, m = len(p["v"]), len(p["xdot"])
    R = p["R"].reshape(3, 3) if len(p["R"]) else None
    state = RobotState(
        p["q"], p["v"], p["M"].reshape(nv, nv), p["C"].reshape(nv, nv), p["g"], p["x"],
        p["xdot"], p["J"].reshape(m, nv), p["Jdot"].reshape(m, nv), R,
        float(p["potential_energy"][0]),
    )  # fmt: skip
    return state, p


def force_layout(m: int) -> PacketLayout:
    """Slave -> master: f1 (m,) [N] in the master's task coordinates, energy [J]."""
    return PacketLayout(FORCE_KIND, (("f1", m), ("energy", 1)))


def force_packet(layout: PacketLayout, seq: int, t: float, f1: np.ndarray, energy: float):
    """The slave site's force packet at time t [s]."""
    payload = np.empty(len(f1) + 1)
    payload[:-1], payload[-1] = f1, energy
    return layout.packet(seq, t, payload)
