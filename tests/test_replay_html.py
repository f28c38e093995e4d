"""``teleop replay DIR --html FILE`` never replaces the run's files, nor a file without --force."""

from __future__ import annotations

import shutil

import pytest
from cli_helpers import assert_refused, run_cli

from teleop.simulation.run_folder import load_run


@pytest.fixture
def work(finished, tmp_path, monkeypatch):
    """A copy of the run in a fresh current folder: (folder, run)."""
    shutil.copytree(finished, tmp_path / "u4")
    monkeypatch.chdir(tmp_path)
    return tmp_path, tmp_path / "u4"


@pytest.mark.parametrize(
    "target", ["u4/log.csv", "u4/summary.json", "u4/new.html", "./u4/../u4/config.toml"]
)
def test_html_into_the_run_folder_is_refused_and_the_run_is_kept(work, capsys, target):
    root, run = work
    err = assert_refused(["replay", "u4", "--html", target], capsys, root, "inside the run folder")
    assert "--html" in err and "give a file outside it" in err
    assert load_run(run).log.rows == 201


def test_html_through_a_link_into_the_run_folder_is_refused(work, capsys):
    root, run = work
    (root / "elsewhere").symlink_to(run, target_is_directory=True)
    (root / "page.html").symlink_to(run / "log.csv")
    for target in ("elsewhere/log.csv", "page.html"):
        assert_refused(["replay", "u4", "--html", target], capsys, root, "inside the run folder")


def test_html_over_an_existing_file_needs_force(work, capsys):
    root, _ = work
    (root / "old.html").write_text("keep me")
    err = assert_refused(["replay", "u4", "--html", "old.html"], capsys, root, "exists")
    assert "--force to replace it" in err
    code, err = run_cli(["replay", "u4", "--html", "old.html", "--force"], capsys)
    assert code == 0, err
    assert (root / "old.html").read_text().startswith("<!DOCTYPE html>")


def test_html_to_a_new_file_outside_the_run_is_written(work, capsys):
    root, _ = work
    code, err = run_cli(["replay", "u4", "--html", "u4.html"], capsys)
    assert code == 0, err
    assert (root / "u4.html").stat().st_size > 1000
