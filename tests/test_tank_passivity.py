"""The link's energy-tank layer: the compiled gate and a delayed run with it (docs/delay.md)."""

import numpy as np
import pytest

from teleop.configs import PairConfig
from teleop.errors import TeleopError
from teleop.jit.tank_kernel import draw_terms, force_gate, largest_scale, torque_gate
from teleop.passivity.energy_tank import TankParams
from teleop.robot.loading import load_robot
from teleop.simulation import Scenario
from teleop.sites.tank_passivity import TankMaster, TankSlave

DT = 1e-3


def _spd(rng, n: int) -> np.ndarray:
    a = rng.standard_normal((n, n))
    return a @ a.T + 0.1 * np.eye(n)


def test_draw_terms_are_the_held_torques_power_and_twice_its_own_acceleration_term():
    rng = np.random.default_rng(0)
    for n in (1, 2, 3, 6, 7):
        M, v, tau = _spd(rng, n), rng.standard_normal(n), rng.standard_normal(n)
        a, b = draw_terms(M, v, tau, DT)
        assert a == pytest.approx(tau @ v * DT, rel=1e-12)
        assert b == pytest.approx(tau @ np.linalg.solve(M, tau) * DT**2, rel=1e-9)


def test_a_force_is_gated_as_its_joint_torque():
    rng = np.random.default_rng(1)
    for m, n in ((2, 2), (3, 3), (3, 7)):
        M, J, v = _spd(rng, n), rng.standard_normal((m, n)), rng.standard_normal(n)
        f = rng.standard_normal(m)
        for budget in (0.0, 1e-4, 1.0):
            expected = torque_gate(M, v, J.T @ f, DT, budget)
            assert force_gate(M, J, v, f, DT, budget) == pytest.approx(expected, rel=1e-12)


def test_the_gate_is_the_largest_scale_whose_draw_bound_fits_the_budget():
    rng = np.random.default_rng(2)
    s = np.linspace(0.0, 1.0, 200001)
    for _ in range(300):
        a, b = rng.normal() * 1e-3, abs(rng.normal()) * 1e-3
        budget = abs(rng.normal()) * 1e-3 * rng.integers(2)  # half of them at an empty tank
        gate = largest_scale(a, b, budget)
        fits = s * a + s * s * b <= budget
        # the fitting scales are one interval [0, gate] (the bound is convex, 0 at s = 0)
        assert 0.0 <= gate <= 1.0
        assert fits[s <= gate - 1e-9].all() and not fits[s > gate + 1e-5].any()
        assert gate * a + gate * gate * b <= budget + 1e-15
    assert largest_scale(float("nan"), 1.0, 1.0) == 0.0


def test_braking_or_a_torque_within_the_budget_is_applied_whole():
    M, v = np.diag([2.0, 0.5]), np.array([0.3, -0.2])
    braking = -np.array([1.0, -1.0]) * 1e-3  # tau . v < 0 and small: it slows the arm down
    assert torque_gate(M, v, braking, DT, 0.0) == 1.0  # even from an empty tank
    pushing = -braking
    a, b = draw_terms(M, v, pushing, DT)
    assert torque_gate(M, v, pushing, DT, a + b) == 1.0
    assert torque_gate(M, v, pushing, DT, 0.5 * (a + b)) < 1.0
    assert torque_gate(M, v, pushing, DT, 0.0) == 0.0


def test_at_an_empty_tank_a_strong_brake_just_stops_the_free_arm_within_the_sample():
    m, v, tau = 0.05, 0.2, -30.0  # [kg], [m/s], [N]: would reverse the mass within 1 ms
    s = torque_gate(np.array([[m]]), np.array([v]), np.array([tau]), DT, 0.0)
    assert 0 < s < 1
    assert v + s * tau / m * DT == pytest.approx(0.0, abs=1e-12)  # stopped, not reversed


