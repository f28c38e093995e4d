"""The checks of ``teleop merge``: two site folders that are the two ends of one session.

Folders of two sessions, or of one session's sites run from two configs, merge into a run
that never happened; they are refused, each check in one line naming both folders:

* the configs are the same but for the keys each site may set for itself
  (:data:`PER_SITE_KEYS`); a file is compared by its name (the two sites may keep their
  copies in different folders, or on different machines);
* each log's times (``t``, ``t_wall``) are finite and increase, and its arm's states are
  finite (:func:`~teleop.simulation.run_log.check_rows`);
* packets crossed both ways, and every master state the slave logged as received
  (``x1_rx``, at the sender's stamp ``rx_stamp``) is the state the master logged at that tick;
* the clock offset (:func:`~teleop.net.merge.clock_offset`) is one a session can have: the
  slave starts at the master's first packet, the master at the slave's first answer, so it
  is about the slave-to-master delay (at most :data:`OFFSET_SLACK_S` more).
"""

from __future__ import annotations

import math
import os
import re
from pathlib import Path

import numpy as np

from teleop.configs.config_paths import PATH_KEYS
from teleop.configs.pair_config import PairConfig
from teleop.errors import ConfigError, listing
from teleop.net.merge import smallest_ages
from teleop.simulation.run_log import LOG_FILE, LogView, RunLog, check_rows
from teleop.simulation.run_result import Divergence

#: Config keys each site may set for itself (``teleop site --duration``).
PER_SITE_KEYS = ("duration_s",)
#: The part of the master states the slave logged that must be the master's (1: all).
MATCHED = 0.99
#: How far the clock offset may lie beyond the slave-to-master delay [s].
OFFSET_SLACK_S = 0.5
STATES = {"master": ("q1", "dq1", "x1"), "slave": ("q2", "dq2", "x2")}
_DIVERGED = re.compile(r"diverged at t = ([-+0-9.eE]+) s: (.*)")


def check_configs(master: PairConfig, slave: PairConfig, folders: tuple[str, str]) -> None:
    """The two sites ran from the same config, but for :data:`PER_SITE_KEYS`.

    Raises:
        ConfigError: the keys that differ, with both values of the first.
    """
    a, b = _flat(master.data), _flat(slave.data)
    differ = sorted(k for k in a.keys() | b.keys() if a.get(k) != b.get(k))
    if differ:
        key = differ[0]
        raise ConfigError(
            f"{folders[1]!r} ran another config than {folders[0]!r}: {listing(differ, 3)} "
            f"differ ({key} = {a.get(key)!r} at the master, {b.get(key)!r} at the slave); "
            "give the two folders of one session, both sites run from one config"
        )


def _flat(data: dict, prefix: str = "") -> dict:
    """Dotted key -> value of a config's leaves (a file path as its name), but per-site keys."""
    files = {f"{section}.{key}" for section, key, _ in PATH_KEYS}
    out = {}
    for key, value in data.items():
        dotted = f"{prefix}{key}"
        if isinstance(value, dict):
            out |= _flat(value, f"{dotted}.")
        elif dotted in files and isinstance(value, str):
            out[dotted] = os.path.basename(value)
        elif dotted not in PER_SITE_KEYS:
            out[dotted] = value
    return out


def check_log(log: RunLog, folder: str, site: str) -> None:
    """A site's log: times finite and increasing, the arm's states finite."""
    check_rows(log, Path(folder) / LOG_FILE, ("t", "t_wall"), STATES[site])


