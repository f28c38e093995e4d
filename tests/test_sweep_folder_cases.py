"""A sweep folder changed after it was written: ``--resume`` runs again what holds no result,
and ``sweep-plot`` refuses what is not a sweep's table in one line (exit 2, nothing written).

A point folder that holds no result that reads back (empty, a loop of links, a damaged
``failure.json``) is not finished: it is run again and the rewritten table holds its row.
"""

from __future__ import annotations

import csv
import shutil
import tomllib

import pyarrow as pa
import pyarrow.parquet as pq
import pytest
from cli_helpers import assert_refused, run_cli

from teleop.cli.main import main
from teleop.errors import ConfigError
from teleop.sweep.results import read_table
from teleop.sweep.spec import SweepSpec

SPEC = """base = "paper"
duration_s = 0.02
integrator = "semi_implicit"
[axes]
"null_space.gain" = [1.0, 3.0]
"""
QUIET = ["--quiet", "--no-plots"]


@pytest.fixture
def sweep(tmp_path, monkeypatch, in_process_dask):
    """A finished two-point sweep in tmp_path/out (the current folder): (spec, out)."""
    monkeypatch.chdir(tmp_path)
    spec = tmp_path / "spec.toml"
    spec.write_text(SPEC)
    assert main(["sweep", str(spec), "--out", "out", *QUIET]) == 0
    return spec, tmp_path / "out"


def _resume(spec, out, capsys) -> str:
    capsys.readouterr()
    assert main(["sweep", str(spec), "--out", str(out), "--resume", *QUIET]) == 0
    return capsys.readouterr().out


def _points_of_the_csv(out) -> list[str]:
    with open(out / "results.csv") as f:
        return [row["point"] for row in csv.DictReader(f)]


@pytest.mark.parametrize("damage", ["empty", "loop", "failure-json", "summary-json"])
def test_a_point_that_holds_no_result_is_run_again_and_keeps_its_row(sweep, capsys, damage):
    spec, out = sweep
    first, second = sorted((out / "points").iterdir())
    shutil.rmtree(second)
    if damage == "empty":
        second.mkdir()
    elif damage == "loop":
        second.symlink_to(second.name)
    else:
        second.mkdir()
        (second / damage.replace("-", ".")).write_text('{"cause": ')
    assert "1 points run, 1 skipped" in _resume(spec, out, capsys)
    assert [r["status"] for r in read_table(out)] == ["stable", "stable"]
    assert _points_of_the_csv(out) == [first.name, second.name]
    assert (second / "summary.json").is_file() and not second.is_symlink()


def test_resume_refuses_a_sweep_toml_nested_too_deeply_in_one_line(sweep, capsys):
    spec, out = sweep
    (out / "sweep.toml").write_text("x = " + "[" * 50_000 + "]" * 50_000 + "\n")
    args = ["sweep", str(spec), "--out", str(out), "--resume", *QUIET]
    err = assert_refused(args, capsys, out.parent, "its sweep.toml is not a sweep spec")
    assert "nested too deeply" in err


def test_a_points_entry_that_is_a_file_is_refused_before_anything_runs(tmp_path, capsys):
    (tmp_path / "out").mkdir()
    (tmp_path / "out" / "points").write_text("not a folder")
    (tmp_path / "spec.toml").write_text(SPEC)
    args = ["sweep", str(tmp_path / "spec.toml"), "--out", str(tmp_path / "out"), "--resume"]
    err = assert_refused(args, capsys, tmp_path, "its 'points' is a file, not a folder")
    assert "choose another --out" in err


@pytest.mark.parametrize(
    "damage, message",
    [
        ("garbage", "is not a Parquet table"),
        ("foreign", "is not this sweep's results table (it has no column 'status')"),
        ("empty", "is not this sweep's results table (it holds no row)"),
        ("junk-spec", "sweep.toml' is not valid TOML"),
        ("no-spec", "axis 'null_space.gain' = 3"),
        ("deep-spec", "is nested too deeply to be read"),
    ],
)
def test_sweep_plot_refuses_a_table_or_spec_that_is_not_the_sweeps(sweep, capsys, damage, message):
    _, out = sweep
    table = out / "results.parquet"
    if damage == "garbage":
        table.write_bytes(b"PAR1 this is no parquet file PAR1")
    elif damage in ("foreign", "empty"):
        rows = [{"point": "a", "x": 1.0}] if damage == "foreign" else []
        schema = pa.schema([("point", pa.string()), ("x", pa.float64())])
        pq.write_table(pa.Table.from_pylist(rows, schema=schema), table)
    elif damage == "junk-spec":
        (out / "sweep.toml").write_text("base = [\n")
    elif damage == "no-spec":
        (out / "sweep.toml").write_text('base = "paper"\n[axes]\n"null_space.gain" = 3\n')
    else:
        (out / "sweep.toml").write_text("x = " + "[" * 50_000 + "]" * 50_000 + "\n")
    assert_refused(["sweep-plot", str(out)], capsys, out.parent, message)


@pytest.mark.parametrize("locked", ["out", "out/plots"])
def test_sweep_plot_into_a_read_only_folder_is_refused(sweep, capsys, locked):
    _, out = sweep
    if locked == "out/plots":
        (out / "plots").mkdir()  # (else the maps would make it in out)
    (out.parent / locked).chmod(0o555)
    assert_refused(["sweep-plot", str(out)], capsys, out.parent, "is read-only: the maps are drawn")
    assert run_cli(["sweep-plot", str(out / "points")], capsys)[0] == 2  # (not a sweep)


@pytest.mark.parametrize(
    "text, message",
    [
        ('[axes]\n"link.delay_ms" = [0, 10]\n[axes.link]\ndelay_ms = [25]\n', "axis"),
        ('"link.delay_ms" = 5\n[link]\ndelay_ms = 10\n[axes]\n"shape.kp" = [[1, 1]]\n', "key"),
    ],
)
def test_a_key_given_twice_under_two_spellings_is_refused(text, message):
    with pytest.raises(ConfigError, match=f"{message} 'link.delay_ms' is given twice"):
        SweepSpec.from_dict(tomllib.loads('base = "paper"\n' + text), "s.toml")


def test_a_key_fixed_and_swept_is_refused():
    raw = {"base": "paper", "duration_s": 1.0, "axes": {"duration_s": [1.0, 2.0]}}
    with pytest.raises(ConfigError, match="'duration_s' is both a fixed key and an axis"):
        SweepSpec.from_dict(raw, "s.toml")
