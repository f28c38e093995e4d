"""The summary's ``link`` block and the delayed coordination error (docs/delay.md).

Reduced chunk by chunk from the log's link columns: ``W_link`` (net energy the sites have put
into the link and its passivity controllers [J]), ``E_pc`` (energy the passivity layer
dissipated [J]), ``H_master``, ``H_slave`` (tank levels [J], NaN without tanks) and
``xE_delayed`` (the controller's view x1(t - delay) - x2(t)).
"""

from __future__ import annotations

import math

import numpy as np

from teleop.configs.link_config import LinkConfig
from teleop.simulation.run_log import RunLog


class _LinkReduction:
    """Running minima, maxima and sums of the link columns over the log's chunks."""

    def __init__(self, k: int, settling_time_s: float):
        self.k, self.settling_time_s = k, settling_time_s
        self.W_min = self.H_min = math.inf
        self.err_max, self.err2, self.rows = 0.0, 0.0, 0
        self.err_settled: float | None = None
        self.last = (math.nan, math.nan, math.nan, math.nan)

    def add(self, chunk) -> None:
        W = chunk.column("W_link")
        H = np.fmin(chunk.column("H_master"), chunk.column("H_slave"))
        err = np.linalg.norm(chunk.block("xE_delayed")[:, : self.k], axis=1)
        self.W_min = min(self.W_min, float(W.min()))
        if not np.all(np.isnan(H)):
            self.H_min = min(self.H_min, float(np.nanmin(H)))
        self.err_max = max(self.err_max, float(err.max()))
        self.err2, self.rows = self.err2 + float(err @ err), self.rows + len(err)
        settled = err[chunk.column("t") >= self.settling_time_s]
        if len(settled):
            self.err_settled = max(self.err_settled or 0.0, float(settled.max()))
        self.last = (float(W[-1]), float(chunk.column("E_pc")[-1]), float(H[-1]), float(err[-1]))


def link_summary(log: RunLog, cfg: LinkConfig, packets: dict, settling_time_s: float) -> dict:
    """The ``link`` block and ``delayed_coordination_error_m`` of a split run's summary.

    Args:
        log: The run's log (with the link's columns, see ``SplitController.log_groups``).
        cfg: The run's ``[link]`` table.
        packets: Packet counters ``{sent, lost, late_dropped}`` over both directions.
        settling_time_s: Start of the ``settled`` window [s].
    """
    r = _LinkReduction(log.layout.position_dim, settling_time_s)
    for chunk in log.chunks():
        r.add(chunk)
    W_final, E_pc, H_final, err_final = r.last
    block = {
        "delay_ms": cfg.delay_ms,
        "jitter_ms": cfg.jitter_ms,
        "jitter": cfg.jitter,
        "loss": cfg.loss,
        "burst_loss": None if cfg.burst_loss is None else cfg.burst_loss.model_dump(),
        "passivity": cfg.passivity,
        "controller_site": cfg.controller_site,
        "master_control_rate_hz": cfg.master_control_rate_hz,  # None: the run's rate
        "slave_control_rate_hz": cfg.slave_control_rate_hz,
        "packets": packets,
        "W_link_J": {"min": r.W_min, "final": W_final},
        "E_pc_J": E_pc,
        "H_J": {"min": r.H_min, "final": H_final} if cfg.passivity == "tank" else None,
    }
    delayed = {"max": r.err_max, "rms": math.sqrt(r.err2 / max(r.rows, 1)), "final": err_final,
               "settled": r.err_settled}  # fmt: skip
    return {"link": block, "delayed_coordination_error_m": delayed}
