"""A folder of the wrong kind (a sweep, a sweep point, the same site twice, none at all) is
named as what it is, with the command that works on it; ``plot --out`` replaces nothing
it should not."""

from __future__ import annotations

import json
import shutil
import subprocess
import sys

import pytest
from cli_helpers import assert_refused, run_cli

from teleop.cli.main import main
from teleop.simulation.run_folder import SWEEP_SPEC_FILE, is_sweep_point, load_summary


@pytest.fixture
def sweep(finished, tmp_path, monkeypatch):
    """A sweep folder as 'teleop sweep' (without --logs) leaves it: points hold no log."""
    folder = tmp_path / "sw"
    point = folder / "points" / "p0"
    point.mkdir(parents=True)
    (folder / SWEEP_SPEC_FILE).write_text('base = "paper"\n')
    for name in ("summary.json", "config.toml"):
        shutil.copy(finished / name, point / name)
    failed = folder / "points" / "p1"
    failed.mkdir()
    shutil.copy(finished / "config.toml", failed / "config.toml")
    (failed / "failure.json").write_text('{"error": "ValueError: x"}')
    monkeypatch.chdir(tmp_path)
    return folder


def test_reading_a_run_folder_knows_the_sweep_file_names_without_loading_dask():
    """The names live once in teleop.sweep.files; the run-folder reader needs no Dask."""
    code = (
        "import sys; import teleop.simulation.run_folder, teleop.sweep.spec; "
        "heavy = {'dask', 'distributed', 'pandas'} & set(sys.modules); "
        "assert not heavy, heavy"
    )
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    assert done.returncode == 0, done.stderr


@pytest.mark.parametrize("command", [["plot"], ["replay", "--html", "r.html"]])
def test_plot_or_replay_of_a_sweep_folder_points_to_sweep_plot(sweep, tmp_path, capsys, command):
    name, *flags = command
    err = assert_refused([name, "sw", *flags], capsys, tmp_path, "is a sweep folder, not a run")
    assert "'teleop sweep-plot sw' draws its maps" in err


def test_summary_of_a_sweep_point_prints_its_figures(sweep, finished, capsys):
    assert is_sweep_point(sweep / "points" / "p0") and not is_sweep_point(finished)
    assert main(["summary", "sw/points/p0"]) == 0
    assert "coordination error: max" in capsys.readouterr().out
    assert main(["summary", "sw/points/p0", "--json"]) == 0
    assert json.loads(capsys.readouterr().out) == json.loads(
        (finished / "summary.json").read_text()
    )
    assert load_summary(finished)[1]["duration_s"] == pytest.approx(0.2)


def test_plot_of_a_sweep_point_without_its_log_says_how_to_get_one(sweep, tmp_path, capsys):
    err = assert_refused(["plot", "sw/points/p0"], capsys, tmp_path, "kept without its log")
    assert "'teleop run sw/points/p0/config.toml --out RUN'" in err


def test_summary_of_a_failed_sweep_point_names_its_failure_file(sweep, tmp_path, capsys):
    assert_refused(["summary", "sw/points/p1"], capsys, tmp_path, "failed: its cause is in failure")


def test_sweep_plot_of_a_missing_folder_or_a_run_says_so(finished, tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    err = assert_refused(["sweep-plot", "nosuch"], capsys, tmp_path, "'nosuch' does not exist")
    assert "give a folder written by 'teleop sweep'" in err
    shutil.copytree(finished, tmp_path / "run")
    assert_refused(["sweep-plot", "run"], capsys, tmp_path, "'teleop plot run' draws its figures")


def test_merge_of_one_folder_twice_says_they_are_the_same(finished, tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    shutil.copytree(finished, tmp_path / "x5")
    err = assert_refused(["merge", "x5", "./x5", "--out", "m"], capsys, tmp_path, "same folder")
    assert "MASTER_DIR 'x5' and SLAVE_DIR './x5'" in err
    shutil.copytree(finished, tmp_path / "x6")
    err = assert_refused(["merge", "x5", "x6", "--out", "m"], capsys, tmp_path, "a whole run")
    assert "None" not in err


def test_plot_out_elsewhere_refuses_a_run_folder_and_png_files_without_force(
    finished, tmp_path, monkeypatch, capsys
):
    monkeypatch.chdir(tmp_path)
    shutil.copytree(finished, tmp_path / "run")
    shutil.copytree(finished, tmp_path / "other")
    assert_refused(["plot", "run", "--out", "other"], capsys, tmp_path, "is a run folder")
    assert_refused(["plot", "run", "--out", "run"], capsys, tmp_path, "is a run folder")
    (tmp_path / "figs").mkdir()
    (tmp_path / "figs" / "energy_and_passivity.png").write_bytes(b"mine")
    err = assert_refused(["plot", "run", "--out", "figs"], capsys, tmp_path, "holds PNG files")
    assert "--force" in err
    code, err = run_cli(["plot", "run", "--out", "figs", "--force"], capsys)
    assert code == 0, err
    assert (tmp_path / "figs" / "energy_and_passivity.png").read_bytes() != b"mine"
    code, err = run_cli(["plot", "run"], capsys)  # its own plots/: drawn, and drawn again
    assert code == 0 and run_cli(["plot", "run"], capsys)[0] == 0, err
