"""The passivity layer's interface at each site: ``none`` (docs/delay.md, 4-5).

Each site's layer gives the energy value its packets carry, and corrects what the site
takes from the link: at the master the received task force, at the slave site the received
task velocity and its own torque. These base classes are the ``none`` layer; the TDPA
(:mod:`teleop.sites.tdpa_passivity`) and the tanks (:mod:`teleop.sites.tank_passivity`)
supply only what differs.
"""

from __future__ import annotations

from teleop.robot.robot_state import RobotState


class _HeldTorque:
    """What a layer that books the sampled work (tanks) is given by its site.

    A site whose layer ``books_work`` gives it the arm's joint coordinates at each tick and
    the torque it then holds (:meth:`hold`).
    """

    books_work = False  # whether the layer needs the joint coordinates and the held torque

    def reset(self) -> None:
        """A new run: no sample booked yet."""

    def hold(self, tau, offset) -> None:
        """The site applies tau [N m] over the coming sample (the layer books tau - offset)."""


class MasterPassivity(_HeldTorque):
    """``none``: the master applies the received force as is."""

    E_pc = 0.0
    level = float("nan")

    def outgoing(self, ready: bool) -> float:
        """The energy value of the next state packet [J] (``ready``: it will go out)."""
        return 0.0

    def force(self, s1: RobotState, f_rx, energy: float, seq: int, angles, dt: float):
        """The task force to apply [N] from the received one.

        ``angles``: the arm's joint coordinates at this tick [rad] (None unless
        :attr:`books_work`).
        """
        return f_rx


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

    def torque_scale(self, s2: RobotState, tau2, offset, angles, dt: float) -> float:
        """Scale s of the site's controller torque tau2 - offset.

        The site then applies s (tau2 - offset) + offset (``offset``: gravity; ``angles``:
        see ``force``).
        """
        return 1.0
