"""A real ``teleop run`` stopped by SIGINT or SIGTERM keeps what it computed, and a
``--force`` run stopped while it writes leaves the earlier run or the new one, never a mix.

Each test drives a ``python -m teleop run`` subprocess from a temporary folder; every
wait is bounded and the process is killed by its PID in a ``finally``.
"""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
from cli_helpers import snapshot

from teleop.cli.main import main
from teleop.simulation.run_folder import load_run

TIMEOUT_S = 120.0


def start(cwd: Path, *args: str, nohup: bool = False) -> subprocess.Popen:
    """``teleop run ARGS`` from ``cwd``; with ``nohup``, SIGHUP ignored as ``nohup`` starts it."""

    def ignore_hangups() -> None:
        signal.signal(signal.SIGHUP, signal.SIG_IGN)

    return subprocess.Popen(
        [sys.executable, "-m", "teleop", "run", *args],
        cwd=cwd,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        preexec_fn=ignore_hangups if nohup else None,
    )


def wait_for(condition, proc: subprocess.Popen, poll_s: float = 0.02) -> None:
    """Poll until ``condition()`` holds; fail if the process ends first or time runs out."""
    deadline = time.monotonic() + TIMEOUT_S
    while not condition():
        assert proc.poll() is None, proc.communicate()
        assert time.monotonic() < deadline, "timed out"
        time.sleep(poll_s)


def staged(parent: Path, name: str) -> list[Path]:
    return list(parent.glob(f".{name}.partial-*"))


def finish(proc: subprocess.Popen) -> tuple[int, str]:
    _, err = proc.communicate(timeout=TIMEOUT_S)
    return proc.returncode, err


def kill(proc: subprocess.Popen) -> None:
    if proc.poll() is None:
        os.kill(proc.pid, signal.SIGKILL)
        proc.wait(timeout=TIMEOUT_S)


@pytest.mark.parametrize("signum", [signal.SIGINT, signal.SIGTERM, signal.SIGHUP])
def test_a_signalled_run_keeps_its_log_summary_and_config(tmp_path, signum):
    proc = start(tmp_path, "paper", "--duration", "60", "--no-plots", "--out", "run")
    try:
        wait_for(lambda: staged(tmp_path, "run"), proc)  # simulating now
        time.sleep(1.0)
        os.kill(proc.pid, signum)
        code, err = finish(proc)
    finally:
        kill(proc)
    assert code == 130, err
    assert err.strip().splitlines() == [err.strip()] and "interrupted at t =" in err
    run = load_run(tmp_path / "run")  # complete and consistent: log, layout, summary, config
    assert run.summary["interrupted"] is True
    stopped_at = run.summary["duration_s"]
    assert 0.0 < stopped_at < 60.0
    assert run.log.rows == round(stopped_at * 1000) + 1
    assert run.config["duration_s"] == 60.0  # the config repeats the whole run
    assert sorted(p.name for p in tmp_path.iterdir()) == ["run"]  # no staging left


def test_a_run_started_with_hangups_ignored_outlives_its_terminal(tmp_path):
    proc = start(tmp_path, "paper", "--duration", "2", "--no-plots", "--out", "run", nohup=True)
    try:
        wait_for(lambda: staged(tmp_path, "run"), proc)  # simulating now
        os.kill(proc.pid, signal.SIGHUP)  # (as a closed terminal sends it)
        code, err = finish(proc)
    finally:
        kill(proc)
    assert code == 0, err
    assert load_run(tmp_path / "run").summary["interrupted"] is False


def _earlier_run(tmp_path: Path, monkeypatch) -> dict[str, str]:
    monkeypatch.chdir(tmp_path)
    sigterm = signal.getsignal(signal.SIGTERM)
    try:
        assert main(["run", "paper", "--duration", "0.1", "--out", "run"]) == 0
    finally:
        signal.signal(signal.SIGTERM, sigterm)
    return snapshot(tmp_path / "run")


@pytest.mark.parametrize("signals", [[signal.SIGTERM], [signal.SIGINT, signal.SIGINT], ["KILL"]])
def test_a_force_run_stopped_while_writing_leaves_one_whole_run(tmp_path, monkeypatch, signals):
    old = _earlier_run(tmp_path, monkeypatch)
    proc = start(tmp_path, "paper", "--duration", "1.0", "--out", "run", "--force")
    try:
        wait_for(lambda: any((s / "log.csv").exists() for s in staged(tmp_path, "run")), proc)
        for signum in signals:
            os.kill(proc.pid, signal.SIGKILL if signum == "KILL" else signum)
            time.sleep(0.2)  # a second signal while the first one's writing goes on
        code, err = finish(proc)
    finally:
        kill(proc)
    now = snapshot(tmp_path / "run")
    if now != old:  # then it is the new run, whole
        run = load_run(tmp_path / "run")
        assert run.summary["duration_s"] == pytest.approx(1.0) and run.log.rows == 1001
        assert run.config["duration_s"] == 1.0
        assert set(now) >= {"log.csv", "layout.json", "summary.json", "config.toml"}
    if signals == ["KILL"]:
        assert now == old  # killed: the staging folder is left aside, the old run whole
    else:
        if len(signals) == 1:  # one signal while writing: the writing is finished first
            assert now != old and "stop signal came while the run was written" in err
        assert code == 130, err
        assert "Traceback" not in err


