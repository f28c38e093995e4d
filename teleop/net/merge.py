"""Join a master site's and a slave site's run folders into one run's log (docs/network.md).

The rows are joined on wall-clock time: a site that falls behind its schedule (a stall, then
the catch-up) keeps its tick times but not their relation to the other site's, while the
packets cross at wall-clock instants. Each row holds the sender's stamp of the newest packet
(``rx_stamp``, the sender's tick time k T, so the sender's row k and its ``t_wall`` say when
it was sent). Over all rows, d_ms = min(slave t_wall - master t_wall at sending) = theta +
delta_ms and d_sm = min(master t_wall - slave t_wall at sending) = -theta + delta_sm, with
theta the slave's wall clock (since its tick 0) minus the master's and delta the smallest
one-way delays (quantised to the receiving tick). With equal smallest delays both ways (a
symmetric network, as NTP assumes) theta = (d_ms - d_sm) / 2. The slave's rows are put on
the master's wall clock (t_wall - theta) and interpolated linearly at the master's ticks,
over the time both logs cover. The result has the log layout of ``teleop run`` plus the
link's columns; its ``t`` is the master's tick time. The loose objects' poses the slave site
logged (``pose_<name>``, a MuJoCo plant's) end the row, as in ``teleop run``; their quaternions
are interpolated per entry, which is off the unit sphere by O((omega dt)^2) (readers normalise).
"""

from __future__ import annotations

import numpy as np

from teleop.link.simulated_channel import ChannelParams, simulated_link
from teleop.simulation.log_layout import Group, LogLayout, log_layout, object_pose_groups
from teleop.simulation.run_log import LogView, RunLog
from teleop.simulation.scenario import Scenario
from teleop.sites.build import build_split


def clock_offset(master: LogView, slave: LogView, dt: float) -> float:
    """Theta [s]: the slave's wall clock minus the master's (module docstring); dt [s]."""
    d_ms, d_sm = smallest_ages(master, slave, dt)
    if not (np.isfinite(d_ms) and np.isfinite(d_sm)):
        return 0.0
    return 0.5 * (d_ms - d_sm)


def smallest_ages(master: LogView, slave: LogView, dt: float) -> tuple[float, float]:
    """(d_ms, d_sm) [s] of the module docstring (NaN: no packet crossed that way); dt [s]."""
    return _min_age(slave, master, dt), _min_age(master, slave, dt)


def _min_age(receiver: LogView, sender: LogView, dt: float) -> float:
    """The smallest (receiver's t_wall - sender's t_wall at sending) over the rows [s]."""
    stamp = receiver.column("rx_stamp")
    valid = np.isfinite(stamp) & (stamp >= 0)
    k = np.round(stamp[valid] / dt).astype(int)
    inside = k < sender.rows
    if not inside.any():
        return float("nan")
    sent = sender.column("t_wall")[k[inside]]
    return float(np.min(receiver.column("t_wall")[valid][inside] - sent))


def merged_layout(scenario: Scenario, objects: tuple = ()) -> LogLayout:
    """The run's layout, the split run's link columns and the objects' poses (as ``teleop run``).

    ``objects``: the pose groups (:func:`object_pose_groups`) the merged run carries.
    """
    m, s = scenario.master, scenario.slave
    base = log_layout(m.nv, s.nv, m.task_dim, len(m.task.position_rows))
    no_link = simulated_link(ChannelParams(), ChannelParams())
    split = build_split(scenario.controller, None, no_link)
    extra = tuple(Group(*g) for g in (*split.log_groups(), *objects))
    return LogLayout(base.groups + extra, base.position_dim)


def logged_objects(scenario: Scenario, slave: LogView) -> tuple:
    """The pose groups of the config's loose objects that the slave site's log holds.

    In the config's order; none for a slave site without loose objects or one of a folder
    written before the slave site logged them (its merged run then has no poses).
    """
    groups = object_pose_groups(getattr(scenario.simulator.slave_plant, "loose_objects", ()))
    held = {g.name for g in slave.layout.groups}
    return tuple(g for g in groups if g[0] in held)


