"""A stop signal that came while a module was imported (only noted then, see
:mod:`teleop.cli.stop_request`) stops a sweep at its next poll: once the Dask client is up, and
while the points run (the wait for results wakes every 0.05 s); the finished points' table is
written and the one line names ``--resume`` only once the sweep folder exists."""

import signal
import threading
import time
from contextlib import contextmanager

import pytest

import teleop.sweep.runner as runner
from teleop.cli.main import main
from teleop.cli.stop_request import forget_early_interrupts, note_early
from teleop.sweep.point_run import run_point
from teleop.sweep.results import read_table

SPEC = 'base = "paper"\nduration_s = 0.02\nintegrator = "semi_implicit"\n[axes]\n'
SPEC += '"null_space.gain" = [1.0, 2.0, 3.0, 4.0]\n'
QUIET = ["--quiet", "--no-plots"]


@pytest.fixture
def spec(tmp_path):
    path = tmp_path / "four.toml"
    path.write_text(SPEC)
    yield path
    forget_early_interrupts()


_NOTED = threading.Event()


def _first_then_noted(data, source, target, logs=False):
    """Run the first point, then note a stop signal; the other points wait to be cancelled.

    At module level: a task's function may be pickled (by reference), also in process.
    """
    if data["null_space"]["gain"] != 1.0:
        _NOTED.wait(timeout=5.0)
        time.sleep(0.5)  # the sweep cancels the rest meanwhile
        raise RuntimeError("not run: the sweep was stopped")
    outcome = run_point(data, source, target, logs)
    note_early(signal.SIGINT, None)  # a signal only noted (it came inside an import)
    _NOTED.set()
    return outcome


def _finished(out):
    return sorted(p.name for p in (out / "points").iterdir() if not p.name.startswith("."))


def test_a_signal_noted_while_dask_started_stops_the_sweep_before_any_point_runs(
    tmp_path, capsys, monkeypatch, spec, in_process_dask
):
    started = runner.dask_client

    @contextmanager
    def noting(workers, scheduler, timeout_s=10.0):
        note_early(signal.SIGINT, None)  # as if Ctrl-C came inside `from distributed import`
        with started(workers, scheduler, timeout_s) as client:
            yield client

    monkeypatch.setattr(runner, "dask_client", noting)
    out = tmp_path / "out"
    assert main(["sweep", str(spec), "--out", str(out), *QUIET]) == 130
    err = capsys.readouterr().err
    assert err == "teleop sweep: interrupted\n", err  # no folder to point --resume to
    assert not out.exists()


def test_a_signal_noted_while_the_points_run_cancels_the_rest_and_keeps_the_finished_ones(
    tmp_path, capsys, monkeypatch, spec, in_process_dask
):
    _NOTED.clear()
    monkeypatch.setattr(runner, "run_point", _first_then_noted)
    out = tmp_path / "out"
    start = time.monotonic()
    assert main(["sweep", str(spec), "--out", str(out), *QUIET]) == 130
    assert time.monotonic() - start < 30.0
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "Traceback" not in err, err
    assert f"interrupted; the finished points are kept in {out} (run again with --resume" in err
    done = _finished(out)
    assert len(done) == 1 and done[0].startswith("0000-"), done
    rows = read_table(out)
    assert [(r["point"], r["status"]) for r in rows] == [(done[0], "stable")]