def test_while_the_outputs_are_written_a_second_stop_signal_is_only_recorded():
    from teleop.cli.stop_request import StopRequest

    with StopRequest() as stop:
        os.kill(os.getpid(), signal.SIGINT)
        assert stop() and stop.signal == signal.SIGINT
        stop.hold()
        os.kill(os.getpid(), signal.SIGTERM)  # would raise KeyboardInterrupt before hold()
        os.kill(os.getpid(), signal.SIGINT)
        assert stop.signal == signal.SIGINT
    with pytest.raises(KeyboardInterrupt), StopRequest():
        os.kill(os.getpid(), signal.SIGINT)
        os.kill(os.getpid(), signal.SIGINT)


def catches_sigterm(pid: int) -> bool:
    """Whether the process has a SIGTERM handler (``teleop.cli.main`` sets one at once)."""
    try:
        status = Path(f"/proc/{pid}/status").read_text()
    except FileNotFoundError:  # it has ended (wait_for says how)
        return False
    caught = int(next(line for line in status.splitlines() if line.startswith("SigCgt:"))[7:], 16)
    return bool(caught >> (signal.SIGTERM - 1) & 1)


@pytest.mark.parametrize("after_s", [0.0, 0.2, 0.5, 0.8, 1.1])
def test_a_stop_signal_while_starting_up_stops_with_130_and_no_traceback(tmp_path, after_s):
    """Signals from main() on (before it, Python's own start-up answers them with a traceback).

    after_s [s] counts from the moment the command line set its handlers, so a slow machine
    shifts the whole start-up, not the phase the signal lands in.
    """
    proc = start(tmp_path, "paper", "--duration", "60", "--no-plots", "--out", "run")
    try:
        wait_for(lambda: catches_sigterm(proc.pid), proc, poll_s=0.002)
        time.sleep(after_s)  # imports, the config, the URDF (a library that swallows signals)
        proc.send_signal(signal.SIGINT)
        _, err = proc.communicate(timeout=TIMEOUT_S)
    finally:
        proc.kill()
    assert proc.returncode == 130, err
    assert "Traceback" not in err and "interrupted" in err.strip().splitlines()[-1]
    run = tmp_path / "run"
    assert not run.exists() or (run / "summary.json").exists()  # nothing, or a whole run


def test_an_interrupted_command_in_process_leaves_no_stop_behind(monkeypatch, tmp_path):
    from teleop.cli import run_command
    from teleop.cli.stop_request import StopRequest, interrupt_early

    def interrupted(config):
        interrupt_early(signal.SIGINT, None)  # as the signal would, while the scenario builds

    monkeypatch.setattr(run_command.Scenario, "from_config", staticmethod(interrupted))
    assert main(["run", "paper", "--duration", "0.05", "--out", str(tmp_path / "r")]) == 130
    with StopRequest() as stop:  # a later command in the same process is not stopped
        assert not stop()


def test_a_stop_signal_inside_an_import_is_only_noted_and_stops_at_the_next_stop_request(
    tmp_path, monkeypatch
):
    from teleop.cli.stop_request import StopRequest, forget_early_interrupts, interrupt_early

    (tmp_path / "swallowing_module.py").write_text(
        "import os, signal\n"
        "try:  # as trimesh does around its optional imports\n"
        "    os.kill(os.getpid(), signal.SIGINT)\n"
        "    CAUGHT = None\n"
        "except BaseException as err:\n"
        "    CAUGHT = err\n"
    )
    monkeypatch.syspath_prepend(str(tmp_path))
    previous = signal.signal(signal.SIGINT, interrupt_early)
    try:
        forget_early_interrupts()
        import swallowing_module

        assert swallowing_module.CAUGHT is None  # nothing was raised into the import
        with pytest.raises(KeyboardInterrupt), StopRequest():
            pass
        with pytest.raises(KeyboardInterrupt):  # outside an import it raises at once
            os.kill(os.getpid(), signal.SIGINT)
    finally:
        signal.signal(signal.SIGINT, previous)
        forget_early_interrupts()
        sys.modules.pop("swallowing_module", None)


def test_a_command_that_finishes_after_a_signal_noted_in_an_import_exits_with_130(
    monkeypatch, capsys
):
    from teleop.cli import list_command
    from teleop.cli.stop_request import note_early

    def listed(args):
        note_early(signal.SIGINT, None)  # as interrupt_early does inside an import
        return 0

    monkeypatch.setattr(list_command, "run", listed)
    assert main(["list"]) == 130
    assert capsys.readouterr().err.strip() == "teleop list: interrupted"


def test_a_stop_signal_inside_numba_or_an_import_is_not_raised_there():
    from teleop.cli.stop_request import unsafe_to_raise

    namespace = {"__name__": "numba.core.dispatcher", "sys": sys}
    exec("def current():\n    return sys._getframe()", namespace)
    assert unsafe_to_raise(namespace["current"]())
    assert not unsafe_to_raise(sys._getframe())
