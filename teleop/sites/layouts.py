"""The two packet layouts of the site split (docs/delay.md, section 1).

Master -> slave: the master's joint state, from which the slave site's copy of the master's
model gives the mapped task position, velocity and task inertia; the human-torque estimate
(the observer runs at the master, where tau1 is known); the clutch; the passivity layer's
energy value (TDPA: the master port's E_in; tanks: the energy packet). Slave -> master: the
task force f1 in the master's own task coordinates and the slave site's energy value.
"""

from __future__ import annotations

from teleop.link.packet import PacketLayout

STATE_KIND = 1
FORCE_KIND = 2


def state_layout(nq: int, nv: int) -> PacketLayout:
    """Master -> slave: q1 (nq) [rad], v1 (nv) [rad/s], tau_h (nv) [N m], clutch, energy [J]."""
    return PacketLayout(
        STATE_KIND, (("q1", nq), ("v1", nv), ("tau_h", nv), ("clutch", 1), ("energy", 1))
    )


def force_layout(m: int) -> PacketLayout:
    """Slave -> master: f1 (m,) [N] in the master's task coordinates, energy [J]."""
    return PacketLayout(FORCE_KIND, (("f1", m), ("energy", 1)))
