"""``teleop summary DIR``: the headline figures of a saved run (or its JSON)."""

from __future__ import annotations

import argparse
import json

from teleop.cli.commands import add_command
from teleop.cli.headline import headline
from teleop.simulation.run_folder import load_summary


def add_parser(sub) -> None:
    """Register ``summary`` on the sub-command parser."""
    p = add_command(sub, "summary")
    p.add_argument("run_dir", help="a folder written by 'teleop run' (or a sweep's point)")
    p.add_argument("--json", action="store_true", help="print summary.json instead")
    p.set_defaults(handler=run)


def run(args: argparse.Namespace) -> int:
    """Read and check the whole run (a sweep point: its summary), then print its summary."""
    path, summary = load_summary(args.run_dir)
    print(json.dumps(summary, indent=2) if args.json else headline(summary, path))
    return 0
