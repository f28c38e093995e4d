"""``teleop list``: the configs, sweeps and robots teleop knows."""

from __future__ import annotations

import argparse

from teleop.robot.loading import example_robot_data_names
from teleop.robot.urdf_loading import packaged_urdfs


def add_parser(sub) -> None:
    """Register ``list`` on the sub-command parser."""
    p = sub.add_parser(
        "list", help="list the shipped configs and sweeps, and the robots teleop can load"
    )
    p.set_defaults(handler=run)


def run(args: argparse.Namespace) -> int:
    """Print configs, sweep specs, shipped URDFs and example-robot-data robots."""
    from teleop.configs import shipped_configs
    from teleop.sweep.spec import shipped_sweeps

    print("configs (teleop run NAME):")
    for name, path in shipped_configs().items():
        print(f"  {name:24s} {path}")
    print("sweeps (teleop sweep NAME):")
    for name, path in shipped_sweeps().items():
        print(f"  {name:24s} {path}")
    print("shipped URDFs:")
    for name, path in packaged_urdfs().items():
        print(f"  {name:24s} {path}")
    print("example-robot-data robots:")
    print("  " + ", ".join(example_robot_data_names()))
    return 0
