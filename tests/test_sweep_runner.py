"""Sweeps on Dask: a LocalCluster, a scheduler and a worker started as processes, and the
same four runs done one by one with ``teleop run --set``, give the same table; ``--resume``
after an interrupted sweep runs only the missing points; an axis of mixed lists keeps its table;
a point that raises in the warm-up is a result, not the end of the sweep."""

import json
import math
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from teleop.cli.main import main
from teleop.simulation.scenario import Scenario
from teleop.sweep.results import NUMBERS, figures, read_table

SPEC = """
base = "paper"
duration_s = {duration}
integrator = "semi_implicit"
[axes]
"null_space.gain" = [1.0, 3.0]
"operator.stiffness" = [[60.0, 60.0], [120.0, 120.0]]
"""
COMPARED = [k for k in NUMBERS if k != "wall_clock_s"]


def _write_spec(folder: Path, duration: float = 1.0) -> Path:
    path = folder / "four.toml"
    path.write_text(SPEC.format(duration=duration))
    return path


def _same(rows_a, rows_b):
    assert [r["point"] for r in rows_a] == [r["point"] for r in rows_b]
    for a, b in zip(rows_a, rows_b, strict=True):
        assert a["status"] == b["status"] == "stable"
        for key in COMPARED:
            x, y = float(a[key]), float(b[key])
            assert (math.isnan(x) and math.isnan(y)) or abs(x - y) <= 1e-12 * max(1, abs(x)), key


@pytest.fixture(scope="module")
def local_sweep(tmp_path_factory):
    """The four-point sweep on a LocalCluster of two processes."""
    folder = tmp_path_factory.mktemp("sweep")
    out = folder / "local"
    assert main(["sweep", str(_write_spec(folder)), "--out", str(out), "--workers", "2"]) == 0
    return folder, out


def test_a_local_sweep_writes_every_point_the_table_the_spec_and_the_plots(local_sweep):
    _, out = local_sweep
    rows = read_table(out)
    assert len(rows) == 4 and {r["null_space.gain"] for r in rows} == {1.0, 3.0}
    assert {r["operator.stiffness"] for r in rows} == {60.0, 120.0}
    for row in rows:
        point = out / "points" / row["point"]
        assert sorted(p.name for p in point.iterdir()) == ["config.toml", "summary.json"]
    assert (out / "results.csv").read_text().count("\n") == 5
    assert "null_space.gain" in (out / "sweep.toml").read_text()
    assert (out / "plots" / "stability_map.png").stat().st_size > 1000


def test_the_sweep_matches_the_same_points_run_one_by_one_with_teleop_run(local_sweep):
    folder, out = local_sweep
    rows = read_table(out)
    for row in rows:
        run = folder / f"run-{row['point']}"
        assignments = [
            "duration_s=1.0",
            'integrator="semi_implicit"',
            f"null_space.gain={row['null_space.gain']}",
            f"operator.stiffness=[{row['operator.stiffness']}, {row['operator.stiffness']}]",
        ]
        sets = [arg for a in assignments for arg in ("--set", a)]
        assert main(["run", "paper", *sets, "--out", str(run), "--no-plots"]) == 0
        alone = figures(json.loads((run / "summary.json").read_text()))
        _same([row], [{"point": row["point"], "status": "stable"} | alone])


def _scheduler_address(info: Path, scheduler: subprocess.Popen, timeout_s: float = 90.0) -> str:
    """The address a ``dask scheduler --port 0 --scheduler-file info`` bound (bounded wait).

    The scheduler picks its own free port and writes it: no port is chosen here, released and
    then bound by another process (which a third could take in between).
    """
    deadline = time.monotonic() + timeout_s
    while True:
        try:
            return json.loads(info.read_text())["address"]
        except (FileNotFoundError, json.JSONDecodeError, KeyError):
            assert scheduler.poll() is None, "the dask scheduler exited"
            assert time.monotonic() < deadline, "the dask scheduler wrote no address"
            time.sleep(0.2)


def _wait_for_worker(address: str, timeout_s: float = 90.0) -> None:
    from distributed import Client

    deadline = time.monotonic() + timeout_s
    with Client(address, timeout=timeout_s) as client:
        while not client.scheduler_info()["workers"]:
            assert time.monotonic() < deadline, "the dask worker did not connect"
            time.sleep(0.2)


