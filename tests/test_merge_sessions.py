"""``teleop merge`` joins the two ends of one session, and only those (docs/network.md).

Two real sessions of site processes on loopback (and one whose sites both diverge) give the
folders; each foreign or damaged pair is made from copies of them and refused in one line,
exit 2, nothing written. Every process is stopped by its PID (:mod:`net_helpers`).
"""

from __future__ import annotations

import shutil

import numpy as np
import pytest
from cli_helpers import assert_refused, run_cli
from net_helpers import site_pair

from teleop.configs.pair_config import PairConfig
from teleop.simulation.run_folder import load_run

RUN_S = 0.5


def _session(folder, *extra: str):
    """A master and a slave site run together into ``folder`` (master/, slave/)."""
    folder.mkdir()
    with site_pair(folder, "paper", RUN_S, list(extra)) as (master, slave, _):
        codes = master.finish(RUN_S + 120), slave.finish(60)
    return folder, codes


@pytest.fixture(scope="module")
def sessions(tmp_path_factory):
    """Two sessions of the same config, and one whose two sites diverge."""
    root = tmp_path_factory.mktemp("sessions")
    one, codes = _session(root / "one")
    assert codes == (0, 0)
    two, codes = _session(root / "two")
    assert codes == (0, 0)
    both, codes = _session(root / "both", "--set", "energy_limit_J=1e-5")
    assert codes == (3, 3)
    return one, two, both


@pytest.fixture
def work(sessions, tmp_path, monkeypatch):
    """Copies of the sessions' folders in a fresh current folder."""
    for session in sessions:
        shutil.copytree(session, tmp_path / session.name)
    monkeypatch.chdir(tmp_path)
    return tmp_path


def _merge(master: str, slave: str, *extra: str) -> list[str]:
    return ["merge", master, slave, "--out", "merged", "--no-plots", *extra]


def test_the_two_ends_of_a_session_merge_also_when_each_site_ran_its_own_time(work, capsys):
    config = work / "one" / "slave" / "config.toml"
    longer = PairConfig.load(config).with_overrides(duration_s=2 * RUN_S)  # (a per-site key)
    config.write_text(longer.to_toml())
    code, err = run_cli(_merge("one/master", "one/slave"), capsys)
    assert code == 0, err
    assert load_run(work / "merged").summary["diverged"] is None


def test_another_sessions_master_is_refused(work, capsys):
    err = assert_refused(_merge("two/master", "one/slave"), capsys, work, "did not receive")
    assert "give the two folders of one session" in err


def test_a_slave_run_with_another_config_is_refused(work, capsys):
    config = work / "one" / "slave" / "config.toml"
    config.write_text(PairConfig.load(config).with_overrides({"shape.kp": [3.0, 3.0]}).to_toml())
    err = assert_refused(_merge("one/master", "one/slave"), capsys, work, "shape.kp")
    assert "ran another config than 'one/master'" in err


def _rewrite_rows(log, change) -> None:
    header, *rows = log.read_text().splitlines()
    log.write_text("\n".join([header, *change(rows)]) + "\n")


def _shuffled(rows: list[str]) -> list[str]:
    return rows[:100] + rows[200:300] + rows[100:200] + rows[300:]


def _nan_row(rows: list[str]) -> list[str]:
    rows[150] = ",".join(["nan"] * (rows[150].count(",") + 1))
    return rows


@pytest.mark.parametrize(
    "site, change, message",
    [
        ("slave", _shuffled, "line 202: t = 0.1 after 0.299"),
        ("master", _nan_row, "line 152: t = nan after 0.149"),
    ],
)
def test_rows_out_of_order_or_nan_are_refused(work, capsys, site, change, message):
    _rewrite_rows(work / "one" / site / "log.csv", change)
    assert_refused(_merge("one/master", "one/slave"), capsys, work, message)


def test_a_clock_offset_no_session_can_have_is_refused(work, capsys):
    log = work / "one" / "slave" / "log.csv"
    header, *rows = log.read_text().splitlines()
    wall = header.split(",").index("t_wall")
    moved = []
    for row in rows:
        cells = row.split(",")
        cells[wall] = repr(float(cells[wall]) + 1.05)  # as if its clock had started 1.05 s early
        moved.append(",".join(cells))
    log.write_text("\n".join([header, *moved]) + "\n")
    assert_refused(_merge("one/master", "one/slave"), capsys, work, "is not one of a session")


def test_a_pair_whose_two_sites_diverged_says_so(work, capsys):
    code, err = run_cli(_merge("both/master", "both/slave"), capsys)
    assert code == 0, err
    summary = load_run(work / "merged").summary
    cause = summary["diverged"]["cause"]
    assert cause.startswith("the master site: runaway kinetic energy")
    assert "; the slave site: runaway kinetic energy" in cause
    assert summary["coordination_error_m"]["max"] > 0.0


def test_nan_rows_of_a_merged_log_leave_the_maxima_of_the_others():
    from teleop.simulation.log_layout import log_layout
    from teleop.simulation.run_log import RunLog
    from teleop.simulation.run_result import RunResult
    from teleop.simulation.summary import summarize

    log = RunLog(log_layout(2, 3, 2))
    for k in range(50):
        row = np.zeros(log.layout.width)
        row[0], row[log.layout.slice("xE")] = k * 1e-3, (0.003 * k, 0.0)
        row[log.layout.slice("tau1")] = np.nan if k == 20 else 0.1  # (a site's NaN row)
        log.append(row)
    row[0], row[log.layout.slice("xE")] = 0.05, np.nan  # the last row: the error NaN too
    log.append(row)
    summary = summarize(RunResult(log, None, 1.0), mode="paper", control_rate_hz=1e3,
                        physics_rate_hz=1e3, settling_time_s=0.0)  # fmt: skip
    assert summary["coordination_error_m"]["max"] == pytest.approx(0.147)  # (was -inf)
    assert summary["max_abs_tau1_Nm"] == pytest.approx(0.1)


@pytest.mark.parametrize("out", ["one/master/merged", "one/slave/sub/merged"])
def test_out_inside_a_site_folder_is_refused(work, capsys, out):
    args = ["merge", "one/master", "one/slave", "--out", out]
    assert_refused(args, capsys, work, "is one of the site folders it merges, or inside one")


def test_a_loop_of_links_or_a_summary_nested_too_deeply_is_refused(work, capsys):
    (work / "a").symlink_to("b")
    (work / "b").symlink_to("a")
    assert_refused(_merge("a", "one/slave"), capsys, work, "a loop of symbolic links")
    (work / "one" / "slave" / "summary.json").write_text("[" * 200_000 + "]" * 200_000)
    assert_refused(_merge("one/master", "one/slave"), capsys, work, "nested too deeply")
