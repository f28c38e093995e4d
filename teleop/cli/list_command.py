"""``teleop list``: the configs, sweeps and robots teleop knows (imports nothing heavy)."""

from __future__ import annotations

import argparse

from teleop.catalog import (
    example_robot_data_names,
    packaged_urdfs,
    shipped_configs,
    shipped_sweeps,
)
from teleop.cli.commands import add_command
from teleop.extras import installed


def add_parser(sub) -> None:
    """Register ``list`` on the sub-command parser."""
    p = add_command(sub, "list")
    p.set_defaults(handler=run)


def run(args: argparse.Namespace) -> int:
    """Print configs, sweep specs, shipped URDFs and example-robot-data robots."""
    for title, names in (
        ("configs (teleop run NAME)", shipped_configs()),
        ("sweeps (teleop sweep NAME)", shipped_sweeps()),
        ("shipped URDFs", packaged_urdfs()),
    ):
        print(f"{title}:")
        for name, path in names.items():
            print(f"  {name:24s} {path}")
    print("example-robot-data robots:")
    if installed("robots"):
        print("  " + ", ".join(example_robot_data_names()))
    else:
        print("  (not installed: pip install 'teleop[robots]')")
    return 0