def test_the_layers_pass_a_payable_force_book_the_work_and_gate_at_an_empty_tank():
    robot = load_robot("phantom_omni_2dof", None, "xy", gravity=False)
    q = np.array([0.26, -0.37])
    f = np.array([0.05, -0.02])
    tau = robot.update(q, np.zeros(2)).J.T @ f
    along = 0.5 * tau / np.linalg.norm(tau)  # [rad/s]
    pushed = robot.update(q, along)  # moving along the force's torque: it draws
    braked = robot.update(q, -along)  # moving against it, too fast to be reversed: it harvests
    master, slave = TankMaster(), TankSlave()
    q0, q1 = np.zeros(2), np.array([0.01, 0.0])  # joint coordinates at two ticks [rad]
    zeros, local, limit = np.zeros(2), np.array([0.01, 1.0]), np.full(2, np.inf)

    def applied(state, seq, energy, angles, offset=zeros):
        tau_out = np.empty(2)
        f_out, _, _ = master.applied(state, f, energy, seq, angles, offset, limit, DT, tau_out)
        return f_out, tau_out

    f_out, tau_out = applied(pushed, -1, 0.0, q0, local)
    np.testing.assert_array_equal(f_out, f)  # a filled tank: untouched
    np.testing.assert_allclose(tau_out, tau + local, rtol=1e-12)
    level = master.level
    applied(pushed, 0, 1e-4, q1)  # credit 0.1 mJ; book J^T f's work from q0 to q1, not local's
    assert master.level == pytest.approx(level + 1e-4 - tau @ (q1 - q0), rel=1e-12)
    assert slave.gated(pushed, tau, zeros, q0, DT) is tau  # its first tick: no work
    for layer in (master, slave):
        layer.tank.add(-(layer.level - layer.tank.params.low_J))  # down to H_low
    assert np.all(applied(pushed, 1, 0.0, q1)[0] == 0.0)  # still at q1: no work
    assert np.all(slave.gated(pushed, tau, zeros, q0, DT) == 0.0)
    np.testing.assert_array_equal(applied(braked, 2, 0.0, q1)[0], f)
    assert slave.gated(braked, tau, zeros, q0, DT) is tau


def _press(passivity: str, **changes):
    """paper_delayed (2 x 8 ms) through the press (contact from about 11.5 s), semi-implicit."""
    overrides = {"duration_s": 16.0, "integrator": "semi_implicit", "link.passivity": passivity}
    config = PairConfig.load("paper_delayed").with_overrides({**overrides, **changes})
    scenario = Scenario.from_config(config)
    result = scenario.run()
    return result, scenario.summary(result)


def _felt_force(result) -> float:
    """Median |f1| the hand feels while the slave touches the wall [N]."""
    log = result.log
    contact = np.linalg.norm(log.block("f_e"), axis=1) > 0
    return float(np.median(np.linalg.norm(log.block("f1_k"), axis=1)[contact]))


@pytest.fixture(scope="module")
def press_runs():
    return {p: _press(p) for p in ("tdpa", "tank")}


def test_the_hand_feels_the_wall_through_the_tanks_as_through_tdpa(press_runs):
    tank, tdpa = _felt_force(press_runs["tank"][0]), _felt_force(press_runs["tdpa"][0])
    assert tdpa > 0.1  # the wall pushes back with about 0.17 N
    assert tank >= 0.8 * tdpa


def test_the_tanks_keep_the_press_passive_and_its_error_small(press_runs):
    result, summary = press_runs["tank"]
    link = summary["link"]
    assert result.diverged is None and summary["events"]["saturated_ticks"] == 0
    assert link["H_J"]["min"] >= 0 and summary["wall_contact_s"] > 3.0
    assert summary["energy"]["balance_residual_rel"] < 1e-4
    assert summary["coordination_error_m"]["settled"] < 1e-3  # 0.07 mm measured (tdpa 0.19)


def test_at_100_hz_the_gate_keeps_both_tanks_above_empty():
    # the free arm's exact second-order term lets the master's tank fall below zero here
    config = PairConfig.load("paper").with_overrides(
        {"duration_s": 3.0, "control_rate_hz": 100.0, "link.passivity": "tank"}
    )
    scenario = Scenario.from_config(config)
    result = scenario.run()
    summary = scenario.summary(result)
    assert result.diverged is None and summary["events"]["saturated_ticks"] == 0
    assert summary["link"]["H_J"]["min"] >= 0


