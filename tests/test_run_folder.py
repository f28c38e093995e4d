"""Reading run folders back: a complete run loads; a damaged one is one line, exit 2."""

from __future__ import annotations

import json
import shutil

import pytest
from cli_helpers import assert_refused

from teleop.cli.main import main
from teleop.errors import TeleopError
from teleop.simulation.run_folder import load_run


def test_a_complete_run_loads_with_config_summary_and_log(finished):
    run = load_run(finished)
    assert run.config["name"] == "paper" and run.summary["duration_s"] == pytest.approx(0.2)
    assert run.log.rows == 201 and run.log.columns[0] == "t"
    assert run.log.block("q1").shape == (201, 2)


def _cut(path, keep):
    path.write_bytes(path.read_bytes()[:keep])


def _lines(path, count):
    path.write_text("".join(path.read_text().splitlines(keepends=True)[:count]))


DAMAGES = {
    "empty-folder": (lambda d: [p.unlink() for p in d.iterdir()], "holds no log.csv"),
    "no-log": (lambda d: (d / "log.csv").unlink(), "holds no log.csv"),
    "no-layout": (lambda d: (d / "layout.json").unlink(), "holds no layout.json"),
    "no-summary": (lambda d: (d / "summary.json").unlink(), "holds no summary.json"),
    "no-config": (lambda d: (d / "config.toml").unlink(), "holds no config.toml"),
    "empty-log": (lambda d: (d / "log.csv").write_text(""), "log.csv' is empty"),
    "header-only-log": (lambda d: _lines(d / "log.csv", 1), "holds no rows"),
    "log-cut-mid-line": (lambda d: _cut(d / "log.csv", -37), "log.csv"),
    "log-cut-at-a-line": (lambda d: _lines(d / "log.csv", 120), "the log is truncated"),
    "log-not-numbers": (
        lambda d: _lines(d / "log.csv", 3) or open(d / "log.csv", "a").write("x" * 40 + "\n"),
        "log.csv",
    ),
    "summary-not-json": (lambda d: (d / "summary.json").write_text("{"), "is not JSON"),
    "summary-a-list": (lambda d: (d / "summary.json").write_text("[]"), "not a run summary"),
    "summary-of-one-site": (
        lambda d: (d / "summary.json").write_text('{"name": "paper", "site": "slave"}'),
        "join the two sites' folders with 'teleop merge",
    ),
    "config-bad-value": (
        lambda d: (d / "config.toml").write_text(
            (d / "config.toml").read_text().replace("duration_s = 0.2", "duration_s = -0.2")
        ),
        "duration_s must be > 0, got -0.2",
    ),
    "config-not-toml": (lambda d: (d / "config.toml").write_text("= ="), "is not valid TOML"),
    "layout-not-json": (lambda d: (d / "layout.json").write_text("nope"), "layout.json"),
    "layout-other-width": (
        lambda d: (d / "layout.json").write_text(
            json.dumps(
                json.loads((d / "layout.json").read_text())
                | {"groups": [{"name": "t", "size": 1, "unit": "s", "scalar": True}]}
            )
        ),
        "header does not match",
    ),
}


COMMANDS = {"plot": ["plot"], "summary": ["summary"], "replay-html": ["replay", "--html", "r.html"]}


@pytest.mark.parametrize("command", list(COMMANDS))
@pytest.mark.parametrize("damage", list(DAMAGES))
def test_a_damaged_run_is_refused_in_one_line_and_nothing_is_written(
    finished, tmp_path, monkeypatch, capsys, command, damage
):
    harm, message = DAMAGES[damage]
    shutil.copytree(finished, tmp_path / "run")
    harm(tmp_path / "run")
    monkeypatch.chdir(tmp_path)
    name, *flags = COMMANDS[command]
    assert_refused([name, "run", *flags], capsys, tmp_path, message)


@pytest.mark.parametrize("command", ["plot", "summary"])
def test_a_missing_folder_or_a_file_is_refused(tmp_path, monkeypatch, capsys, command):
    (tmp_path / "file.csv").write_text("t\n0\n")
    monkeypatch.chdir(tmp_path)
    assert_refused([command, "nowhere"], capsys, tmp_path, "'nowhere' does not exist")
    assert_refused([command, "file.csv"], capsys, tmp_path, "is a file, not a folder")


def test_the_python_reader_raises_a_teleop_error(finished, tmp_path):
    shutil.copytree(finished, tmp_path / "run")
    (tmp_path / "run" / "summary.json").unlink()
    with pytest.raises(TeleopError, match="summary.json"):
        load_run(tmp_path / "run")


def test_summary_prints_the_headline_and_plot_writes_into_the_run(finished, tmp_path, capsys):
    shutil.copytree(finished, tmp_path / "run")
    assert main(["summary", str(tmp_path / "run")]) == 0
    assert "coordination error: max" in capsys.readouterr().out
    assert main(["summary", str(tmp_path / "run"), "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["mode"] == "paper"
    assert main(["plot", str(tmp_path / "run")]) == 0
    assert any((tmp_path / "run" / "plots").glob("*.png"))
