"""Files a config names are checked to be regular files and read within a size limit.

A device reads forever and a FIFO blocks its reader: each is refused in one line before it
is read, as is a file above its kind's limit (a sparse file: no disk space is used).
"""

from __future__ import annotations

import contextlib
import os
import threading
from pathlib import Path

import pytest
from cli_helpers import assert_refused

from teleop.errors import ConfigError
from teleop.simulation.operator_csv import OPERATOR_CSV_LIMIT
from teleop.user_files import MiB, read_json, read_text, resolved

RUN = ["run", "paper", "--duration", "0.05", "--no-plots", "--out", "run"]


@contextlib.contextmanager
def fifo(path: Path, unblock_after_s: float = 20.0):
    """A FIFO at ``path``; a reader that blocks on it gets an end of file after a while.

    (So that code that opens it and waits fails its test instead of hanging it.)
    """
    os.mkfifo(path)

    def unblock() -> None:
        with open(path, "w"):
            pass

    timer = threading.Timer(unblock_after_s, unblock)
    timer.daemon = True
    timer.start()
    try:
        yield path
    finally:
        timer.cancel()


def sparse(path: Path, size: int) -> Path:
    """A regular file of ``size`` bytes that takes no disk space."""
    with open(path, "wb") as f:
        f.truncate(size)
    return path


@pytest.fixture
def cli(tmp_path, monkeypatch, capsys):
    """``teleop ARGS`` from tmp_path: exit 2, one line holding the message, nothing written."""
    monkeypatch.chdir(tmp_path)
    return lambda args, message: assert_refused(args, capsys, tmp_path, message)


def test_an_operator_csv_that_is_a_device_is_refused_before_it_is_read(cli):
    err = cli([*RUN, "--set", 'operator.csv="/dev/zero"'], "is a character device")
    assert "operator.csv '/dev/zero'" in err and "not a regular file" in err


def test_an_operator_csv_that_is_a_fifo_is_refused_without_waiting_for_a_writer(cli, tmp_path):
    with fifo(tmp_path / "path.csv"):
        cli([*RUN, "--set", 'operator.csv="path.csv"'], "is a FIFO (named pipe), not a regular")


def test_an_operator_csv_above_the_limit_is_refused_in_one_line_that_says_the_limit(cli, tmp_path):
    sparse(tmp_path / "huge.csv", OPERATOR_CSV_LIMIT + 1)
    err = cli([*RUN, "--set", 'operator.csv="huge.csv"'], "more than the 32 MiB")
    assert "huge.csv" in err and "give a smaller file" in err


def test_a_urdf_above_the_limit_is_refused_before_it_is_parsed(cli, tmp_path):
    sparse(tmp_path / "arm.urdf", 33 * MiB)
    cli([*RUN, "--set", 'slave.urdf="arm.urdf"'], "more than the 32 MiB such a file may hold")
    with fifo(tmp_path / "pipe.urdf"):
        cli([*RUN, "--set", 'slave.urdf="pipe.urdf"'], "is a FIFO (named pipe), not a file")


def test_names_too_long_for_the_file_system_are_refused_in_one_line(cli):
    long = "a" * 300
    cli([*RUN, "--set", f'slave.urdf="{long}"'], "no robot")  # (a name, not a path)
    cli([*RUN, "--set", f'operator.csv="{long}.csv"'], "a name too long for the file system")
    cli(["run", f"{long}.toml", "--out", "run"], "is neither a TOML file nor a shipped config")


def test_the_readers_refuse_devices_folders_limits_and_deep_nesting(tmp_path):
    with pytest.raises(ConfigError, match="a character device"):
        read_text("/dev/zero", "x", 10)
    with pytest.raises(ConfigError, match="'x' is a folder"):
        read_text(tmp_path, "'x'", 10)
    (tmp_path / "a.json").write_text('{"a": 1}')
    assert read_json(tmp_path / "a.json", "a", 100) == {"a": 1}
    with pytest.raises(ConfigError, match="holds 8 bytes, more than the 7 bytes"):
        read_json(tmp_path / "a.json", "a", 7)
    (tmp_path / "deep.json").write_text("[" * 200_000 + "]" * 200_000)
    with pytest.raises(ConfigError, match="nested too deeply"):
        read_json(tmp_path / "deep.json", "deep", MiB)
    (tmp_path / "loop").symlink_to(tmp_path / "loop")
    with pytest.raises(ConfigError, match="a loop of symbolic links"):
        resolved(tmp_path / "loop", "--out 'loop'")
