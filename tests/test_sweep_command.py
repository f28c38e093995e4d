"""``teleop sweep`` bad input: one line on stderr, exit 2, nothing written."""

import os
import subprocess
import sys
from pathlib import Path

import pytest

from teleop.cli.main import main

GOOD = """
base = "paper"
duration_s = 1.0
[axes]
"null_space.gain" = [1.0, 2.0]
"""


@pytest.mark.parametrize(
    ("axes", "words"),
    [
        ('"null_space.gian" = [1.0, 2.0]', "unknown config key 'null_space.gian'"),
        ('"null_space.gain" = [1.0, -2.0]', "point 1 {null_space.gain = -2.0}"),
        ('"master.q0" = [[0.1, 0.2, 0.3]]', "master.q0 has 3 entries"),  # caught by resolution
        ('"walls.3.stiffness" = [[1.0, 1.0]]', "walls.3.stiffness"),
    ],
)
def test_a_bad_axis_key_or_value_is_one_line_exit_2_and_nothing_written(
    tmp_path, capsys, axes, words
):
    spec = tmp_path / "bad.toml"
    spec.write_text(f'base = "paper"\n[axes]\n{axes}\n')
    out = tmp_path / "out"
    assert main(["sweep", str(spec), "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and words in err and "bad.toml" in err
    assert not out.exists()


def test_the_installed_command_refuses_a_bad_key_without_a_traceback(tmp_path):
    spec = tmp_path / "bad.toml"
    spec.write_text('base = "paper"\nduraton_s = 1.0\n[axes]\n"null_space.gain" = [1.0]\n')
    done = subprocess.run(
        [sys.executable, "-m", "teleop", "sweep", str(spec), "--out", str(tmp_path / "o")],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert done.returncode == 2 and "Traceback" not in done.stderr
    assert done.stderr.count("\n") == 1 and "'duraton_s'" in done.stderr
    assert not (tmp_path / "o").exists()


@pytest.mark.parametrize(
    ("extra", "words"),
    [
        (["--scheduler", "localhost"], "give tcp://HOST:PORT"),
        (["--workers", "0"], "--workers 0"),
        (["--scheduler", "tcp://127.0.0.1:1"], "cannot reach the Dask scheduler"),
    ],
)
def test_bad_cluster_options_are_one_line(tmp_path, capsys, extra, words):
    spec = tmp_path / "good.toml"
    spec.write_text(GOOD)
    out = tmp_path / "out"
    assert main(["sweep", str(spec), "--out", str(out), *extra]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and words in err
    assert not out.exists()


def test_a_folder_of_an_earlier_sweep_needs_resume_and_a_foreign_folder_is_refused(
    tmp_path, capsys
):
    spec = tmp_path / "good.toml"
    spec.write_text(GOOD)
    earlier = tmp_path / "earlier"
    (earlier / "points").mkdir(parents=True)
    assert main(["sweep", str(spec), "--out", str(earlier)]) == 2
    assert "pass --resume" in capsys.readouterr().err
    foreign = tmp_path / "foreign"
    foreign.mkdir()
    (foreign / "notes.txt").write_text("mine")
    assert main(["sweep", str(spec), "--out", str(foreign), "--resume"]) == 2
    assert "not a sweep ('notes.txt')" in capsys.readouterr().err
    assert main(["sweep-plot", str(foreign)]) == 2
    assert "is not a finished sweep" in capsys.readouterr().err
    assert sorted(p.name for p in foreign.iterdir()) == ["notes.txt"]


@pytest.fixture
def nothing_runs(monkeypatch):
    """Fail the test if the sweep gets as far as planning, warming up or starting Dask."""

    def refuse(*args, **kwargs):
        pytest.fail("the sweep went on past its checks")

    for target in ("teleop.sweep.plan.plan", "teleop.sweep.runner.warm_up_any"):
        monkeypatch.setattr(target, refuse)
    monkeypatch.setattr("teleop.sweep.runner.dask_client", refuse)


def _refused(capsys, args, *words):
    assert main(["sweep", *args]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "Traceback" not in err, err
    for word in words:
        assert word in err, err
    return err


def test_an_out_under_a_file_is_refused_before_anything_runs(tmp_path, capsys, nothing_runs):
    spec = tmp_path / "good.toml"
    spec.write_text(GOOD)
    (tmp_path / "afile").write_text("mine")
    out = str(tmp_path / "afile" / "sub")
    _refused(capsys, [str(spec), "--out", out], f"--out {out!r}", "is a file, not a folder")
    _refused(capsys, [str(spec), "--out", " "], "--out is empty")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["afile", "good.toml"]


def test_a_read_only_out_or_out_parent_is_refused_before_anything_runs(
    tmp_path, capsys, monkeypatch, nothing_runs
):
    import teleop.cli.output_folder as output_folder

    spec = tmp_path / "good.toml"
    spec.write_text(GOOD)
    ro = tmp_path / "ro"
    ro.mkdir()
    access = os.access  # as root a chmod restricts nothing: the check asks os.access
    monkeypatch.setattr(output_folder.os, "access", lambda p, m: Path(p) != ro and access(p, m))
    _refused(capsys, [str(spec), "--out", str(ro)], f"--out {str(ro)!r} is read-only")
    sub = str(ro / "sub")
    _refused(capsys, [str(spec), "--out", sub], "cannot be made", f"{str(ro)!r} is read-only")
    (ro / "points").mkdir()  # an earlier sweep: --resume writes into it too
    _refused(capsys, [str(spec), "--out", str(ro), "--resume"], "is read-only")
    assert sorted(p.name for p in ro.iterdir()) == ["points"]


@pytest.mark.parametrize(
    ("plot", "words"),
    [
        ('x = "nope"', "[plot] x = 'nope' is not an axis of the sweep; give one of 'null_space"),
        ('metric = "rms"', "[plot] metric = 'rms' is not a figure of the results"),
    ],
)
def test_a_bad_plot_entry_is_refused_before_anything_runs(
    tmp_path, capsys, nothing_runs, plot, words
):
    spec = tmp_path / "plot.toml"
    spec.write_text(f"{GOOD}[plot]\n{plot}\n")
    out = tmp_path / "out"
    _refused(capsys, [str(spec), "--out", str(out)], words, "plot.toml")
    assert not out.exists()


def test_a_sweep_name_that_is_no_plain_file_name_is_refused_and_nothing_written(
    tmp_path, capsys, monkeypatch, nothing_runs
):
    work = tmp_path / "a" / "b"
    work.mkdir(parents=True)
    monkeypatch.chdir(work)
    spec = work / "evil.toml"
    spec.write_text(f'name = "../../evil"\n{GOOD}')
    _refused(capsys, [str(spec)], "name '../../evil' must be a plain file name")
    assert sorted(str(p.relative_to(tmp_path)) for p in tmp_path.rglob("*")) == [
        "a",
        "a/b",
        "a/b/evil.toml",
    ]
