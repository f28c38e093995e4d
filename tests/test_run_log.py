"""The streamed run log: chunks on disk, its layout stored with it, damaged files refused."""

from __future__ import annotations

import json

import numpy as np
import pytest

from teleop.errors import TeleopError
from teleop.simulation import LogLayout, RunLog, log_layout


@pytest.fixture
def layout():
    return log_layout(2, 3, 2)


def _filled(layout, rows, seed=0, folder=None):
    rng = np.random.default_rng(seed)
    table = rng.standard_normal((rows, layout.width))
    log = RunLog(layout, folder)
    for row in table:
        log.append(row[:1], row[1:])
    return log, table


def test_layout_names_every_column_once_in_order(layout):
    assert layout.columns[:3] == ["t", "q1_0", "q1_1"]
    assert layout.columns[-5:] == ["E_kin", "E_pot", "W_ctrl", "W_human", "W_env"]
    assert len(set(layout.columns)) == layout.width == 1 + 5 * 2 + 4 * 3 + 3 * 2 + 2 + 8
    assert layout.columns[layout.slice("f_e")] == ["f_e_0", "f_e_1"]


def test_layout_round_trips_through_its_json_file(tmp_path):
    pose = log_layout(6, 7, 6, 3)
    pose.write(tmp_path)
    back = LogLayout.read(tmp_path)
    assert back == pose and back.position_dim == 3 and back.size("xE") == 6
    doc = json.loads((tmp_path / "layout.json").read_text())
    assert {"name": "f_e", "size": 3, "unit": "N"} in doc["groups"]


def test_rows_stream_to_disk_and_memory_holds_one_chunk(layout, tmp_path):
    log, table = _filled(layout, 3 * RunLog.CHUNK_ROWS + 17, folder=tmp_path)
    assert log.rows == len(table) and log.path == tmp_path / "rows.f64"
    assert log.path.stat().st_size == 3 * RunLog.CHUNK_ROWS * layout.width * 8  # full chunks
    np.testing.assert_array_equal(log.data, table)
    np.testing.assert_array_equal(log.last_row(), table[-1])


def test_chunks_cover_the_rows_in_order(layout):
    log, table = _filled(layout, 2500)
    assert log.path is None  # an anonymous temporary file: nothing to clean up
    parts = list(log.chunks(rows=1000))
    assert [p.rows for p in parts] == [1000, 1000, 500]
    np.testing.assert_array_equal(np.vstack([p.data for p in parts]), table)
    np.testing.assert_array_equal(parts[1].block("xE"), table[1000:2000, layout.slice("xE")])
    np.testing.assert_array_equal(parts[2].column("W_env"), table[2000:, -1])


def test_log_round_trips_through_its_run_folder(layout, tmp_path):
    log, table = _filled(layout, 1500)
    csv = log.write(tmp_path)
    assert csv.read_text().splitlines()[0] == ",".join(layout.columns)
    back = RunLog.read(tmp_path)
    assert back.layout == layout
    np.testing.assert_allclose(back.data, table, rtol=1e-9)  # %.10g


def test_csv_is_what_numpy_savetxt_writes(layout, tmp_path):
    log, table = _filled(layout, 1300)
    log.write(tmp_path)
    reference = tmp_path / "reference.csv"
    np.savetxt(
        reference, table, delimiter=",", fmt="%.10g", header=",".join(layout.columns), comments=""
    )
    assert (tmp_path / "log.csv").read_bytes() == reference.read_bytes()


def test_log_without_a_layout_is_refused_in_one_line(layout, tmp_path):
    log, _ = _filled(layout, 3)
    log.write(tmp_path)
    (tmp_path / "layout.json").unlink()
    with pytest.raises(TeleopError, match="holds no layout.json") as error:
        RunLog.read(tmp_path)
    assert "\n" not in str(error.value)


@pytest.mark.parametrize(
    "damage, message",
    [
        (lambda text: text.splitlines()[0] + "\n", "holds no rows"),
        (lambda text: text[: len(text) - 30], "damaged in lines|rows of"),
        (lambda text: text.replace("q1_0", "qq", 1), "header does not match"),
        (lambda text: text + "1,2,3\n", "damaged in lines|rows of"),
    ],
    ids=["header-only", "truncated", "renamed-column", "short-row"],
)
def test_damaged_log_is_refused_in_one_line(layout, tmp_path, damage, message):
    log, _ = _filled(layout, 5)
    csv = log.write(tmp_path)
    csv.write_text(damage(csv.read_text()))
    with pytest.raises(TeleopError, match=message) as error:
        RunLog.read(tmp_path)
    assert "\n" not in str(error.value) and "usecols" not in str(error.value)


def test_layout_of_another_format_is_refused(layout, tmp_path):
    _filled(layout, 2)[0].write(tmp_path)
    (tmp_path / "layout.json").write_text('{"format": "other", "version": 7, "groups": []}')
    with pytest.raises(TeleopError, match="not a teleop-log layout"):
        RunLog.read(tmp_path)


def test_unknown_group_names_the_valid_ones(layout):
    with pytest.raises(TeleopError, match="no group 'x3'.*q1.*f_e"):
        layout.slice("x3")
