"""``teleop plot`` and ``replay --html`` write all of their output or none of it.

A full disk (simulated: the writes fail with ENOSPC after part of a file) leaves the output
folder or file as it was, with one line and exit 5; a folder made read-only is refused
before anything is drawn, as ``teleop run --out`` refuses it (also for root).
"""

from __future__ import annotations

import errno
import os
import shutil
import tracemalloc

import numpy as np
import pytest
from cli_helpers import assert_refused, full_disk, run_cli, snapshot
from matplotlib.figure import Figure

from teleop.simulation.log_layout import log_layout
from teleop.simulation.run_log import RunLog
from teleop.viz.plot_data import EXACT_ROWS, PlotData
from teleop.viz.plots import FIGURES, write_figures


@pytest.fixture
def work(finished, tmp_path, monkeypatch):
    """A copy of the run in a fresh current folder."""
    shutil.copytree(finished, tmp_path / "run")
    monkeypatch.chdir(tmp_path)
    return tmp_path


def _disk_full_after(monkeypatch, figures: int) -> None:
    """The figure after ``figures`` of them fills the disk half-way through its file."""
    save, saved = Figure.savefig, []

    def savefig(fig, path, *args, **kwargs):
        if len(saved) == figures:
            with open(path, "wb") as f:
                f.write(b"\x89PNG\r\n")  # (what a full disk leaves of it)
            raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))
        saved.append(path)
        return save(fig, path, *args, **kwargs)

    monkeypatch.setattr(Figure, "savefig", savefig)


def test_plot_on_a_full_disk_writes_no_figure_and_keeps_the_earlier_ones(work, capsys, monkeypatch):
    assert run_cli(["plot", "run", "--out", "figures"], capsys)[0] == 0
    before = snapshot(work)
    _disk_full_after(monkeypatch, 3)
    code, err = run_cli(["plot", "run", "--out", "figures", "--force"], capsys)
    assert code == 5 and len(err.strip().splitlines()) == 1, err
    assert "No space left on device; none was written" in err and "Traceback" not in err
    assert snapshot(work) == before  # the earlier figures whole, no part of a new one
    code, err = run_cli(["plot", "run", "--out", "new"], capsys)
    assert code == 5 and not (work / "new").exists(), err  # (a folder made for them: removed)


def test_replay_html_on_a_full_disk_leaves_the_earlier_file_as_it_was(work, capsys, monkeypatch):
    (work / "run.html").write_text("the earlier page")
    before = snapshot(work)
    full_disk(monkeypatch, "run.html", room=4096)
    code, err = run_cli(["replay", "run", "--html", "run.html", "--force"], capsys)
    assert code == 5 and len(err.strip().splitlines()) == 1, err
    assert "No space left on device; nothing was written" in err and "Traceback" not in err
    assert snapshot(work) == before


@pytest.mark.parametrize(
    "args",
    [["plot", "run", "--out", "locked"], ["plot", "run", "--out", "locked/figures"]],
)
def test_plot_into_a_read_only_folder_is_refused(work, capsys, args):
    (work / "locked").mkdir(mode=0o555)
    assert_refused(args, capsys, work, "is read-only; choose another --out, or make it writable")


def test_replay_html_into_a_read_only_folder_is_refused(work, capsys):
    (work / "locked").mkdir(mode=0o555)
    args = ["replay", "run", "--html", "locked/run.html"]
    err = assert_refused(args, capsys, work, "is read-only; give a file in another folder")
    assert "--html 'locked/run.html'" in err


SPIKE = 123_457  # the row of a spike in a long log


def _long_log(rows: int) -> RunLog:
    """A log of ``rows`` ticks of smooth columns, a one-tick spike of 40 in tau2_0."""
    log = RunLog(log_layout(2, 3, 2))
    for start in range(0, rows, 10_000):
        t = (start + np.arange(min(10_000, rows - start))) * 1e-3
        block = np.sin(np.outer(t, 1.0 + np.arange(log.layout.width) / 10))
        block[:, 0] = t
        if 0 <= SPIKE - start < len(t):
            block[SPIKE - start, log.layout.slice("tau2").start] = 40.0
        log._append_block(block)
    return log


def test_the_memory_the_figures_take_does_not_grow_with_the_log(tmp_path):
    log = _long_log(300_000)  # 5 min at 1 kHz; before: 114 MB of Python memory at 200,000
    tracemalloc.start()
    try:
        assert len(write_figures(log, tmp_path)) == len(FIGURES)
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    assert peak < 40e6, f"{peak / 1e6:.0f} MB"


def test_long_logs_are_drawn_from_a_bounded_reduction_that_keeps_their_extremes():
    log = _long_log(10 * EXACT_ROWS)
    t = np.arange(log.rows) * 1e-3
    drawn = PlotData(log)
    t_drawn, y_drawn = drawn.lines("tau2")[0]
    assert len(y_drawn) <= 4 * 4000 + 4 and np.max(y_drawn) == 40.0  # the spike is drawn
    assert np.all(np.diff(t_drawn) >= 0) and t_drawn[0] == 0.0 and t_drawn[-1] == t[-1]
    assert len(drawn.path("x1")) <= 20_001 and drawn.path("x1").shape[1] == 2
    assert len(FIGURES) == 7
