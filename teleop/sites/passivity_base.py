"""The passivity layer's interface at each site: ``none`` (docs/delay.md, 4-5).

Each site's layer gives the energy value its packets carry, and corrects what the site
takes from the link: at the master the received task force, at the slave site the received
task velocity and its own torque. These base classes are the ``none`` layer; the TDPA
(:mod:`teleop.sites.tdpa_passivity`) and the tanks (:mod:`teleop.sites.tank_passivity`)
supply only what differs.
"""

from __future__ import annotations

from teleop.jit.site_kernel import applied_torque
from teleop.link.channel import Channel
from teleop.robot.robot_state import RobotState


class SitePassivity:
    """What every site's layer has (``none``): its books' figures, its packets' energy value.

    A layer that ``books_work`` (tanks) is given the arm's joint coordinates at each tick and
    keeps the torque the site then holds itself; a tank also takes, through :meth:`listen`,
    the packets its incoming channel never hands out.

    Attributes:
        E_pc: What the layer dissipated or lost [J] (``none``: 0).
        level: The site's tank level [J] (NaN without a tank).
    """

    books_work = False  # whether the layer needs the joint coordinates
    E_pc = 0.0
    level = float("nan")

    def reset(self) -> None:
        """A new run: no sample booked yet."""

    def outgoing(self, ready: bool) -> float:
        """The energy value of the next packet [J] (``ready``: it will go out; ``none``: 0)."""
        return 0.0

    def listen(self, channel: Channel) -> None:
        """Take the packets ``channel`` (the one this site receives on) never hands out.

        ``none`` and the TDPA need only the newest packet (the TDPA's E_in is monotone):
        they take none (:attr:`~teleop.link.channel.Channel.passed_over` None).
        """
        channel.passed_over = None


class MasterPassivity(SitePassivity):
    """``none``: the master applies the received force as is."""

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


class SlavePassivity(SitePassivity):
    """``none``: the slave site uses the received velocity and its own torque as they are."""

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