def _stop(process: subprocess.Popen) -> None:
    if process.poll() is None:
        os.kill(process.pid, signal.SIGTERM)
        try:
            process.wait(timeout=15)
        except subprocess.TimeoutExpired:
            os.kill(process.pid, signal.SIGKILL)
            process.wait(timeout=15)


def test_a_sweep_on_a_scheduler_and_a_worker_in_other_processes_gives_the_same_table(
    local_sweep,
):
    folder, local = local_sweep
    info = folder / "scheduler.json"
    dask = [sys.executable, "-m", "dask"]  # the `dask` command of this interpreter
    quiet = {"stdout": subprocess.DEVNULL, "stderr": subprocess.DEVNULL}
    scheduler = worker = None
    try:
        scheduler = subprocess.Popen(
            [*dask, "scheduler", "--host", "127.0.0.1", "--port", "0", "--no-dashboard",
             "--scheduler-file", str(info)], **quiet)  # fmt: skip
        address = _scheduler_address(info, scheduler)
        worker = subprocess.Popen(
            [*dask, "worker", address, "--host", "127.0.0.1", "--nthreads", "1", "--no-nanny",
             "--no-dashboard"], **quiet)  # fmt: skip
        _wait_for_worker(address)
        out = folder / "remote"
        args = ["sweep", str(folder / "four.toml"), "--out", str(out), "--scheduler", address]
        assert main([*args, "--no-plots"]) == 0
    finally:
        for process in (worker, scheduler):
            if process is not None:
                _stop(process)
    _same(read_table(local), read_table(out))


def test_a_ctrl_c_to_the_process_group_is_one_line_and_resume_runs_only_the_missing_points(
    tmp_path, capsys
):
    spec = _write_spec(tmp_path, duration=2.0)
    out = tmp_path / "stopped"
    command = [sys.executable, "-m", "teleop", "sweep", str(spec), "--out", str(out)]
    with open(tmp_path / "stderr.txt", "w") as stderr:
        sweep = subprocess.Popen(
            [*command, "--workers", "1", "--quiet", "--no-plots"],
            stderr=stderr,
            start_new_session=True,  # its own process group, as a terminal's foreground job
        )
        try:
            deadline = time.monotonic() + 120
            while not _finished(out):
                assert sweep.poll() is None and time.monotonic() < deadline, "no point finished"
                time.sleep(0.05)
            os.killpg(sweep.pid, signal.SIGINT)  # Ctrl-C: the sweep and its worker processes
            code = sweep.wait(timeout=60)
        finally:
            _stop(sweep)
    done = _finished(out)
    assert code == 130 and 1 <= len(done) < 4, (code, sorted(done))
    err = (tmp_path / "stderr.txt").read_text()  # the workers ignore SIGINT: no tracebacks
    assert "Traceback" not in err and "KeyboardInterrupt" not in err, err
    assert err.count("\n") == 1 and "interrupted; the finished points are kept" in err, err
    assert main(["sweep", str(spec), "--out", str(out), "--resume", "--quiet"]) == 0
    report = next(x for x in capsys.readouterr().out.splitlines() if "points run" in x)
    assert f"{4 - len(done)} points run, {len(done)} skipped" in report
    assert _finished(out) >= done and len(read_table(out)) == 4
    assert not [p for p in (out / "points").iterdir() if p.name.startswith(".")]


def _finished(out: Path) -> set[str]:
    points = out / "points"
    if not points.is_dir():
        return set()
    return {p.name for p in points.iterdir() if not p.name.startswith(".")}


TINY = 'base = "paper"\nduration_s = 0.02\nintegrator = "semi_implicit"\n[axes]\n'
QUIET = ["--quiet", "--no-plots"]


