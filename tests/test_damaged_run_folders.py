"""A run folder changed after it was written is refused in one line by every reader.

NaN rows, rows out of order, a summary nested 200,000 deep, a loop of symbolic links and a
name too long for the file system: ``summary``, ``plot`` and ``replay --html`` exit 2 with one
line and write nothing, as for a missing file.
"""

from __future__ import annotations

import shutil

import pytest
from cli_helpers import assert_refused

READERS = {
    "summary": lambda run: ["summary", run],
    "plot": lambda run: ["plot", run, "--out", "figures"],
    "replay": lambda run: ["replay", run, "--html", "run.html"],
}


def _rewrite_rows(folder, change) -> None:
    """Replace the rows of ``folder/log.csv`` (its header kept) by ``change(rows)``."""
    path = folder / "log.csv"
    header, *rows = path.read_text().splitlines()
    path.write_text("\n".join([header, *change(rows)]) + "\n")


def _nan_rows(rows: list[str]) -> list[str]:
    """Rows 50 .. 59 with every value but the time NaN (line 52 is the first)."""
    width = rows[0].count(",")
    for i in range(50, 60):
        rows[i] = rows[i].split(",")[0] + ",nan" * width
    return rows


def _swapped(rows: list[str]) -> list[str]:
    rows[80], rows[81] = rows[81], rows[80]  # line 83 now holds t = 0.080 s after 0.081
    return rows


@pytest.fixture
def copy(finished, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    shutil.copytree(finished, tmp_path / "run")
    return tmp_path / "run"


@pytest.mark.parametrize("reader", READERS)
def test_nan_rows_are_refused_with_their_line(copy, tmp_path, capsys, reader):
    _rewrite_rows(copy, _nan_rows)
    err = assert_refused(READERS[reader]("run"), capsys, tmp_path, "log.csv' line 52: q1 is not")
    assert "the log is damaged" in err


@pytest.mark.parametrize("reader", READERS)
def test_rows_out_of_order_are_refused_with_their_line(copy, tmp_path, capsys, reader):
    _rewrite_rows(copy, _swapped)
    assert_refused(READERS[reader]("run"), capsys, tmp_path, "line 83: t = 0.08 after 0.081")


@pytest.mark.parametrize("reader", READERS)
def test_a_summary_nested_too_deeply_is_refused(copy, tmp_path, capsys, reader):
    (copy / "summary.json").write_text("[" * 200_000 + "]" * 200_000)
    assert_refused(READERS[reader]("run"), capsys, tmp_path, "is nested too deeply")


@pytest.mark.parametrize("reader", READERS)
def test_a_loop_of_links_and_a_name_too_long_are_refused(tmp_path, monkeypatch, capsys, reader):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "a").symlink_to("b")
    (tmp_path / "b").symlink_to("a")
    assert_refused(READERS[reader]("a"), capsys, tmp_path, "is a loop of symbolic links")
    long = "r" * 300
    assert_refused(READERS[reader](long), capsys, tmp_path, "a name too long for the file")