def merge_logs(scenario: Scenario, master: LogView, slave: LogView, theta: float) -> RunLog:
    """The run's log: the master's ticks, the slave's rows interpolated at their instants.

    Args:
        scenario: The run's scenario (robots, mapping).
        master: The master site's log.
        slave: The slave site's log.
        theta: The slave's wall clock minus the master's [s] (:func:`clock_offset`).
    """
    at = _Instants(master, slave, theta)
    scale = scenario.controller.mapping.scale
    objects = logged_objects(scenario, slave)
    parts = (
        at.t[:, None],
        *_arm_blocks(at),
        _coordination_error(at, scale, master.layout.position_dim),
        _scalars(at),
        _link_books(at),
        at.master("f1_k"),
        at.slave("xE_delayed"),
        *(at.slave(name) for name, _, _ in objects),
    )
    log = RunLog(merged_layout(scenario, objects))
    for row in np.hstack(parts):
        log.append(row)
    log.flush()
    return log


class _Instants:
    """Both sites' logs at the master's ticks over the time both cover (module docstring)."""

    def __init__(self, master: LogView, slave: LogView, theta: float):
        """The master's rows whose wall-clock instants [s] the slave's log covers.

        Args:
            master: The master site's log.
            slave: The slave site's log.
            theta: The slave's wall clock minus the master's [s].
        """
        wall = master.column("t_wall")
        self._ts = slave.column("t_wall") - theta  # the slave's rows on the master's clock [s]
        self._keep = (wall >= self._ts[0]) & (wall <= self._ts[-1])
        self._tw = wall[self._keep]
        self._master, self._slave = master, slave
        self.t = master.column("t")[self._keep]  # the master's tick times [s]

    def master(self, name: str) -> np.ndarray:
        """A block of the master's log at the kept rows (rows x width)."""
        return self._master.block(name)[self._keep]

    def master_column(self, name: str) -> np.ndarray:
        """A column of the master's log at the kept rows."""
        return self._master.column(name)[self._keep]

    def slave(self, name: str) -> np.ndarray:
        """A block of the slave's log interpolated linearly at the kept rows' instants."""
        block = self._slave.block(name)
        return np.column_stack(
            [np.interp(self._tw, self._ts, block[:, j]) for j in range(block.shape[1])]
        )

    def slave_column(self, name: str) -> np.ndarray:
        """A column of the slave's log interpolated at the kept rows' instants."""
        return self.slave(name)[:, 0]


def _arm_blocks(at: _Instants) -> tuple[np.ndarray, ...]:
    """Each arm's own blocks, in the log's order: q [rad], dq [rad/s], x [m], torques [N m]."""
    return (
        at.master("q1"),
        at.master("dq1"),
        at.slave("q2"),
        at.slave("dq2"),
        at.master("x1"),
        at.slave("x2"),
        at.master("tau1"),
        at.slave("tau2"),
        at.master("tau_h"),
        at.master("tau_h_hat"),
        at.slave("tau_e"),
        at.slave("f_e"),
    )


def _coordination_error(at: _Instants, scale: float, k: int) -> np.ndarray:
    """The coordination error xE [m]: the slave's delayed one, with x1(t) for the x1 received.

    Args:
        at: Both logs at the master's ticks.
        scale: The mapping's position scale [m/m].
        k: The task's position dimension (the first k entries of xE are positions).
    """
    xE = at.slave("xE_delayed")
    xE[:, :k] += scale * (at.master("x1")[:, :k] - at.slave("x1_rx"))
    return xE


def _scalars(at: _Instants) -> np.ndarray:
    """Clutch, saturated, damped flags (either site's) and the energy books [J] of both arms."""
    return np.column_stack(
        (
            np.maximum(at.master_column("clutch"), np.round(at.slave_column("clutch"))),
            np.maximum(at.master_column("saturated"), np.round(at.slave_column("saturated"))),
            np.round(at.slave_column("damped")),
            at.master_column("E_kin") + at.slave_column("E_kin"),
            at.master_column("E_pot") + at.slave_column("E_pot"),
            at.master_column("W_ctrl") + at.slave_column("W_ctrl"),
            at.master_column("W_human"),
            at.slave_column("W_env"),
        )
    )


def _link_books(at: _Instants) -> np.ndarray:
    """The link's books [J]: W_link (both ports' work), E_pc (dissipated), each site's tank H."""
    return np.column_stack(
        (
            at.master_column("W_port") + at.slave_column("W_port"),
            at.master_column("E_pc") + at.slave_column("E_pc"),
            at.master_column("H"),
            at.slave_column("H"),
        )
    )
