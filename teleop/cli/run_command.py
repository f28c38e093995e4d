"""``teleop run CONFIG``: simulate a pair and write log, summary and config."""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

from teleop.cli.plot_command import write_plots
from teleop.configs.pair_config import PairConfig
from teleop.errors import ConfigError
from teleop.simulation.integrators import INTEGRATORS
from teleop.simulation.scenario import Scenario
from teleop.simulation.simulator import terminal_progress

EXIT_DIVERGED = 3


def add_parser(sub) -> None:
    """Register ``run`` on the sub-command parser."""
    p = sub.add_parser(
        "run", help="simulate a master-slave pair from a config, or from --master/--slave"
    )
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
    p.add_argument(
        "--mode", choices=["paper", "consistent"], default=None, help="decomposition variant"
    )
    p.add_argument("--out", default=None, help="output folder (default: a new one under runs/)")
    p.add_argument("--control-rate", type=float, default=None, help="control rate [Hz]")
    p.add_argument("--physics-rate", type=float, default=None, help="physics rate [Hz]")
    p.add_argument(
        "--integrator",
        choices=list(INTEGRATORS),
        default=None,
        help="rk4 (default: energy balance to ~1e-7) or semi_implicit (real time, ~1e-4)",
    )
    p.add_argument(
        "--true-human-torque",
        action="store_true",
        help="give the controller the true human torque instead of the observer's",
    )
    p.add_argument("--force", action="store_true", help="overwrite an earlier run in --out")
    p.add_argument(
        "--view",
        action="store_true",
        help="show the run live in a meshcat viewer, paced to real time",
    )
    p.add_argument("--open", action="store_true", help="with --view: open a browser")
    p.add_argument("--no-plots", action="store_true", help="do not write the PNG figures")
    p.set_defaults(handler=run)


def config_from_args(args: argparse.Namespace) -> PairConfig:
    """The config a command line asks for: a named/TOML config, or a pair from flags."""
    pair_flags = (
        args.master,
        args.slave,
        args.master_frame,
        args.slave_frame,
        args.master_q,
        args.slave_q,
        args.task,
    )
    if args.config is not None:
        if any(f is not None for f in pair_flags):
            raise ConfigError("give either CONFIG or --master/--slave flags, not both")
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
    config = config.with_overrides(
        duration_s=args.duration,
        mode=args.mode,
        control_rate_hz=args.control_rate,
        physics_rate_hz=args.physics_rate,
        integrator=args.integrator,
    )
    if args.true_human_torque:
        config.data["observer"]["enabled"] = False
    if args.control_rate is not None and args.physics_rate is None:
        config.data["physics_rate_hz"] = max(config["physics_rate_hz"], args.control_rate)
    return config


def run(args: argparse.Namespace) -> int:
    """Build the scenario, run it, write the outputs, print the headline figures."""
    config = config_from_args(args)
    out = _output_folder(args.out, config["name"], args.force)
    scenario = Scenario.from_config(config)
    on_tick = _live_view(scenario, args.open) if args.view else None
    progress = None if args.view else terminal_progress(f"teleop run {config['name']}")
    try:
        result = scenario.run(progress=progress, on_tick=on_tick)
    finally:
        if on_tick is not None:
            on_tick.scene.close()
    summary = scenario.summary(result)
    out.mkdir(parents=True, exist_ok=True)
    result.log.write_csv(out / "log.csv")
    (out / "summary.json").write_text(json.dumps(summary, indent=2) + "\n")
    (out / "config.toml").write_text(scenario.config.to_toml())
    if not args.no_plots:
        write_plots(result.log, out / "plots")
    print(headline(summary, out))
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


def _output_folder(out: str | None, name: str, force: bool) -> Path:
    if out is None:
        stamp = time.strftime("%Y%m%d-%H%M%S")
        path = Path("runs") / f"{name}-{stamp}"
        k = 1
        while path.exists():
            path = Path("runs") / f"{name}-{stamp}-{k}"
            k += 1
        return path
    path = Path(out)
    if (path / "summary.json").exists() or (path / "log.csv").exists():
        if not force:
            raise ConfigError(
                f"output folder {str(path)!r} holds an earlier run; choose another --out "
                "or pass --force to overwrite it"
            )
    elif path.exists() and not path.is_dir():
        raise ConfigError(f"output path {str(path)!r} exists and is not a folder")
    return path


def headline(summary: dict, out: Path) -> str:
    """A few lines with the figures a reader checks first."""
    e = summary["coordination_error_m"]
    settled = "-" if e["settled"] is None else f"{1e3 * e['settled']:.3f}"
    en = summary["energy"]
    return "\n".join(
        [
            f"mode {summary['mode']}, {summary['duration_s']:.1f} s simulated in "
            f"{summary['wall_clock_s']:.1f} s (x{summary['real_time_factor'] or 0:.2f} real time)",
            f"coordination error: max {1e3 * e['max']:.2f} mm, after settling {settled} mm, "
            f"final {1e3 * e['final']:.3f} mm",
            f"max |tau1| {summary['max_abs_tau1_Nm']:.3f} N m, max |tau2| "
            f"{summary['max_abs_tau2_Nm']:.3f} N m",
            f"wall contact {summary['wall_contact_s']:.2f} s, max force "
            f"{summary['max_wall_force_N']:.3f} N; observer rms error "
            f"{summary['observer_rms_error_Nm']:.2e} N m",
            f"energy balance residual {en['balance_residual_rel']:.2e} of the total work; "
            f"max W_ctrl {en['W_ctrl_max_J']:.3e} J",
            f"written to {out}/ (log.csv, summary.json, config.toml, plots/)",
        ]
    )
