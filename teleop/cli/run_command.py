"""``teleop run CONFIG``: simulate a pair and write log, summary and config."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import get_args

from teleop.cli.commands import add_command
from teleop.cli.headline import headline
from teleop.cli.output_folder import OutputFolder, discard
from teleop.cli.plot_command import write_plots
from teleop.cli.stop_request import StopRequest
from teleop.configs.config_model import IntegratorName, Mode, PlantName
from teleop.configs.overrides import parse_assignment
from teleop.configs.pair_config import PairConfig
from teleop.errors import ConfigError, WriteError
from teleop.extras import require
from teleop.simulation.run_folder import CONFIG_FILE, SUMMARY_FILE
from teleop.simulation.scenario import Scenario
from teleop.simulation.simulator import RunResult, terminal_progress
from teleop.sites.site_passivity import PASSIVITY

EXIT_DIVERGED = 3
EXIT_INTERRUPTED = 130


def add_set_option(p: argparse.ArgumentParser) -> None:
    """``--set KEY=VALUE`` (repeatable, a TOML value), the config overrides of run and site."""
    p.add_argument(
        "--set",
        dest="assignments",
        action="append",
        default=[],
        metavar="KEY=VALUE",
        help="set a config key, a TOML value (repeatable): --set shape.kp=[8.0,5.0]",
    )


def add_parser(sub) -> None:
    """Register ``run`` on the sub-command parser."""
    p = add_command(sub, "run")
    p.add_argument(
        "config",
        nargs="?",
        default=None,
        help="a shipped config name (see 'teleop list') or a TOML file",
    )
    p.add_argument("--master", help="master URDF, shipped name or example-robot-data name")
    p.add_argument("--master-frame", help="master end-effector frame")
    p.add_argument("--master-q", type=float, nargs="+", help="master initial q [rad]")
    p.add_argument("--slave", help="slave URDF, shipped name or example-robot-data name")
    p.add_argument("--slave-frame", help="slave end-effector frame")
    p.add_argument("--slave-q", type=float, nargs="+", help="slave initial q [rad]")
    p.add_argument("--task", help="task axes (x, y, z, xy, xz, yz, xyz) or pose")
    p.add_argument("--duration", type=float, default=None, help="simulated time [s]")
    p.add_argument("--mode", choices=get_args(Mode), default=None, help="decomposition variant")
    p.add_argument("--out", default=None, help="output folder (default: a new one under runs/)")
    p.add_argument("--control-rate", type=float, default=None, help="control rate [Hz]")
    p.add_argument("--physics-rate", type=float, default=None, help="physics rate [Hz]")
    p.add_argument(
        "--integrator",
        choices=get_args(IntegratorName),
        default=None,
        help="rk4 (default: energy balance to ~1e-7) or semi_implicit (real time, ~1e-4)",
    )
    p.add_argument(
        "--plant",
        choices=get_args(PlantName),
        default=None,
        help="pinocchio (default) or mujoco: real contacts with [[objects]] (docs/mujoco.md)",
    )
    p.add_argument(
        "--true-human-torque",
        action="store_true",
        help="give the controller the true human torque instead of the observer's",
    )
    add_set_option(p)
    p.add_argument("--delay-ms", type=float, default=None, help="[link] one-way delay [ms]")
    p.add_argument("--jitter-ms", type=float, default=None, help="[link] delay std [ms]")
    p.add_argument("--loss", type=float, default=None, help="[link] packet loss probability")
    p.add_argument("--passivity", choices=PASSIVITY, default=None, help="[link] passivity layer")
    p.add_argument("--force", action="store_true", help="replace an earlier run in --out")
    p.add_argument(
        "--view",
        action="store_true",
        help="show the run live in a meshcat viewer, paced to real time",
    )
    p.add_argument("--open", action="store_true", help="with --view: open a browser")
    p.add_argument("--no-plots", action="store_true", help="do not write the PNG figures")
    p.set_defaults(handler=run)


#: The flags that build a pair without a config, with the config key each one sets.
PAIR_FLAGS = {
    "--master": "master.urdf",
    "--slave": "slave.urdf",
    "--master-frame": "master.frame",
    "--slave-frame": "slave.frame",
    "--master-q": "master.q0",
    "--slave-q": "slave.q0",
    "--task": "task.axes",
}


def _flag(args: argparse.Namespace, flag: str):
    """The value of ``--some-flag`` on ``args`` (None: not given)."""
    return getattr(args, flag.removeprefix("--").replace("-", "_"))


def config_from_args(args: argparse.Namespace) -> PairConfig:
    """The config a command line asks for: a named/TOML config, or a pair from flags.

    Precedence: the config file, then the flags, then ``--set KEY=VALUE`` in order.
    """
    if args.config is not None:
        given = [(flag, key) for flag, key in PAIR_FLAGS.items() if _flag(args, flag) is not None]
        if given:
            flags = ", ".join(flag for flag, _ in given)
            sets = " ".join(f"--set {key}=..." for _, key in given)
            raise ConfigError(
                f"{flags} (a pair built from flags) cannot be given with CONFIG "
                f"{args.config!r}; to change the config use {sets}"
            )
        config = PairConfig.load(args.config)
    elif args.master is None or args.slave is None:
        raise ConfigError("give a CONFIG (see 'teleop list') or both --master and --slave")
    else:
        config = PairConfig.from_dict(
            {
                "name": "pair",
                "task": {"axes": args.task or "xyz"},
                "master": {"urdf": args.master, "frame": args.master_frame, "q0": args.master_q},
                "slave": {"urdf": args.slave, "frame": args.slave_frame, "q0": args.slave_q},
            },
            source="<flags>",
        )
    physics = args.physics_rate
    if args.control_rate is not None and physics is None:
        physics = max(config["physics_rate_hz"], args.control_rate)
    changes = {
        "duration_s": args.duration,
        "mode": args.mode,
        "control_rate_hz": args.control_rate,
        "physics_rate_hz": physics,
        "integrator": args.integrator,
        "plant": args.plant,
        "observer.enabled": False if args.true_human_torque else None,
        "link.delay_ms": args.delay_ms,  # any of these creates a [link] table
        "link.jitter_ms": args.jitter_ms,
        "link.loss": args.loss,
        "link.passivity": args.passivity,
    }
    changes |= dict(parse_assignment(text) for text in args.assignments)
    return config.with_overrides(changes)


def run(args: argparse.Namespace) -> int:
    """Check the output folder, build the scenario, run it, write the outputs atomically.

    Exit codes: 0 done, 2 bad input (nothing written), 3 diverged (the log up to there is
    kept), 5 outputs not written in whole (the staged folder kept and named), 130
    interrupted by SIGINT, SIGTERM or SIGHUP (the log so far is kept).
    """
    if args.view:
        require("viz", "teleop run --view")
    config = config_from_args(args)
    config_file = Path(args.config) if args.config and Path(args.config).is_file() else None
    folder = OutputFolder.check(args.out, config["name"], config_file, args.force)
    scenario = Scenario.from_config(config)
    with StopRequest() as stop:

        def fill(staging: Path) -> tuple[RunResult, dict]:
            try:
                result = _simulate(scenario, args, stop)
            except OSError as err:  # the log streams to a temporary file: a full disk
                discard(staging)
                raise WriteError(
                    f"the run's log could not be written while it ran ({err.strerror}); "
                    "nothing could be kept: free some disk space and run again"
                ) from None
            stop.hold()  # a second Ctrl-C must not lose what is being written
            return result, _write(scenario, result, staging, args.no_plots or result.interrupted)

        out, (result, summary) = folder.write(fill)
    print(headline(summary, out))
    return _report(result, out, stop())


def _simulate(scenario: Scenario, args, stop: StopRequest) -> RunResult:
    name = scenario.config["name"]
    on_tick = _live_view(scenario, args.open) if args.view else None
    progress = None if args.view else terminal_progress(f"teleop run {name}")
    try:
        return scenario.run(progress=progress, on_tick=on_tick, stop=stop)
    finally:
        if on_tick is not None:
            on_tick.scene.close()


def _write(scenario: Scenario, result: RunResult, folder: Path, no_plots: bool) -> dict:
    """Log, layout, summary and config (and the plots) into the staging folder."""
    return write_run(scenario, result, folder, plots=not no_plots)


def write_run(
    scenario: Scenario, result: RunResult, folder: Path, *, plots: bool = True, log: bool = True
) -> dict:
    """Write a run's summary and config (and its log, and the plots) into ``folder``.

    The one writer of run folders (``teleop run`` and the sweep's points); returns the summary.
    """
    summary = scenario.summary(result)
    try:
        if log:
            result.log.write(folder)
        (folder / SUMMARY_FILE).write_text(json.dumps(summary, indent=2) + "\n")
        (folder / CONFIG_FILE).write_text(scenario.config.to_toml())
        if plots:
            write_plots(result.log, folder / "plots")
    except OSError as err:
        raise WriteError(
            f"cannot write the run ({err.strerror}); what was written is kept in {str(folder)!r}"
        ) from None
    return summary


def _report(result: RunResult, out: Path, signalled: bool) -> int:
    if result.interrupted:
        t = result.log.last_row()[result.log.layout.slice("t").start] if result.log.rows else 0.0
        print(
            f"teleop run: interrupted at t = {t:.3f} s; the log so far is in {out}",
            file=sys.stderr,
        )
        return EXIT_INTERRUPTED
    if signalled:
        print(
            f"teleop run: a stop signal came while the run was written; it is complete in {out}",
            file=sys.stderr,
        )
        return EXIT_INTERRUPTED
    if result.diverged is not None:
        print(
            f"teleop run: diverged at t = {result.diverged.time_s:.3f} s: "
            f"{result.diverged.cause}; log kept up to there in {out}",
            file=sys.stderr,
        )
        return EXIT_DIVERGED
    return 0


def _live_view(scenario: Scenario, open_browser: bool):
    import webbrowser

    from teleop.viz.replay import LiveView, scene_for

    scene = scene_for(scenario)
    print(f"viewer: {scene.url}", flush=True)
    if open_browser:
        webbrowser.open(scene.url)
    return LiveView(scene)
