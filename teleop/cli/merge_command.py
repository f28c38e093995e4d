"""``teleop merge MASTER_DIR SLAVE_DIR --out DIR``: two sites' run folders as one run folder.

The result has the log layout of ``teleop run`` (plus the link's columns), its summary and
plots, so ``teleop plot``, ``summary`` and ``replay`` work on it (docs/network.md).
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from teleop.cli.commands import add_command
from teleop.cli.headline import headline
from teleop.cli.output_folder import OutputFolder
from teleop.cli.run_command import write_run
from teleop.configs.link_config import LinkConfig
from teleop.configs.pair_config import PairConfig
from teleop.errors import ConfigError
from teleop.net.behind_schedule import behind_warning
from teleop.net.merge import merge_logs
from teleop.net.merge_checks import check_configs, check_log, check_session, divergence
from teleop.simulation.link_summary import link_summary
from teleop.simulation.run_folder import CONFIG_FILE, SUMMARY_FILE, SUMMARY_LIMIT
from teleop.simulation.run_log import RunLog
from teleop.simulation.run_result import RunResult
from teleop.simulation.scenario import Scenario
from teleop.user_files import read_json, resolved

ROLES = ("master", "slave")
EXIT_INTERRUPTED = 130


def add_parser(sub) -> None:
    """Register ``merge`` on the sub-command parser."""
    p = add_command(sub, "merge")
    p.add_argument("master_dir", help="the master site's run folder")
    p.add_argument("slave_dir", help="the slave site's run folder")
    p.add_argument("--out", required=True, help="the merged run folder")
    p.add_argument("--force", action="store_true", help="replace an earlier run in --out")
    p.add_argument("--no-plots", action="store_true", help="do not write the PNG figures")
    p.set_defaults(handler=run)


def _site_summary(folder: str, role: str) -> dict:
    path = Path(folder) / SUMMARY_FILE
    try:
        summary = read_json(path, repr(str(path)), SUMMARY_LIMIT)
    except ConfigError as err:
        raise ConfigError(f"{str(path)!r} is missing or damaged ({err}): give a 'teleop site' "
                          "folder") from None  # fmt: skip
    if not isinstance(summary, dict) or summary.get("site") != role:
        raise ConfigError(
            f"{folder!r} is not a {role} site's run: it is {_what(summary)}; "
            f"give MASTER_DIR then SLAVE_DIR, each written by 'teleop site'"
        )
    return summary


def _what(summary) -> str:
    """What a folder's summary says the folder is (for messages)."""
    if isinstance(summary, dict) and summary.get("site") in ("master", "slave"):
        return f"the {summary['site']} site's run"
    if isinstance(summary, dict) and "duration_s" in summary:
        return "a whole run of 'teleop run' (both arms in one process: nothing to merge)"
    return "no site's run (its summary.json names no site)"


def _check_two_folders(master_dir: str, slave_dir: str) -> None:
    """MASTER_DIR and SLAVE_DIR are two folders."""
    if resolved(master_dir, repr(master_dir)) == resolved(slave_dir, repr(slave_dir)):
        raise ConfigError(
            f"MASTER_DIR {master_dir!r} and SLAVE_DIR {slave_dir!r} are the same folder; "
            "give the master site's folder then the slave site's"
        )


class MergedRecord:
    """What ``write_run`` needs of the merged run: its config and its summary."""

    def __init__(self, scenario: Scenario, master: dict, slave: dict, theta: float):
        self.config, self._scenario = scenario.config, scenario
        self._sites, self._theta = (master, slave), theta

    def summary(self, result: RunResult) -> dict:
        """The run's summary, the link block, and both sites' network blocks."""
        master, slave = self._sites
        net = master["net"]
        cfg = LinkConfig(
            delay_ms=net["delay_ms"],
            jitter_ms=net["jitter_ms"],
            jitter=net["jitter"],
            loss=net["loss"],
            burst_loss=net.get("burst_loss"),  # (site folders of before they were applied: none)
            rate_hz=net.get("rate_hz"),
            passivity=net["passivity"],
        )
        pm, ps = master["packets"], slave["packets"]
        packets = {key: pm[key] + ps[key] for key in ("sent", "lost", "late_dropped")}
        summary = self._scenario.summary(result)
        summary |= link_summary(result.log, cfg, packets, self._scenario.settling_time_s)
        keys = ("loop", "watchdog", "packets", "rejected", "one_way_min_s", "exit")
        summary["net"] = {"clock_offset_s": self._theta} | {
            s["site"]: {key: s[key] for key in keys} for s in self._sites
        }
        return summary


def run(args: argparse.Namespace) -> int:
    """Read and check both site folders (one session's?), join them, write the merged run."""
    dirs = (args.master_dir, args.slave_dir)
    config, sites = _read_sites(dirs)
    _check_out(args.out, dirs)
    folder = OutputFolder.check(args.out, config["name"], None, args.force)
    scenario = Scenario.from_config(config)
    mlog, slog = (
        _site_log(site_dir, role).view() for role, site_dir in zip(ROLES, dirs, strict=True)
    )
    dt = scenario.simulator.control_dt
    theta = check_session(mlog, slog, dt, sites["slave"]["net"], dirs)
    log = merge_logs(scenario, mlog, slog, theta)
    if log.rows == 0:
        raise ConfigError(f"{args.master_dir!r} and {args.slave_dir!r} share no time span")
    stopped = any((s.get("exit") or {}).get("status") == EXIT_INTERRUPTED for s in sites.values())
    diverged = divergence(sites, mlog, slog, theta, dt)
    result = RunResult(log, diverged, float(mlog.column("t_wall")[-1]), stopped)
    record = MergedRecord(scenario, sites["master"], sites["slave"], theta)
    out, summary = folder.write(
        lambda staging: write_run(record, result, staging, plots=not args.no_plots)
    )
    print(headline(summary, out))
    _warn_behind(summary["net"])
    return 0


def _read_sites(dirs: tuple[str, str]) -> tuple[PairConfig, dict[str, dict]]:
    """The master's config and both sites' summaries, checked to be of one config."""
    _check_two_folders(*dirs)
    sites = {
        role: _site_summary(site_dir, role) for role, site_dir in zip(ROLES, dirs, strict=True)
    }
    master, slave = (PairConfig.load(str(Path(d) / CONFIG_FILE)) for d in dirs)
    check_configs(master, slave, dirs)
    return master, sites


def _check_out(out: str, folders: tuple[str, str]) -> None:
    """``--out`` is neither one of the site folders nor inside one (it would change them)."""
    target = resolved(out, f"--out {out!r}")
    for site in folders:
        where = resolved(site, repr(site))
        if target == where or where in target.parents:
            raise ConfigError(
                f"--out {out!r} is one of the site folders it merges, or inside one; choose "
                "another --out"
            )


def _site_log(folder: str, role: str) -> RunLog:
    """A site folder's log, its rows checked (:func:`~teleop.net.merge_checks.check_log`)."""
    log = RunLog.read(folder)
    check_log(log, folder, role)
    return log


def _warn_behind(net: dict) -> None:
    """One line on stderr per site whose loop fell behind real time (as ``teleop site``)."""
    for site in ("master", "slave"):
        warning = behind_warning(net[site]["loop"])
        if warning is not None:
            print(f"teleop merge: warning: the {site} site: {warning}", file=sys.stderr)
