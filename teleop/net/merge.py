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
link's columns; its ``t`` is the master's tick time.
"""

from __future__ import annotations

import numpy as np

from teleop.link.simulated_channel import ChannelParams, simulated_link
from teleop.simulation.log_layout import Group, LogLayout, log_layout
from teleop.simulation.run_log import LogView, RunLog
from teleop.simulation.scenario import Scenario
from teleop.sites.build import build_split


def clock_offset(master: LogView, slave: LogView, dt: float) -> float:
    """Theta [s]: the slave's wall clock minus the master's (module docstring); dt [s]."""
    d_ms, d_sm = _min_age(slave, master, dt), _min_age(master, slave, dt)
    if not (np.isfinite(d_ms) and np.isfinite(d_sm)):
        return 0.0
    return 0.5 * (d_ms - d_sm)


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


def merged_layout(scenario: Scenario) -> LogLayout:
    """The run's layout and the split run's link columns (as ``teleop run`` with a link)."""
    m, s = scenario.master, scenario.slave
    base = log_layout(m.nv, s.nv, m.task_dim, len(m.task.position_rows))
    no_link = simulated_link(ChannelParams(), ChannelParams())
    split = build_split(scenario.controller, None, no_link)
    extra = tuple(Group(*g) for g in split.log_groups())
    return LogLayout(base.groups + extra, base.position_dim)


def merge_logs(scenario: Scenario, master: LogView, slave: LogView, theta: float) -> RunLog:
    """The run's log: the master's ticks, the slave's rows interpolated at their instants.

    Args:
        scenario: The run's scenario (robots, mapping).
        master: The master site's log.
        slave: The slave site's log.
        theta: The slave's wall clock minus the master's [s] (:func:`clock_offset`).
    """
    wall = master.column("t_wall")
    ts = slave.column("t_wall") - theta
    keep = (wall >= ts[0]) & (wall <= ts[-1])
    tw, tm = wall[keep], master.column("t")[keep]

    def mc(name):
        return master.block(name)[keep]

    def sc(name):
        block = slave.block(name)
        return np.column_stack([np.interp(tw, ts, block[:, j]) for j in range(block.shape[1])])

    def ss(name):
        return sc(name)[:, 0]

    k = master.layout.position_dim
    xE = sc("xE_delayed")
    scale = scenario.controller.mapping.scale
    xE[:, :k] += scale * (mc("x1")[:, :k] - sc("x1_rx"))  # x1(t) for the delayed x1 received
    clutch = np.maximum(master.column("clutch")[keep], np.round(ss("clutch")))
    saturated = np.maximum(master.column("saturated")[keep], np.round(ss("saturated")))
    e_kin = master.column("E_kin")[keep] + ss("E_kin")
    e_pot = master.column("E_pot")[keep] + ss("E_pot")
    w_ctrl = master.column("W_ctrl")[keep] + ss("W_ctrl")
    scalars = np.column_stack(
        (
            clutch,
            saturated,
            np.round(ss("damped")),
            e_kin,
            e_pot,
            w_ctrl,
            master.column("W_human")[keep],
            ss("W_env"),
        )
    )
    link = np.column_stack(
        (
            master.column("W_port")[keep] + ss("W_port"),
            master.column("E_pc")[keep] + ss("E_pc"),
            master.column("H")[keep],
            ss("H"),
        )
    )
    parts = (
        tm[:, None],
        mc("q1"),
        mc("dq1"),
        sc("q2"),
        sc("dq2"),
        mc("x1"),
        sc("x2"),
        mc("tau1"),
        sc("tau2"),
        mc("tau_h"),
        mc("tau_h_hat"),
        sc("tau_e"),
        sc("f_e"),
        xE,
        scalars,
        link,
        mc("f1_k"),
        sc("xE_delayed"),
    )
    log = RunLog(merged_layout(scenario))
    for row in np.hstack(parts):
        log.append(row)
    log.flush()
    return log
