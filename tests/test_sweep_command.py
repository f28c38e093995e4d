"""``teleop sweep`` bad input: one line on stderr, exit 2, nothing written."""

import subprocess
import sys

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
