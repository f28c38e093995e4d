"""The ``teleop`` command line: inspect, list, run, replay, plot, summary, bench."""

from __future__ import annotations

import argparse
import signal
import sys
from collections.abc import Sequence

from teleop.errors import TeleopError, WriteError

EXIT_BAD_INPUT = 2
EXIT_WRITE_FAILED = 5  # the outputs could not be written in whole (kept where it says)
EXIT_INTERRUPTED = 130


class OneLineParser(argparse.ArgumentParser):
    """An argument parser whose usage errors are one line on stderr (exit 2)."""

    def error(self, message: str):
        """Print ``PROG: error: MESSAGE (see PROG --help)`` and exit 2."""
        self.exit(EXIT_BAD_INPUT, f"{self.prog}: error: {message} (see '{self.prog} --help')\n")


def build_parser() -> argparse.ArgumentParser:
    """The argument parser with one sub-command per module under ``teleop.cli``."""
    from teleop.cli import (
        bench_command,
        inspect_command,
        list_command,
        merge_command,
        plot_command,
        replay_command,
        run_command,
        site_command,
        summary_command,
        sweep_command,
    )

    parser = OneLineParser(
        prog="teleop",
        description="Passivity-based bilateral tele-operation of dissimilar robot arms.",
    )
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    for module in (
        inspect_command,
        list_command,
        run_command,
        replay_command,
        plot_command,
        summary_command,
        bench_command,
        sweep_command,
        site_command,
        merge_command,
    ):
        module.add_parser(sub)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run the CLI; a :class:`TeleopError` becomes one line on stderr and exit code 2.

    A :class:`~teleop.errors.WriteError` (outputs not written in whole; the line says where
    they are kept) exits with 5.
    """
    args = build_parser().parse_args(argv)
    signal.signal(signal.SIGTERM, _terminate)  # so that viewers and files are closed
    try:
        return int(args.handler(args) or 0)
    except WriteError as err:
        print(f"teleop {args.command}: error: {err}", file=sys.stderr)
        return EXIT_WRITE_FAILED
    except TeleopError as err:
        print(f"teleop {args.command}: error: {err}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except KeyboardInterrupt:
        print(f"teleop {args.command}: interrupted", file=sys.stderr)
        return EXIT_INTERRUPTED


def _terminate(signum, frame) -> None:
    raise KeyboardInterrupt


if __name__ == "__main__":
    sys.exit(main())