def test_the_fused_tick_is_the_inbox_the_books_and_the_gate_one_after_the_other():
    from teleop.jit.tank_kernel import gated_force_torque, gated_torque
    from teleop.passivity.energy_tank import EnergyTank, TankInbox, TankParams

    rng = np.random.default_rng(11)
    params = TankParams(initial_J=0.003, low_J=0.0005, band_J=0.001)
    fused, steps = EnergyTank(params), EnergyTank(params)
    inbox = TankInbox(steps)
    for k in range(300):
        n, m = 3, 2
        A = rng.normal(size=(n, n))
        M, J, v = A @ A.T + 0.1 * np.eye(n), rng.normal(size=(m, n)), rng.normal(size=n)
        f, energy = rng.normal(size=m), abs(rng.normal()) * 1e-4
        seq = k if k % 3 else k - 2  # some packets held or late
        (tau_prev, offset), scale = 1e-2 * rng.normal(size=(2, n)), rng.uniform()
        q, q_prev = rng.normal(size=n), rng.normal(size=n)
        work = 0.0  # scale (tau_prev - offset)^T (q - q_prev), summed in the kernel's order
        for h, o, a, b in zip(tau_prev, offset, q, q_prev, strict=True):
            d = a - b  # a step beyond pi is a continuous joint's: the short way round
            work += (h - o) * (d if -np.pi <= d < np.pi else (d + np.pi) % (2 * np.pi) - np.pi)
        work *= scale
        held = np.concatenate(([1.0, scale], tau_prev, offset, q_prev))
        local, limit = rng.normal(size=n), np.full(n, 0.5)
        tau_out, f_out = np.empty(n), np.empty(m)
        gated_force_torque(fused.books, fused.parameters, held, seq, energy, q, M, J, v, J @ v,
                           f, local, limit, DT, tau_out, f_out)  # fmt: skip
        if seq >= 0:  # the site's rule: no packet yet, nothing to credit
            inbox.accept(seq, energy)
        steps.add(-work)
        s = force_gate(M, J, v, f, DT, steps.budget_J(DT))
        np.testing.assert_array_equal(f_out, s * f)
        np.testing.assert_allclose(tau_out, np.clip(J.T @ (s * f) + local, -0.5, 0.5), atol=1e-15)
        np.testing.assert_array_equal(held, np.concatenate(([1.0, 1.0], tau_out, local, q)))
        held = np.concatenate(([1.0, scale], tau_prev, offset, q_prev))
        tau, g = rng.normal(size=n), rng.normal(size=n)
        s = gated_torque(fused.books, fused.parameters, held, seq + 1, energy, q, M, v, tau, g,
                         DT, tau_out)  # fmt: skip
        if seq + 1 >= 0:
            inbox.accept(seq + 1, energy)
        steps.add(-work)
        assert s == torque_gate(M, v, tau - g, DT, steps.budget_J(DT))
        np.testing.assert_array_equal(tau_out, tau if s == 1.0 else s * (tau - g) + g)
        np.testing.assert_array_equal(held, np.concatenate(([1.0, s], tau, g, q)))
        np.testing.assert_array_equal(fused.books, steps.books)
    assert 0 < inbox.rejected < 300


def test_a_continuous_joint_crossing_the_cut_draws_the_work_of_its_short_step():
    state = load_robot("phantom_omni_2dof", None, "xy", gravity=False).update(
        np.array([0.26, -0.37]), np.zeros(2)
    )
    tau, zeros = np.array([2.0, 0.0]), np.zeros(2)  # [N m]
    for step in (0.02, -0.02):  # [rad], across +pi and across -pi
        before = np.array([np.pi - 0.01 if step > 0 else -np.pi + 0.01, 0.0])
        after = np.array([before[0] + step - np.sign(step) * 2 * np.pi, 0.0])  # in (-pi, pi]
        slave = TankSlave(TankParams(initial_J=0.03))
        held = slave.gated(state, tau, zeros, before, DT)  # the torque held from here
        level = slave.level
        slave.gated(state, tau, zeros, after, DT)
        assert slave.level == pytest.approx(level - held[0] * step, rel=1e-9)
        assert abs(held[0] * step) > 1e-3  # [J]: 2 pi the other way would be 300 times more


def test_a_tank_layer_refuses_another_arm_before_a_reset():
    state = load_robot("phantom_omni_2dof", None, "xy", gravity=False).update(
        np.array([0.26, -0.37]), np.zeros(2)
    )
    slave, tau = TankSlave(), np.array([0.01, 0.0])
    slave.gated(state, tau, np.zeros(2), np.zeros(2), DT)
    with pytest.raises(TeleopError, match="holds the torque of 2 joints, got 3"):
        slave.gated(state, np.zeros(3), np.zeros(3), np.zeros(3), DT)
    slave.reset()
    assert slave.gated(state, tau, np.zeros(2), np.zeros(2), DT) is tau