def check_session(
    master: LogView, slave: LogView, dt: float, slave_net: dict, folders: tuple[str, str]
) -> float:
    """The two logs are the two ends of one session; return the clock offset theta [s].

    Args:
        master: The master site's log.
        slave: The slave site's log.
        dt: The control period [s].
        slave_net: The slave site's ``net`` block (its delays, for the offset's bound).
        folders: MASTER_DIR and SLAVE_DIR as given (for the messages).

    Raises:
        ConfigError: no packets crossed, the states do not match, or the offset is not one
            of a session.
    """
    way_out = "give the two folders of one session"
    d_ms, d_sm = smallest_ages(master, slave, dt)
    if not (math.isfinite(d_ms) and math.isfinite(d_sm)):
        raise ConfigError(
            f"{folders[0]!r} and {folders[1]!r}: no packet of one site's run is in the other's "
            f"log; {way_out}"
        )
    share = _matched(master, slave, dt)
    if share < MATCHED:
        raise ConfigError(
            f"the slave {folders[1]!r} did not receive the packets of the master {folders[0]!r}: "
            f"{100 * (1 - share):.0f} % of the master states it logged as received are not the "
            f"master's (another session's?); {way_out}"
        )
    theta = 0.5 * (d_ms - d_sm)
    _check_offset(theta, slave_net, folders)
    return theta


def _check_offset(theta: float, slave_net: dict, folders: tuple[str, str]) -> None:
    """The clock offset theta [s] lies within what a session's start allows (module docstring)."""
    delay_ms = slave_net.get("delay_ms") or [0.0, 0.0]
    jitter_ms = slave_net.get("jitter_ms") or [0.0, 0.0]
    bound = OFFSET_SLACK_S + 1e-3 * (delay_ms[-1] + 4 * jitter_ms[-1])
    if not -OFFSET_SLACK_S <= theta <= bound:
        raise ConfigError(
            f"{folders[0]!r} and {folders[1]!r}: their clock offset {theta:.3g} s is not one of a "
            f"session (it lies within -{OFFSET_SLACK_S:g} .. {bound:.3g} s); give the two "
            "folders of one session"
        )


def _matched(master: LogView, slave: LogView, dt: float) -> float:
    """The share of the slave's received master states that are the master's at their tick."""
    stamp = slave.column("rx_stamp")
    valid = np.flatnonzero(np.isfinite(stamp) & (stamp >= 0))
    k = np.round(stamp[valid] / dt).astype(int)
    inside = k < master.rows
    if not inside.any():
        return 0.0
    received = slave.block("x1_rx")[valid[inside]]
    sent = master.block("x1")[k[inside], : received.shape[1]]
    same = np.all(np.abs(received - sent) <= 1e-9 * np.maximum(1.0, np.abs(sent)), axis=1)
    return float(np.mean(same))


def divergence(sites: dict[str, dict], master: LogView, slave: LogView, theta: float, dt: float):
    """The merged run's divergence: the first of the sites', on the master's clock, or None.

    When both sites diverged, the cause names both. A site's divergence is its summary's
    ``diverged`` block, or (a folder written before sites recorded it) its exit message.

    Args:
        sites: Each site's summary by role.
        master: The master site's log.
        slave: The slave site's log.
        theta: The slave's wall clock minus the master's [s].
        dt: The control period [s].
    """
    found = {role: _site_divergence(s) for role, s in sites.items()}
    found = {role: d for role, d in found.items() if d is not None}
    if not found:
        return None
    times = {role: d.time_s for role, d in found.items()}
    if "slave" in times:  # the slave's tick -> its wall clock -> the master's tick then
        row = min(round(times["slave"] / dt), slave.rows - 1)
        wall = slave.column("t_wall")[row] - theta
        at = min(int(np.searchsorted(master.column("t_wall"), wall)), master.rows - 1)
        times["slave"] = float(master.column("t")[at])
    cause = "; ".join(f"the {role} site: {d.cause}" for role, d in found.items())
    return Divergence(min(times.values()), cause)


def _site_divergence(summary: dict) -> Divergence | None:
    block = summary.get("diverged")
    if isinstance(block, dict):
        return Divergence(float(block["time_s"]), str(block["cause"]))
    message = (summary.get("exit") or {}).get("message") or ""
    match = _DIVERGED.match(message)
    return None if match is None else Divergence(float(match[1]), match[2])
