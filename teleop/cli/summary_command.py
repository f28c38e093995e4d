"""``teleop summary DIR``: the headline figures of a saved run (or its JSON)."""

from __future__ import annotations

import argparse
import json

from teleop.cli.headline import headline
from teleop.simulation.run_folder import load_run


def add_parser(sub) -> None:
    """Register ``summary`` on the sub-command parser."""
    p = sub.add_parser("summary", help="print the headline figures of a run folder")
    p.add_argument("run_dir", help="a folder written by 'teleop run'")
    p.add_argument("--json", action="store_true", help="print summary.json instead")
    p.set_defaults(handler=run)


def run(args: argparse.Namespace) -> int:
    """Read and check the whole run, then print its summary."""
    folder = load_run(args.run_dir)
    print(
        json.dumps(folder.summary, indent=2) if args.json else headline(folder.summary, folder.path)
    )
    return 0
