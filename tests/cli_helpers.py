"""Helpers of the CLI tests: file hashes of a folder, the CLI run in-process."""

from __future__ import annotations

import hashlib
import signal
from pathlib import Path

from teleop.cli.main import main


def snapshot(root: Path) -> dict[str, str]:
    """Every path under ``root`` with the SHA-256 of its content ("/" for a folder)."""
    return {
        str(p.relative_to(root)): hashlib.sha256(p.read_bytes()).hexdigest() if p.is_file() else "/"
        for p in sorted(root.rglob("*"))
    }


def run_cli(args, capsys) -> tuple[int, str]:
    """``teleop ARGS`` in this process: (exit code, stderr); SIGTERM's handler restored."""
    sigterm = signal.getsignal(signal.SIGTERM)
    try:
        code = main([str(a) for a in args])
    except SystemExit as stop:  # argparse's usage errors
        code = stop.code
    finally:
        signal.signal(signal.SIGTERM, sigterm)
    return code, capsys.readouterr().err


def assert_refused(args, capsys, root: Path, message: str, expect: int = 2) -> str:
    """The command exits ``expect`` with one line holding ``message``; ``root`` unchanged."""
    before = snapshot(root)
    code, err = run_cli(args, capsys)
    assert code == expect, err
    assert len(err.strip().splitlines()) == 1, err
    assert "Traceback" not in err
    assert message in err, err
    assert snapshot(root) == before  # nothing written, nothing removed
    return err
