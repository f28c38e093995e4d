"""The [link] table through config, scenario, simulator, log, summary and command line."""

import argparse

import numpy as np
import pytest
from link_helpers import assert_same_figures, summary_figures

from teleop.cli.headline import headline
from teleop.cli.run_command import add_parser, config_from_args
from teleop.configs import PairConfig
from teleop.errors import ConfigError
from teleop.simulation import Scenario


def _paper(**overrides) -> PairConfig:
    return PairConfig.load("paper").with_overrides(overrides)


def test_a_zero_delay_lossless_link_table_gives_the_run_without_it():
    base = _paper(duration_s=2.0)
    reference = Scenario.from_config(base)
    expected = reference.summary(reference.run())
    linked = Scenario.from_config(base.with_overrides({"link.delay_ms": 0.0}))
    result = linked.run()
    got = linked.summary(result)
    assert_same_figures(dict(summary_figures(got)), dict(summary_figures(expected)))
    assert got["link"]["packets"]["lost"] == 0 and got["link"]["packets"]["sent"] == 2 * 2001
    np.testing.assert_allclose(result.log.block("xE_delayed"), result.log.block("xE"), atol=0)


def test_the_log_and_summary_carry_the_link_books():
    config = _paper(duration_s=1.0).with_overrides(
        {"link.delay_ms": [5.0, 8.0], "link.loss": 0.05, "link.passivity": "tank"}
    )
    scenario = Scenario.from_config(config)
    result = scenario.run()
    summary = scenario.summary(result)
    for name in ("W_link", "E_pc", "H_master", "H_slave"):
        assert np.all(np.isfinite(result.log.column(name)))
    assert result.log.block("f1_k").shape == (1001, 2)
    link = summary["link"]
    assert link["passivity"] == "tank" and link["delay_ms"] == [5.0, 8.0]
    assert link["packets"]["lost"] > 0 and link["H_J"]["min"] >= 0
    assert link["W_link_J"]["final"] == result.log.column("W_link")[-1]
    assert set(summary["delayed_coordination_error_m"]) == {"max", "rms", "final", "settled"}
    lines = headline(summary, None).splitlines()
    assert lines[-3].startswith("link tank, delay [5.0, 8.0] ms:") and "lost" in lines[-3]
    assert lines[-2].startswith("link energy: W_link min") and "tanks min" in lines[-2]


@pytest.mark.parametrize(
    "change, key",
    [
        ({"link.loss": 1.5}, "link.loss"),
        ({"link.delay_ms": [1.0]}, "link.delay_ms"),
        ({"link.jitter": "pareto"}, "link.jitter"),
        ({"link.passivity": "wave"}, "link.passivity"),
        ({"link.controller_site": "both"}, "link.controller_site"),
        ({"link.burst_loss": {"enter": 0.1}}, "link.burst_loss"),
    ],
)
def test_bad_link_values_are_one_line_errors_naming_the_key(change, key):
    with pytest.raises(ConfigError, match=key.replace(".", r"\.")) as info:
        _paper().with_overrides(change).model  # noqa: B018
    assert "\n" not in str(info.value)


def _args(*argv):
    parser = argparse.ArgumentParser()
    add_parser(parser.add_subparsers())
    return parser.parse_args(["run", *argv])


def test_command_line_flags_fill_the_link_table():
    config = config_from_args(
        _args(
            "paper", "--delay-ms", "20", "--jitter-ms", "2", "--loss", "0.01", "--passivity", "tdpa"
        )  # fmt: skip
    )
    link = config.model.link
    assert (link.delay_ms, link.jitter_ms, link.loss, link.passivity) == (20.0, 2.0, 0.01, "tdpa")
    assert config_from_args(_args("paper")).model.link is None


def test_paper_delayed_is_unstable_without_passivity_and_kept_by_tdpa_and_tanks():
    runs = {}
    for passivity in ("none", "tdpa", "tank"):
        config = PairConfig.load("paper_delayed").with_overrides(
            {"duration_s": 13.0, "link.passivity": passivity}
        )
        scenario = Scenario.from_config(config)
        result = scenario.run()
        runs[passivity] = (result, scenario.summary(result))
    _, none = runs["none"]
    assert none["link"]["W_link_J"]["min"] < -1.0 or none["diverged"] is not None
    for passivity in ("tdpa", "tank"):
        result, summary = runs[passivity]
        assert result.diverged is None and summary["events"]["saturated_ticks"] == 0
        assert summary["wall_contact_s"] > 1.0
    assert runs["tdpa"][1]["link"]["W_link_J"]["min"] >= -1e-9
    assert runs["tank"][1]["link"]["H_J"]["min"] >= 0
