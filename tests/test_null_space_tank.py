"""The null-space energy tank: eq. (15) kept in steady motion (paper_circle.toml)."""

from __future__ import annotations

import numpy as np
import pytest

from teleop.configs import PairConfig
from teleop.control.null_space_tank import NullSpaceTank
from teleop.errors import ConfigError
from teleop.passivity.energy_tank import TankParams
from teleop.simulation import Scenario

DURATION_S = 80.0  # the 300 s figures are in docs/energy.md; this shows the same trends
#: A budget the run without a tank exceeds within DURATION_S (the shipped one, 1 mJ, at ~150 s).
BUDGET = {
    "null_space.tank_initial_J": 3e-4,
    "null_space.tank_low_J": 3e-5,
    "null_space.tank_band_J": 1e-4,
}


def test_tank_books_the_null_torque_work_and_scales_only_the_gradient():
    tank = NullSpaceTank(TankParams(initial_J=1e-3, low_J=1e-4, band_J=2e-4, max_J=0.1), 1e-3)
    grad, damp, v2 = np.array([1.0, 0.0]), np.array([0.0, -0.5]), np.array([0.1, 0.2])
    assert np.array_equal(tank.scaled(grad.copy(), damp, v2), grad + damp)  # full: s = 1
    tank.book(9e-4 - 1e-5)  # drawn to H_low + 1e-5
    assert tank.level_J == pytest.approx(1e-4 + 1e-5)
    g = grad.copy()
    tau = tank.scaled(g, damp, v2)
    assert 0.0 < tank.scale < 0.01 and np.allclose(g, tank.scale * grad)
    assert np.allclose(tau, tank.scale * grad + damp)  # the damping is never scaled
    tank.book(-5e-4)  # what a damping dissipated fills it
    tank.scaled(grad.copy(), damp, v2)
    assert tank.scale == 1.0
    tank.reset()
    assert tank.level_J == 1e-3 and tank.scale == 1.0


def test_tank_levels_that_do_not_fit_are_refused_with_the_key():
    levels = {"null_space.tank_low_J": 0.05, "null_space.tank_band_J": 0.06}
    with pytest.raises(ConfigError, match="null_space.tank_max_J must be at least") as err:
        PairConfig.load("paper_circle").with_overrides(levels)
    assert "0.11" in str(err.value) and "\n" not in str(err.value)


def _circle(passivity: str):
    config = PairConfig.load("paper_circle").with_overrides(
        BUDGET, duration_s=DURATION_S, **{"null_space.passivity": passivity}
    )
    scenario = Scenario.from_config(config)
    result = scenario.run()
    return result.log, scenario.summary(result)


@pytest.fixture(scope="module")
def runs():
    return {p: _circle(p) for p in ("none", "tank")}


def _second_half_slope(log) -> float:
    t, w = log.column("t"), log.column("W_ctrl")
    half = t >= t[-1] / 2
    return float(np.polyfit(t[half], w[half], 1)[0])


def test_without_the_tank_the_null_space_law_keeps_injecting_energy(runs):
    log, summary = runs["none"]
    slope = _second_half_slope(log)
    print(f"no tank: W_ctrl slope {slope:.3e} J/s over the second half")
    assert slope > 1e-6  # [J/s]; the finding of issue 17 stays visible
    by_term = summary["energy"]["by_term"]
    null = by_term["null_gradient_J"] + by_term["null_damping_J"]
    rest = sum(v for k, v in by_term.items() if not k.startswith("null"))
    assert null > 10 * abs(rest)  # the null-space law is where the energy comes from


def test_with_the_tank_w_ctrl_stays_below_the_budget_and_the_task_holds(runs):
    log, summary = runs["tank"]
    energy = summary["energy"]
    bound = energy["W_ctrl_bound_J"]
    assert bound == pytest.approx(3e-4 + energy["shape_energy_0_J"])
    assert runs["none"][1]["energy"]["W_ctrl_max_J"] > bound + 1e-4  # the tank is needed
    w = log.column("W_ctrl")
    assert np.all(w <= bound + 1e-6)
    assert energy["W_ctrl_over_bound_J"] <= 1e-6
    assert energy["null_tank"]["min_J"] > 0.0 and energy["null_tank"]["min_scale"] < 0.5
    t, q2, xE = log.column("t"), log.block("q2"), log.block("xE")
    late = t >= 5.0
    spread = np.abs(q2[late, 1] - q2[late, 2]).max()
    error = np.linalg.norm(xE[late], axis=1).max()
    print(f"tank: |theta22 - theta23| after 5 s {spread:.3f} rad, xE {1e3 * error:.4f} mm")
    assert error < 1e-3  # [m]
    assert spread < 0.5  # [rad]: the tank trades the secondary task for passivity


def test_without_the_tank_the_secondary_task_holds_closely(runs):
    log, _ = runs["none"]
    t, q2 = log.column("t"), log.block("q2")
    assert np.abs(q2[t >= 5.0, 1] - q2[t >= 5.0, 2]).max() < 0.02  # [rad]


def _omni3_panda_circle(duration_s: float) -> dict:
    """phantom_omni_3dof -> panda (xyz, gravity on), steady circle, joint centering."""
    return {
        "name": "omni3_panda_circle",
        "mode": "consistent",
        "duration_s": duration_s,
        "integrator": "semi_implicit",
        "task": {"axes": "xyz"},
        "master": {"urdf": "phantom_omni_3dof"},
        "slave": {"urdf": "panda"},
        "observer": {"enabled": False},
        "null_space": {"passivity": "tank", "tasks": [{"type": "joint_centering"}]},
        "operator": {"circle": {"radius_m": 0.02, "frequency_hz": 0.2, "ramp_s": 2.0}},
    }


def test_on_a_spatial_pair_the_tank_bounds_w_ctrl_less_gravity_and_the_arm_keeps_centered():
    scenario = Scenario.from_config(PairConfig.from_dict(_omni3_panda_circle(30.0)))
    result = scenario.run()
    energy = scenario.summary(result)["energy"]
    log = result.log
    net = log.column("W_ctrl") - log.column("W_gravity_comp")  # gravity's: the change of E_pot
    assert np.all(net <= energy["W_ctrl_bound_J"] + 1e-6)
    assert energy["W_ctrl_over_bound_J"] <= 1e-6
    t = log.column("t")
    late = t >= 5.0
    error = np.linalg.norm(log.block("xE")[late], axis=1).max()
    excursion = np.abs(log.block("q2")[late] - log.block("q2")[0]).max()
    print(f"omni3 -> panda: xE {1e3 * error:.5f} mm, joints within {excursion:.3f} rad")
    assert error < 1e-3  # [m]
    assert excursion < 0.5  # [rad]: the centering keeps the arm near q2(0)
