"""Output into a pipe whose reader has gone (``teleop ... | head``): quiet, status kept."""

from __future__ import annotations

import os
import subprocess
import sys

import pytest

from teleop.simulation.run_folder import load_run


def closed_pipe_run(args, cwd) -> tuple[int, str]:
    """``teleop ARGS`` with its stdout pipe closed before it prints: (exit code, stderr).

    The read end is closed at once, so every write of the command finds no reader (EPIPE);
    the process is bounded by a timeout and killed by its PID if it outlives it.
    """
    proc = subprocess.Popen(
        [sys.executable, "-m", "teleop", *args],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        cwd=cwd,
    )
    try:
        proc.stdout.close()  # the reader leaves before the first line, as 'head' does after it
        err = proc.stderr.read().decode()
        return proc.wait(timeout=300), err
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait(timeout=10)
        proc.stderr.close()


@pytest.mark.parametrize(
    "args", [["list"], ["inspect", "panda"], ["--help"]], ids=["list", "inspect", "help"]
)
def test_a_reader_that_leaves_early_ends_the_command_quietly(tmp_path, args):
    code, err = closed_pipe_run(args, tmp_path)
    assert "Traceback" not in err and "BrokenPipe" not in err, err
    assert err == "" and code == 0


def test_a_run_into_a_closed_pipe_writes_its_folder_in_whole_and_keeps_its_status(tmp_path):
    code, err = closed_pipe_run(["run", "paper", "--duration", "0.2", "--out", "o"], tmp_path)
    assert "Traceback" not in err and code == 0, err
    run = load_run(tmp_path / "o")  # complete: log, layout, summary, config
    assert run.summary["duration_s"] == pytest.approx(0.2)
    assert any((tmp_path / "o" / "plots").glob("*.png"))


def test_a_diverging_run_into_a_closed_pipe_still_exits_3(tmp_path):
    args = ["run", "paper", "--duration", "4", "--control-rate", "100", "--no-plots"]
    code, err = closed_pipe_run([*args, "--out", "o"], tmp_path)
    assert code == 3 and "diverged at t =" in err and "Traceback" not in err, err
    assert (tmp_path / "o" / "log.csv").is_file()


def test_summary_json_into_a_closed_pipe_is_quiet(tmp_path):
    assert closed_pipe_run(["run", "paper", "--duration", "0.1", "--no-plots", "--out", "o"],
                           tmp_path)[0] == 0  # fmt: skip
    code, err = closed_pipe_run(["summary", "o", "--json"], tmp_path)
    assert (code, err) == (0, "")


@pytest.mark.parametrize("args", [["list"], ["run", "paper", "--duration", "0.05", "--no-plots"]])
def test_a_command_with_its_stdout_closed_runs_quietly(tmp_path, args):
    """``teleop ... >&-`` (a cron job, a daemon): Python has no sys.stdout; print() is a no-op."""
    proc = subprocess.Popen(
        [sys.executable, "-m", "teleop", *args],
        stderr=subprocess.PIPE,
        cwd=tmp_path,
        preexec_fn=lambda: os.close(1),  # the child starts with file descriptor 1 closed
    )
    try:
        err = proc.communicate(timeout=300)[1].decode()
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait(timeout=10)
    assert proc.returncode == 0 and "Traceback" not in err, err
