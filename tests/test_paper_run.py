"""`paper` config, both modes: what Section 5 claims, and the energy balance."""

from __future__ import annotations

import numpy as np
import pytest

from teleop.configs import PairConfig
from teleop.simulation import Scenario


def run_paper(mode: str, **overrides):
    config = PairConfig.load("paper").with_overrides(mode=mode, **overrides)
    scenario = Scenario.from_config(config)
    result = scenario.run()
    return result, scenario.summary(result)


@pytest.fixture(scope="module", params=["paper", "consistent"])
def paper_run(request, pinned_runs):
    """The shipped config as is, in each mode (shared with ``test_pinned_figures.py``)."""
    _, result, summary = pinned_runs.get(f"paper_{request.param}")
    return result, summary


def test_run_completes_without_divergence(paper_run):
    result, summary = paper_run
    assert result.diverged is None
    assert summary["duration_s"] == pytest.approx(30.0)


def test_coordination_error_under_1mm_after_15s(paper_run):
    _, summary = paper_run
    assert summary["coordination_error_m"]["settled"] < 1e-3
    assert summary["coordination_error_m"]["max"] > 0.1  # starts ~107 mm apart (docs/experiment.md)


def test_every_joint_torque_under_the_phantom_limit(paper_run):
    _, summary = paper_run
    assert summary["max_abs_tau1_Nm"] < 2.2
    assert summary["max_abs_tau2_Nm"] < 2.2
    assert summary["events"]["saturated_ticks"] == 0  # the bound is met, not clipped to


def test_joints_stay_inside_the_urdf_limits(paper_run):
    _, summary = paper_run
    assert summary["events"]["joint_limit_excess_rad"] == 0.0


def test_secondary_task_holds_after_5s(paper_run):
    result, _ = paper_run
    t, q2 = result.log.column("t"), result.log.block("q2")
    after = t >= 5.0
    assert np.abs(q2[after, 1] - q2[after, 2]).max() < 0.02


def test_slave_touches_the_wall_and_the_operator_feels_it(paper_run):
    result, summary = paper_run
    assert summary["wall_contact_s"] >= 1.0
    assert summary["max_wall_force_N"] > 0.05
    log = result.log
    contact = np.linalg.norm(log.block("f_e"), axis=1) > 0
    # the wall does negative work on the slave and the human pushes against it
    assert summary["energy"]["W_env_J"] < 0
    # during contact the human's push (and its estimate) carries the wall's force
    tau_h, tau_hat = log.block("tau_h"), log.block("tau_h_hat")
    free = ~contact & (log.column("t") > 5)
    assert np.abs(tau_h[contact]).mean() > 2 * np.abs(tau_h[free]).mean()
    np.testing.assert_allclose(
        tau_hat[contact].mean(0), tau_h[contact].mean(0), atol=0.1 * np.abs(tau_h[contact]).max()
    )


def test_observer_tracks_the_true_human_torque(paper_run):
    result, summary = paper_run
    assert summary["observer_rms_error_Nm"] < 0.1 * np.abs(result.log.block("tau_h")).max()


def test_energy_balance_closes(paper_run):
    _, summary = paper_run
    assert summary["energy"]["balance_residual_rel"] <= 0.002


def test_true_human_torque_switch_bypasses_the_observer():
    config = PairConfig.load("paper").with_overrides(duration_s=0.5)
    config.data["observer"]["enabled"] = False
    result = Scenario.from_config(config).run()
    np.testing.assert_array_equal(result.log.block("tau_h"), result.log.block("tau_h_hat"))


def test_100hz_loop_diverges_and_stops_with_a_cause():
    """docs/sampling.md: T lambda_max(M_E^-1 Kv) near or above 2 at 100 Hz."""
    result, summary = run_paper("paper", duration_s=3.0, control_rate_hz=100.0)
    assert result.diverged is not None
    assert "energy" in result.diverged.cause or "non-finite" in result.diverged.cause
    assert result.log.rows > 0 and summary["diverged"]["time_s"] < 3.0
