"""The ``teleop`` command line: inspect, list, run, replay, plot, summary, bench."""

from __future__ import annotations

import argparse
import importlib
import os
import signal
import sys
import threading
from collections.abc import Sequence

from teleop.cli.commands import COMMANDS, add_command
from teleop.cli.dependency_failure import dependency_line, failing_dependency
from teleop.cli.stop_request import (
    forget_early_interrupts,
    interrupt_early,
    interrupted_early,
    note_early,
    stop_if_requested,
    stop_signals,
)
from teleop.errors import TeleopError, WriteError
from teleop.extras import extra_of

EXIT_BAD_INPUT = 2
EXIT_WRITE_FAILED = 5  # the outputs could not be written in whole (kept where it says)
EXIT_INTERRUPTED = 130
EXIT_DEPENDENCY_FAILED = 1  # a dependency raised where it should not (one line names it)


class PipeSafeStdout:
    """``sys.stdout`` that outlives its reader: ``teleop list | head -1`` ends quietly.

    The first write or flush that finds the pipe closed (``BrokenPipeError``) points the
    stdout file descriptor at ``os.devnull`` (the Python docs' "Note on SIGPIPE") and lets the
    command go on: a run still writes its folder in whole and keeps its exit status, only
    what it prints after the reader left is dropped.
    """

    def __init__(self, stream):
        self.stream = stream
        self.reader_left = False

    def write(self, text: str) -> int:
        """Write ``text``; to nowhere once the reader has gone."""
        try:
            return self.stream.write(text)
        except BrokenPipeError:
            self._to_devnull()
            return len(text)

    def flush(self) -> None:
        """Flush; a closed pipe sends the buffered rest to ``os.devnull``."""
        try:
            self.stream.flush()
        except BrokenPipeError:
            self._to_devnull()
            try:
                self.stream.flush()  # (the buffer's rest, now into os.devnull)
            except BrokenPipeError:
                pass  # (no descriptor to point elsewhere: the rest is dropped)

    def __getattr__(self, name: str):
        return getattr(self.stream, name)

    def _to_devnull(self) -> None:
        self.reader_left = True
        devnull = os.open(os.devnull, os.O_WRONLY)
        try:
            os.dup2(devnull, self.stream.fileno())
        except (OSError, ValueError, AttributeError):
            pass  # (a stream without a descriptor: its rest is dropped with it)
        finally:
            os.close(devnull)


class OneLineParser(argparse.ArgumentParser):
    """An argument parser whose usage errors are one line on stderr (exit 2)."""

    def error(self, message: str):
        """Print ``PROG: error: MESSAGE (see PROG --help)`` and exit 2."""
        self.exit(EXIT_BAD_INPUT, f"{self.prog}: error: {message} (see '{self.prog} --help')\n")


def build_parser(argv: Sequence[str] | None = None) -> argparse.ArgumentParser:
    """The argument parser: the command that ``argv`` names in full, the others by name only.

    Only the module of the command asked for is imported (:data:`~teleop.cli.commands.COMMANDS`):
    ``teleop --help`` and ``teleop list`` load no numerical library. ``argv`` None: every
    command by name only (enough for ``--help`` and for a usage error).
    """
    parser = OneLineParser(
        prog="teleop",
        description="Passivity-based bilateral tele-operation of dissimilar robot arms.",
    )
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    wanted = next((a for a in argv or () if not a.startswith("-")), None)
    module = COMMANDS[wanted].module if wanted in COMMANDS else None
    for name, command in COMMANDS.items():
        if command.module != module:
            add_command(sub, name)
        elif name not in sub.choices:  # the module registers all of its commands
            importlib.import_module(f"teleop.cli.{module}").add_parser(sub)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run the CLI; a :class:`TeleopError` becomes one line on stderr and exit code 2.

    A :class:`~teleop.errors.WriteError` (outputs not written in whole; the line says where
    they are kept) exits with 5, SIGINT, SIGTERM or SIGHUP (a closed terminal) with 130
    (:func:`~teleop.cli.stop_request.stop_signals`). While the command modules load,
    a signal is only noted (:func:`~teleop.cli.stop_request.note_early`) and ends the command
    once they are in; after that it interrupts, except inside an import, where it is only
    noted, and is remembered for the next :class:`~teleop.cli.stop_request.StopRequest`
    (:func:`~teleop.cli.stop_request.interrupt_early`); a command that ends normally after
    a noted signal exits with 130. The previous signal handlers are restored on the way out.
    Output into a pipe whose reader has gone (``| head``) is dropped quietly
    (:class:`PipeSafeStdout`); the exit status stays the command's.
    """
    stdout = sys.stdout
    if stdout is None:  # (stdout closed, ``>&-``: print() writes nothing, as without teleop)
        return _main(argv)
    sys.stdout = guard = PipeSafeStdout(stdout)
    try:
        return _main(argv)
    finally:
        try:
            guard.flush()
        except (OSError, ValueError):
            pass  # (stdout closed or unusable: nothing more can be said on it)
        sys.stdout = stdout


def _main(argv: Sequence[str] | None) -> int:
    main_thread = threading.current_thread() is threading.main_thread()
    signals = stop_signals() if main_thread else ()  # (only the main thread may set them)
    previous = {s: signal.signal(s, note_early) for s in signals}  # while the modules load
    forget_early_interrupts()
    try:
        parser = build_parser(sys.argv[1:] if argv is None else argv)
        for s in signals:
            signal.signal(s, interrupt_early)
        if interrupted_early():
            print("teleop: interrupted", file=sys.stderr)
            return EXIT_INTERRUPTED
        return _run(parser, argv)
    finally:
        forget_early_interrupts()
        for signum, handler in previous.items():
            signal.signal(signum, handler)


def _run(parser: argparse.ArgumentParser, argv: Sequence[str] | None) -> int:
    command = "teleop"
    try:
        args = parser.parse_args(argv)
        command = f"teleop {args.command}"
        code = int(args.handler(args) or 0)
        if code == 0:
            stop_if_requested()  # a signal noted while a module was imported: say so
        return code
    except WriteError as err:
        print(f"{command}: error: {err}", file=sys.stderr)
        return EXIT_WRITE_FAILED
    except TeleopError as err:
        print(f"{command}: error: {err}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except KeyboardInterrupt:
        print(f"{command}: interrupted", file=sys.stderr)
        return EXIT_INTERRUPTED
    except ModuleNotFoundError as err:
        extra = extra_of(err.name or "")
        if extra is None:
            raise
        print(f"{command}: error: {command} needs the {extra!r} extra ({err.name} is not "
              f"installed): pip install 'teleop[{extra}]'", file=sys.stderr)  # fmt: skip
        return EXIT_BAD_INPUT
    except Exception as err:  # a dependency that misbehaves: one line naming it
        failing = None if os.environ.get("TELEOP_TRACEBACK") else failing_dependency(err)
        if failing is None:
            raise  # a bug of teleop's own: its traceback
        print(f"{command}: error: {dependency_line(err, *failing)}", file=sys.stderr)
        return EXIT_DEPENDENCY_FAILED


if __name__ == "__main__":
    sys.exit(main())
