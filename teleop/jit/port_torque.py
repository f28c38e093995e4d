"""The torque a site applies for a task force at its port (docs/delay.md, sections 1 and 7).

A helper for compiled callers only: the master's applied torque
(:func:`teleop.jit.site_kernel.applied_torque`) and the passivity layers' fused ports (the
TDPA's damping and the tank's gate, each then this torque, in one call).
"""

from __future__ import annotations

from teleop.jit.compile import njit_inline


@njit_inline
def port_torque(J, f, local, limit, xdot, tau_out) -> tuple[bool, float]:
    """The torque tau = J^T f + local [N m], clipped to |tau| <= limit, into ``tau_out``.

    Args:
        J: The arm's task Jacobian at this tick (m, n).
        f: Task force applied at the port (m,) [N].
        local: What the site adds to J^T f (n,) [N m] (gravity, a local null-space torque).
        limit: |tau| bound (n,) [N m] (inf: none).
        xdot: The port's task velocity (m,) [m/s].
        tau_out: The joint torque (n,) [N m], written in place.

    Returns:
        (some entry was clipped, the port power f . xdot [W]).
    """
    m, n = J.shape
    clipped = False
    for i in range(n):
        acc = local[i]
        for r in range(m):
            acc += J[r, i] * f[r]
        if acc > limit[i]:
            acc, clipped = limit[i], True
        elif acc < -limit[i]:
            acc, clipped = -limit[i], True
        tau_out[i] = acc
    power = 0.0
    for r in range(m):
        power += f[r] * xdot[r]
    return clipped, power