def test_an_axis_mixing_equal_and_unequal_lists_keeps_its_table_also_on_resume(
    tmp_path, in_process_dask
):
    spec = tmp_path / "mixed.toml"
    spec.write_text(TINY + '"walls.0.stiffness" = [[15.0, 15.0], [15.0, 150.0]]\n')
    out = tmp_path / "mixed"
    for resume in ([], ["--resume"]):
        assert main(["sweep", str(spec), "--out", str(out), *QUIET, *resume]) == 0
        rows = read_table(out)
        assert [r["walls.0.stiffness"] for r in rows] == ["[15.0, 15.0]", "[15.0, 150.0]"]
        assert [r["status"] for r in rows] == ["stable", "stable"]
        assert (out / "results.csv").read_text().count("[15.0, 150.0]") == 1


def test_a_point_that_raises_in_the_warm_up_fails_on_its_worker_and_the_sweep_goes_on(
    tmp_path, capsys, monkeypatch, in_process_dask
):
    run = Scenario.run

    def raising_for_gain_1(scenario, *args, **kwargs):
        if scenario.config["null_space"]["gain"] == 1.0:
            raise ValueError("operands could not be broadcast together")
        return run(scenario, *args, **kwargs)

    monkeypatch.setattr(Scenario, "run", raising_for_gain_1)
    spec = tmp_path / "raising.toml"
    spec.write_text(TINY + '"null_space.gain" = [1.0, 3.0]\n')
    out = tmp_path / "raising"
    assert main(["sweep", str(spec), "--out", str(out), *QUIET]) == 0  # a traceback before
    assert "2 points run, 0 skipped (already finished), 1 failed" in capsys.readouterr().out
    rows = read_table(out)
    assert [r["status"] for r in rows] == ["failed", "stable"]
    assert rows[0]["cause"] == "ValueError: operands could not be broadcast together"
    failure = json.loads((out / "points" / rows[0]["point"] / "failure.json").read_text())
    assert "raising_for_gain_1" in failure["traceback"]
    # A failed point is a result: --resume keeps it and does not run it again.
    assert main(["sweep", str(spec), "--out", str(out), *QUIET, "--resume"]) == 0
    assert "0 points run, 2 skipped" in capsys.readouterr().out
    assert [r["status"] for r in read_table(out)] == ["failed", "stable"]


def test_a_table_that_cannot_be_written_keeps_the_points_and_resume_rebuilds_it(
    tmp_path, capsys, monkeypatch, in_process_dask
):
    import pyarrow.parquet as pq

    def read_only(table, where, *args, **kwargs):  # as root a chmod restricts nothing
        raise PermissionError(13, "Permission denied", where)

    spec = tmp_path / "ro.toml"
    spec.write_text(TINY + '"null_space.gain" = [1.0, 3.0]\n')
    out = tmp_path / "ro"
    with monkeypatch.context() as patch:
        patch.setattr(pq, "write_table", read_only)
        assert main(["sweep", str(spec), "--out", str(out), *QUIET]) == 5
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "Traceback" not in err, err
    assert f"cannot write the results table into {str(out)!r}: Permission denied" in err
    assert f"kept in {str(out / 'points')!r}" in err and "--resume' rebuilds the table" in err
    assert sorted(p.name for p in out.iterdir()) == ["points", "sweep.toml"]  # no temp files
    assert len(_finished(out)) == 2
    assert main(["sweep", str(spec), "--out", str(out), *QUIET, "--resume"]) == 0
    assert "0 points run, 2 skipped" in capsys.readouterr().out
    assert [r["status"] for r in read_table(out)] == ["stable", "stable"]


def test_the_warm_up_runs_one_point_of_each_kind_of_run(monkeypatch):
    from teleop.configs import PairConfig
    from teleop.sweep import runner
    from teleop.sweep.plan import Point

    base = PairConfig.load("paper_delayed")
    points = [
        Point(k, f"p{k}", {}, base.with_overrides({"link.passivity": layer, "shape.kp": [k, k]}))
        for k, layer in enumerate(["none", "tdpa", "tdpa", "tank", "none", "tank"])
    ]
    warmed = []
    monkeypatch.setattr(runner, "warm_up", lambda p: warmed.append(p.index) or None)
    assert [p.index for p in runner.warm_up_any(points)] == [0, 1, 3] == warmed
    warmed.clear()
    monkeypatch.setattr(runner, "warm_up", lambda p: warmed.append(p.index) or "Error: x")
    assert runner.warm_up_any(points, tries=2) == [] and warmed == [0, 4, 1, 2, 3, 5]
