"""One sweep point in its folder: a normal run folder, or the cause of its failure."""

import json
import math

from teleop.configs.pair_config import PairConfig
from teleop.simulation.run_folder import load_run
from teleop.simulation.scenario import Scenario
from teleop.sweep.plan import Point
from teleop.sweep.point_run import FAILURE_FILE, run_point
from teleop.sweep.results import point_row


def _config():
    return PairConfig.load("paper").with_overrides(duration_s=0.5, integrator="semi_implicit")


def test_a_point_with_logs_is_a_complete_run_folder_that_teleop_reads_back(tmp_path):
    target = tmp_path / "points" / "0000-abc"
    outcome = run_point(_config().data, "paper", str(target), logs=True)
    assert outcome.failed is None and outcome.diverged is None and outcome.id == "0000-abc"
    run = load_run(target)  # log, layout, summary and config, checked against each other
    assert run.summary["duration_s"] == 0.5 and run.config["integrator"] == "semi_implicit"
    assert sorted(p.name for p in (tmp_path / "points").iterdir()) == ["0000-abc"]  # no staging


def test_a_point_that_raises_is_a_result_with_its_cause_not_an_error(tmp_path, monkeypatch):
    def broken(self, **options):
        raise FloatingPointError("overflow in the plant")

    monkeypatch.setattr(Scenario, "run", broken)
    target = tmp_path / "0001-def"
    outcome = run_point(_config().data, "paper", str(target))
    assert outcome.failed == "FloatingPointError: overflow in the plant"
    failure = json.loads((target / FAILURE_FILE).read_text())
    assert failure["cause"] == outcome.failed and "broken" in failure["traceback"]
    assert PairConfig.load(target / "config.toml").data == _config().data
    point = Point(1, "0001-def", {"null_space.gain": 2.0}, _config())
    row = point_row(point, {"null_space.gain": 2.0}, target)
    assert row["status"] == "failed" and row["cause"] == outcome.failed
    assert row["null_space.gain"] == 2.0 and math.isnan(row["coordination_error_rms_m"])
