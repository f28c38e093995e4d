"""Helpers of the CLI tests: file hashes of a folder, the CLI run in-process, a full disk."""

from __future__ import annotations

import builtins
import errno
import hashlib
import io
import os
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


class _FillingFile:
    """A file open for writing on a disk that fills after ``room`` more bytes."""

    def __init__(self, file, room: int):
        self._file, self._room = file, room

    def write(self, data) -> int:
        """Write what fits, then fail as a full disk does (ENOSPC)."""
        fits = data[: self._room]
        self._file.write(fits)
        self._room -= len(fits)
        if len(fits) < len(data):
            raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))
        return len(data)

    def __enter__(self):
        return self

    def __exit__(self, *exc) -> None:
        self._file.close()

    def __getattr__(self, name: str):
        return getattr(self._file, name)


def full_disk(monkeypatch, name_part: str, room: int = 1000) -> None:
    """Files opened for writing whose path holds ``name_part`` fill the disk after ``room`` bytes.

    ``open`` and ``io.open`` (``Path.write_text``) are wrapped for the test; every other file
    opens as usual. The partial content is really written, as a full disk leaves it.
    """
    real = io.open

    def fake_open(file, mode="r", *args, **kwargs):
        opened = real(file, mode, *args, **kwargs)
        where = os.readlink(f"/proc/self/fd/{opened.fileno()}")
        if any(c in mode for c in "wax+") and name_part in where:
            return _FillingFile(opened, room)
        return opened

    monkeypatch.setattr(builtins, "open", fake_open)
    monkeypatch.setattr(io, "open", fake_open)
