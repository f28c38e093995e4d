"""`SplitLoop`: what a split loop shares, wherever its controller runs (docs/delay.md).

Two sites joined by a link, run tick by tick in one process behind the controller's interface
(``start``, ``control``, ``set_clutch``), each site at its own control rate (a whole divisor
of the run's: a site whose period is several ticks acts at its ticks and holds its torque in
between, zero-order hold), and the link's books: the tick count, the net energy
W_link the two sites have put into the link, the passivity layers' dissipation and tank
levels, the packet counters and the log's link columns. A subclass says what one tick does
(``start``, ``control``) and what its record holds besides the scalars (``Record``).
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from teleop.link.channel import Link


class SplitLoop:
    """Two sites and a link (see the module).

    Args:
        master_site: The master's site (``robot``: the master arm; ``passivity``: its layer).
        slave_site: The slave's site (``passivity``: its layer).
        link: The two one-way channels.
        every: (master, slave) control period of each site [ticks of the run], >= 1.

    Attributes:
        Record: The record type: ``(W_link, E_pc, H_master, H_slave, *vectors)``.
        master_state: The master's state of the last tick (or of the start).
    """

    Record: type[NamedTuple]

    def __init__(self, master_site, slave_site, link: Link, every: tuple[int, int] = (1, 1)):
        self.master_site, self.slave_site, self.link = master_site, slave_site, link
        self.every = every  # (master, slave): each site's control period [ticks]
        self.master_state = None
        self._last: tuple | None = None
        self._held: tuple | None = None  # (controller site's step, other site's action)
        self._clutch = False
        self._k = 0
        self._W = 0.0

    def set_clutch(self, pressed: bool) -> None:
        """Press or release the clutch (it acts where the controller runs)."""
        self._clutch = bool(pressed)

    def _restart(self) -> None:
        """The books of a new run: clutch released, tick 0, W_link 0, the channels empty."""
        self._clutch, self._k, self._W, self._last, self._held = False, 0, 0.0, None, None
        for channel in self.link:
            channel.reset()

    def _next_tick(self, dt: float) -> tuple[float, int]:
        """(t [s], k) of this tick; the count moves on."""
        k = self._k
        self._k = k + 1
        return k * dt, k

    def _due(self, k: int) -> tuple[bool, bool]:
        """Whether the master and the slave site act at tick k (each at its own period)."""
        return k % self.every[0] == 0, k % self.every[1] == 0

    def _book(self, energy_J: float, *vectors: np.ndarray) -> None:
        """W_link += the energy both ports put into the link this tick [J].

        The controller's port: its force held over its last sample times the velocity it
        used, over its period; the other arm's port: minus its force times its velocity, over
        its period (each booked at its own ticks). ``vectors``: this tick's vector columns of
        the record, in its order.
        """
        self._W += energy_J
        self._last = (self._W, *vectors)

    @property
    def record(self):
        """The link's books after the last tick (None before the first)."""
        if self._last is None:
            return None
        W, *vectors = self._last
        mp, sp = self.master_site.passivity, self.slave_site.passivity
        return self.Record(W, mp.E_pc + sp.E_pc, mp.level, sp.level, *vectors)

    def log_groups(self) -> tuple[tuple[str, int, str, bool], ...]:
        """The log columns a split run adds: (name, size, unit, scalar) in :meth:`log_row` order.

        The four scalars, then one group per vector field of :attr:`Record`: forces
        (``f*``) in N (N, N m for a pose), the rest in the task's units.
        """
        robot = self.master_site.robot
        m = robot.task_dim
        pose = m > len(robot.task.position_rows)
        units = {"f": "N, N m" if pose else "N", "x": "m, rad" if pose else "m"}
        scalars = [(name, 1, "J", True) for name in ("W_link", "E_pc", "H_master", "H_slave")]
        vectors = [(name, m, units[name[0]], False) for name in self.Record._fields[4:]]
        return (*scalars, *vectors)

    def log_row(self) -> np.ndarray:
        """This tick's link columns (after ``control``)."""
        r = self.record
        return np.concatenate((np.array(r[:4], float), *r[4:]))

    def packet_stats(self) -> dict:
        """Packets sent, lost and late-dropped over both channels."""
        a, b = self.link.master_to_slave.stats(), self.link.slave_to_master.stats()
        return {"sent": a.sent + b.sent, "lost": a.lost + b.lost,
                "late_dropped": a.late_dropped + b.late_dropped}  # fmt: skip
