"""The passivity layer's interface at each site: ``none`` (docs/delay.md, 4-5).

Each site's layer gives the energy value its packets carry, and corrects what the site
takes from the link: at the master the received task force, at the slave site the received
task velocity and its own torque. These base classes are the ``none`` layer; the TDPA
(:mod:`teleop.sites.tdpa_passivity`) and the tanks (:mod:`teleop.sites.tank_passivity`)
supply only what differs.
"""

from __future__ import annotations

from teleop.jit.site_kernel import applied_torque
from teleop.robot.robot_state import RobotState


class _HeldTorque:
    """What a layer that books the sampled work (tanks) is given by its site.

    A site whose layer ``books_work`` gives it the arm's joint coordinates at each tick; the
    layer keeps the torque the site then holds itself.
    """

    books_work = False  # whether the layer needs the joint coordinates

    def reset(self) -> None:
        """A new run: no sample booked yet."""


class MasterPassivity(_HeldTorque):
    """``none``: the master applies the received force as is."""

    E_pc = 0.0
    level = float("nan")

    def outgoing(self, ready: bool) -> float:
        """The energy value of the next state packet [J] (``ready``: it will go out)."""
        return 0.0

    def applied(self, s: RobotState, f_rx, energy: float, seq: int, angles, local, limit,
                dt: float, tau_out):  # fmt: skip
        """The task force to apply [N] from the received one, and its joint torque.

        tau_out = J(q)^T f + local [N m], clipped to |tau| <= limit, with the arm's own
        current Jacobian (:func:`teleop.jit.site_kernel.applied_torque`), in one compiled
        call with the layer's own correction of f.

        Args:
            s: The arm's state at this tick.
            f_rx: The received task force (m,) [N].
            energy: The packet's passivity value [J].
            seq: The packet's sequence number (-1 before the first).
            angles: The arm's joint coordinates at this tick [rad] (None unless
                :attr:`books_work`).
            local: What the site adds to J^T f [N m] (its gravity, a local null-space torque).
            limit: |tau| bound [N m] (inf: none).
            dt: The site's sample period [s].
            tau_out: The joint torque, written in place (n,) [N m].

        Returns:
            (f applied [N], some entry was clipped, the port power f . xdot [W]).
        """
        clipped, power = applied_torque(s.J, f_rx, local, limit, s.xdot, tau_out)
        return f_rx, clipped, power


class SlavePassivity(_HeldTorque):
    """``none``: the slave site uses the received velocity and its own torque as they are."""

    E_pc = 0.0
    level = float("nan")

    def outgoing(self, ready: bool) -> float:
        """The energy value of the next force packet [J]."""
        return 0.0

    def received(self, s: RobotState, f_held, energy: float, seq: int, dt: float) -> RobotState:
        """The received remote arm's state the controller is to use (``none``: as received).

        Args:
            s: The remote arm's state from the newest packet.
            f_held: The force this site held at the port over the last sample (m,) [N].
            energy: The packet's passivity value [J].
            seq: The packet's sequence number (-1 before the first).
            dt: Sample period [s].
        """
        return s

    def gated(self, s: RobotState, tau, offset, angles, dt: float):
        """The site's own torque after the layer [N m]: tau itself, or c (tau - offset) + offset.

        Args:
            s: The site's arm's state at this tick.
            tau: The controller's torque for the arm (n,) [N m].
            offset: What the layer does not touch (n,) [N m] (gravity).
            angles: The arm's joint coordinates [rad] (None unless :attr:`books_work`).
            dt: The site's sample period [s].

        Returns:
            ``tau`` itself when the layer leaves it whole (``none``: always), else the gated
            torque with its factor c in [0, 1).
        """
        return tau
