"""Each site at its own control rate: a site whose period is several ticks holds its torque."""

import numpy as np
import pytest

from teleop.configs import PairConfig
from teleop.errors import ConfigError
from teleop.simulation import Scenario


def _run(duration=1.0, **link):
    over = {"duration_s": duration, **{f"link.{k}": v for k, v in link.items()}}
    scenario = Scenario.from_config(PairConfig.load("paper_delayed").with_overrides(over))
    result = scenario.run()
    return result, scenario.summary(result)


def _constant_runs(block: np.ndarray) -> np.ndarray:
    """Lengths of the runs of equal rows of a (ticks, n) block."""
    change = np.flatnonzero(np.any(np.diff(block, axis=0) != 0, axis=1)) + 1
    return np.diff(np.concatenate(([0], change, [len(block)])))


@pytest.mark.parametrize("site", ["master", "slave"])
def test_a_site_at_the_runs_own_rate_gives_the_same_run(site):
    a, _ = _run(passivity="tdpa")
    b, _ = _run(passivity="tdpa", **{f"{site}_control_rate_hz": 1000.0})
    np.testing.assert_array_equal(a.log.data, b.log.data)  # NaN columns (no tanks) equal


@pytest.mark.parametrize("controller_site", ["slave", "master"])
def test_a_slower_slave_site_holds_its_torque_and_sends_less(controller_site):
    result, summary = _run(passivity="tdpa", controller_site=controller_site,
                           slave_control_rate_hz=250.0)  # fmt: skip
    tau2, tau1 = result.log.block("tau2")[1:], result.log.block("tau1")[1:]
    runs = _constant_runs(tau2)  # the first run: the torque before the first packet
    assert np.all(runs[1:-1] == 4) and runs[-1] <= 4 and len(runs) > 200  # held 4 ms each
    assert np.median(_constant_runs(tau1)) == 1  # the master acts at every tick
    ticks = len(result.log.block("t"))
    assert summary["link"]["packets"]["sent"] == ticks + (ticks + 3) // 4
    assert summary["diverged"] is None and summary["link"]["W_link_J"]["min"] >= -1e-9


def test_a_slower_master_site_holds_the_hands_force():
    result, summary = _run(passivity="tank", master_control_rate_hz=500.0)
    runs = _constant_runs(result.log.block("tau1")[1:])
    assert np.all(runs[1:-1] == 2) and len(runs) > 400
    assert summary["diverged"] is None and summary["link"]["H_J"]["min"] >= 0


@pytest.mark.parametrize("rate", [300.0, 2000.0])
def test_a_site_rate_that_does_not_divide_the_control_rate_is_refused(rate):
    with pytest.raises(ConfigError, match=r"link\.slave_control_rate_hz = .* must divide"):
        _run(slave_control_rate_hz=rate)


def test_a_slower_master_site_that_runs_the_controller_holds_its_torque():
    result, summary = _run(passivity="tdpa", controller_site="master",
                           master_control_rate_hz=500.0)  # fmt: skip
    assert np.all(_constant_runs(result.log.block("tau1")[1:])[1:-1] == 2)
    assert np.median(_constant_runs(result.log.block("tau2")[1:])) == 1  # the slave acts each tick
    assert summary["diverged"] is None and summary["link"]["W_link_J"]["min"] >= -1e-9


@pytest.mark.parametrize("site", ["master", "slave"])
def test_the_two_process_sites_refuse_a_site_control_rate(site, tmp_path, capsys):
    from teleop.cli.main import main

    out = tmp_path / "run"
    argv = ["site", "slave", "paper_delayed", "--listen", "0", "--out", str(out),
            "--set", f"link.{site}_control_rate_hz=500"]  # fmt: skip
    assert main(argv) == 2
    err = capsys.readouterr().err.strip()
    assert "\n" not in err and f"link.{site}_control_rate_hz = 500" in err and "simulated" in err
    assert not out.exists()


def test_every_divisor_the_refusal_suggests_is_accepted_as_printed():
    from teleop.configs.link_config import LinkConfig
    from teleop.sites.link_from_config import site_periods

    with pytest.raises(ConfigError, match="use one of") as refusal:
        site_periods(LinkConfig(master_control_rate_hz=300.0), 1000.0)
    printed = str(refusal.value).split("use one of ")[1].removesuffix(", ...").split(", ")
    assert printed == ["1000", "500", "333.3333", "250", "200"]
    for n, text in enumerate(printed, start=1):
        assert site_periods(LinkConfig(master_control_rate_hz=float(text)), 1000.0) == (n, 1)
    assert site_periods(LinkConfig(slave_control_rate_hz=1000 / 7 * (1 + 5e-7)), 1e3) == (1, 7)
    with pytest.raises(ConfigError, match="slave_control_rate_hz = 142.857 must divide"):
        site_periods(LinkConfig(slave_control_rate_hz=1000 / 7 * (1 + 2e-6)), 1e3)
