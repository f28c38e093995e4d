"""The loop-behind rule, one for ``teleop site`` and ``teleop merge``: over 5 % of the ticks
late (catching up) or missing their deadline is a warning that names ``--realtime``."""

from __future__ import annotations

from pathlib import Path

import pytest

from teleop.cli.merge_command import _warn_behind
from teleop.cli.site_command import _report
from teleop.net import behind_schedule
from teleop.net.behind_schedule import behind_warning, fell_behind
from teleop.net.site_loop import SiteRun


def _loop(late: int, misses: int, ticks: int = 1000) -> dict:
    return {"ticks": ticks, "median_period_s": 1e-3, "deadline_misses": misses, "late_ticks": late}


@pytest.mark.parametrize(
    "late, misses, behind", [(50, 0, False), (51, 0, True), (0, 50, False), (0, 51, True)]
)
def test_a_loop_fell_behind_above_five_percent_late_or_missed(late, misses, behind):
    assert fell_behind(_loop(late, misses)) == behind
    assert (behind_warning(_loop(late, misses)) is not None) == behind


def test_a_site_folder_without_late_ticks_counts_only_its_misses():
    loop = {"ticks": 100, "deadline_misses": 6}
    assert fell_behind(loop) and "0 of 100 ticks late" in behind_warning(loop)


def test_merge_warns_one_line_per_site_that_fell_behind(capsys):
    _warn_behind(
        {"clock_offset_s": 0.0, "master": {"loop": _loop(0, 0)}, "slave": {"loop": _loop(80, 3)}}
    )
    err = capsys.readouterr().err.splitlines()
    assert err == [
        "teleop merge: warning: the slave site: the loop fell behind real time: 80 of 1000 "
        "ticks late (catching up), 3 deadline misses; run with --realtime PRIORITY (SCHED_RR: "
        "root or CAP_SYS_NICE; docs/network.md)"
    ]
    _warn_behind({"master": {"loop": _loop(60, 0)}, "slave": {"loop": _loop(0, 70)}})
    err = capsys.readouterr().err.splitlines()
    assert [line.split(":")[2] for line in err] == [" the master site", " the slave site"]


def test_site_and_merge_follow_the_same_rule(monkeypatch, capsys):
    loop = _loop(10, 0)  # 1 %: no warning at 5 %
    monkeypatch.setattr(behind_schedule, "LATE_SHARE", 0.005)
    _report("slave", SiteRun(None, {"loop": loop}, 0, None), Path("s"))
    _warn_behind({"master": {"loop": loop}, "slave": {"loop": _loop(0, 0)}})
    err = capsys.readouterr().err.splitlines()
    assert len(err) == 2 and err[0].startswith("teleop site slave: warning: the loop fell")
    assert err[1].startswith("teleop merge: warning: the master site: the loop fell")
    assert err[0].split("warning: ")[1] == err[1].split("master site: ")[1]
