"""``teleop bench [--json]``: control-step cost against Pinocchio's, real-time factor."""

from __future__ import annotations

import argparse
import json
import math

from teleop.cli.commands import add_command
from teleop.cli.stop_request import stop_if_requested
from teleop.configs.config_types import MAX_DURATION_S
from teleop.errors import ConfigError
from teleop.extras import require


def add_parser(sub) -> None:
    """Register ``bench`` on the sub-command parser."""
    p = add_command(sub, "bench")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.add_argument("--steps", type=int, default=10_000, help="control steps timed per pair")
    p.add_argument(
        "--sim-seconds",
        type=float,
        default=5.0,
        help="simulated time of the real-time-factor run [s]",
    )
    p.add_argument(
        "--profile",
        choices=["paper", "phantom3_panda"],
        default=None,
        help="instead: profile the control step of this pair by function (cProfile)",
    )
    p.add_argument(
        "--mujoco",
        action="store_true",
        help="instead: the tick on the MuJoCo plant against the Pinocchio plant, with and "
        "without contact (docs/mujoco.md)",
    )
    p.add_argument(
        "--link",
        action="store_true",
        help="instead: the split loop's tick through a 2 x 20 ms link per passivity layer "
        "against the control step (docs/delay.md)",
    )
    p.add_argument(
        "--memory",
        action="store_true",
        help="instead: peak memory of 'teleop run paper --no-plots' for 30 s and 300 s",
    )
    p.set_defaults(handler=run)


def run(args: argparse.Namespace) -> int:
    """Run the benchmark and print it."""
    _check(args)
    if args.mujoco:
        from teleop.plants.mujoco_bench import mujoco_benchmark, mujoco_table

        stop_if_requested()
        figures = mujoco_benchmark(paper_seconds=args.sim_seconds)
        print(json.dumps(figures, indent=2) if args.json else mujoco_table(figures))
        return 0
    if args.link:
        from teleop.benchmark.control_step_bench import paper_pair
        from teleop.benchmark.link_bench import link_costs, link_table

        stop_if_requested()
        costs = link_costs(paper_pair(), min(args.steps, 5000))
        print(json.dumps(costs, indent=2) if args.json else link_table(costs))
        return 0
    if args.memory:
        from teleop.benchmark.memory_bench import memory_figures, memory_table

        stop_if_requested()
        figures = memory_figures()
        print(json.dumps(figures, indent=2) if args.json else memory_table(figures))
        return 0
    from teleop.benchmark import profile_step, run_benchmark

    stop_if_requested()  # a signal that came while the modules were imported
    if args.profile is not None:
        print(profile_step(args.profile, steps=min(args.steps, 5000)))
        return 0
    figures = run_benchmark(steps=args.steps, sim_seconds=args.sim_seconds)
    print(json.dumps(figures, indent=2) if args.json else table(figures))
    return 0


def _check(args: argparse.Namespace) -> None:
    """Refuse a step count below 1 or a simulated time outside (0, MAX_DURATION_S] [s]."""
    if args.steps < 1:
        raise ConfigError(f"--steps {args.steps}: give a number of control steps >= 1")
    if args.mujoco:
        require("mujoco", "teleop bench --mujoco")
    seconds = args.sim_seconds
    if not (math.isfinite(seconds) and 0 < seconds <= MAX_DURATION_S):
        raise ConfigError(
            f"--sim-seconds {seconds:g}: give a simulated time > 0 and <= {MAX_DURATION_S:g} s"
        )


def table(figures: dict) -> str:
    """A plain-text table of the figures."""
    lines = [
        "pair             step median/p99 [us]  baseline [us]  ratio  RTF semi / rk4"
        "  tick ratio semi / rk4  balance semi / rk4  peak MB  log B/s",
        "---------------  --------------------  -------------  -----  --------------"
        "  ---------------------  ------------------  -------  -------",
    ]
    for name, p in figures["pairs"].items():
        semi, rk4 = p["integrators"]["semi_implicit"], p["integrators"]["rk4"]
        lines.append(
            f"{name:15s}  {p['step_us']['median']:8.1f} / {p['step_us']['p99']:8.1f}"
            f"  {p['baseline_us']['median']:13.1f}  {p['ratio']:5.1f}"
            f"  {semi['real_time_factor']:6.2f} / {rk4['real_time_factor']:5.2f}"
            f"  {semi['tick_ratio']:10.1f} / {rk4['tick_ratio']:8.1f}"
            f"  {semi['balance_residual_rel']:8.1e} / {rk4['balance_residual_rel']:7.1e}"
            f"  {p['peak_memory_mb']:7.1f}  {p['log_bytes_per_s']:7.0f}"
        )
    lines += [
        "",
        "scaling (phantom_omni_3dof -> slave, xyz):",
        "n2  slave               step median [us]  baseline [us]  ratio",
    ]
    for n2, row in figures["scaling"].items():
        lines.append(
            f"{n2:>2s}  {row['slave']:18s}  {row['step_us']['median']:16.1f}"
            f"  {row['baseline_us']['median']:13.1f}  {row['ratio']:5.1f}"
        )
    return "\n".join(lines)
