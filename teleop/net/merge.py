"""Join a master site's and a slave site's run folders into one run's log (docs/network.md).

The sites stamp their packets with their own tick clocks. Each site records the smallest
(receive time - sender's stamp) over the packets it got: at the slave d_ms = theta + delta_ms,
at the master d_sm = -theta + delta_sm, with theta the slave's clock minus the master's and
delta the smallest one-way delays. With equal smallest delays both ways (a symmetric
network, as NTP assumes) theta = (d_ms - d_sm) / 2. The slave's rows are put on the master's
clock (t - theta) and interpolated linearly at the master's ticks, over the time both logs
cover. The result has the log layout of ``teleop run`` plus the link's columns.
"""

from __future__ import annotations

import numpy as np

from teleop.link.simulated_channel import ChannelParams, simulated_link
from teleop.simulation.log_layout import Group, LogLayout, log_layout
from teleop.simulation.run_log import LogView, RunLog
from teleop.simulation.scenario import Scenario
from teleop.sites.build import build_split


def clock_offset(master: dict, slave: dict) -> float:
    """Theta [s], the slave's clock minus the master's, from the sites' summaries."""
    d_ms, d_sm = slave.get("one_way_min_s"), master.get("one_way_min_s")
    if d_ms is None or d_sm is None:
        return 0.0
    return 0.5 * (d_ms - d_sm)


def merged_layout(scenario: Scenario) -> LogLayout:
    """The run's layout and the split run's link columns (as ``teleop run`` with a link)."""
    m, s = scenario.master, scenario.slave
    base = log_layout(m.nv, s.nv, m.task_dim, len(m.task.position_rows))
    no_link = simulated_link(ChannelParams(), ChannelParams())
    split = build_split(scenario.controller, None, no_link)
    extra = tuple(Group(*g) for g in split.log_groups())
    return LogLayout(base.groups + extra, base.position_dim)


def merge_logs(scenario: Scenario, master: LogView, slave: LogView, theta: float) -> RunLog:
    """The run's log: the master's ticks, the slave's rows interpolated at them."""
    tm = master.column("t")
    ts = slave.column("t") - theta
    keep = (tm >= ts[0]) & (tm <= ts[-1])
    tm = tm[keep]

    def mc(name):
        return master.block(name)[keep]

    def sc(name):
        block = slave.block(name)
        return np.column_stack([np.interp(tm, ts, block[:, j]) for j in range(block.shape[1])])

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
