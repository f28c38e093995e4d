"""TDPA on a synthetic delayed teleoperator: two masses, a PD coupling at the slave site, a wall."""

import math

import numpy as np
import pytest

from teleop.errors import ConfigError
from teleop.link import ChannelParams, PacketLayout, simulated_link
from teleop.passivity import (
    AdmittancePassivityController,
    ImpedancePassivityController,
    PassivityObserver,
    TdpaParams,
)

M = 2
DT = 1e-3
STATE = PacketLayout(1, (("x", M), ("v", M), ("E_in", 1)))
FORCE = PacketLayout(2, (("f", M), ("E_in", 1)))
UNCLAMPED = TdpaParams(
    damping_max=math.inf, velocity_min=0.0, force_min=0.0, correction_max=math.inf
)
NO_PC = TdpaParams(damping_max=0.0, correction_max=0.0)


def _simulate(params, delay=0.05, jitter=0.005, loss=0.05, seconds=6.0):
    """Master mass pushed by a hand spring into a stiff wall that the slave meets [SI units]."""
    ch = ChannelParams(delay_s=delay, jitter_s=jitter, loss=loss)
    link = simulated_link(ch, ch, seed=11)
    m1, m2, Kc, Bc, k_wall = 0.5, 1.0, 400.0, 4.0, 2e4
    x1, v1, x2, v2 = (np.zeros(M) for _ in range(4))
    imp, adm = ImpedancePassivityController(params), AdmittancePassivityController(params)
    f_c = np.zeros(M)  # the slave site's force on the (virtual) master, held over a tick
    rows, W_sites = [], 0.0
    for k in range(int(seconds / DT)):
        t = k * DT
        # master site
        rx = link.slave_to_master.receive(t)
        f_rx, E_s = (FORCE.field(rx, "f"), FORCE.field(rx, "E_in")[0]) if rx else (0 * v1, 0.0)
        m_corr = imp.step(v1, f_rx, E_s, DT)
        link.master_to_slave.send(t, STATE.compose(k, t, x=x1, v=v1, E_in=imp.observer.E_in))
        # slave site
        rx = link.master_to_slave.receive(t)
        x_rx, v_rx, E_m = (
            (STATE.field(rx, "x"), STATE.field(rx, "v"), STATE.field(rx, "E_in")[0])
            if rx
            else (0 * x1, 0 * v1, 0.0)
        )
        s_corr = adm.step(v_rx, f_c, E_m, DT)
        W_sites += (-np.dot(m_corr.value, v1) + np.dot(f_c, s_corr.value)) * DT
        f_s = Kc * (adm.position(x_rx) - x2) + Bc * (s_corr.value - v2)
        f_c = -f_s
        link.slave_to_master.send(t, FORCE.compose(k, t, f=f_c, E_in=adm.observer.E_in))
        # plants (semi-implicit Euler); hand: spring to a point beyond the wall
        f_h = 60.0 * (np.array([0.03, 0.01]) * min(t, 1.0) - x1) - 3.0 * v1
        f_wall = -k_wall * np.maximum(x2 - 0.02, 0.0)
        v1 = v1 + DT * (f_h + m_corr.value) / m1
        v2 = v2 + DT * (f_s + f_wall) / m2
        x1, x2 = x1 + DT * v1, x2 + DT * v2
        rows.append((m_corr, s_corr, imp.W, adm.W, W_sites, np.abs(x1).max()))
    return rows, imp, adm


def test_without_a_passivity_controller_the_delayed_link_generates_energy():
    rows, _, _ = _simulate(NO_PC)
    assert min(r[2] for r in rows) < -1e-3 or min(r[3] for r in rows) < -1e-3
    assert all(r[0].dissipated == 0 and r[1].dissipated == 0 for r in rows)


def test_tdpa_keeps_both_ports_passive_and_dissipates_exactly_the_deficit():
    rows, imp, adm = _simulate(UNCLAMPED)
    for m_corr, s_corr, W_m, W_s, _, _ in rows:
        for c in (m_corr, s_corr):
            assert c.dissipated == pytest.approx(max(0.0, -c.W_observed), rel=1e-12, abs=1e-18)
            assert c.W == pytest.approx(c.W_observed + c.dissipated, abs=1e-15)
            assert c.W >= -1e-9
        assert W_m >= -1e-9 and W_s >= -1e-9
    assert imp.E_pc > 0 and adm.E_pc > 0
    assert imp.E_pc == pytest.approx(sum(r[0].dissipated for r in rows), rel=1e-12)


def test_energy_the_sites_put_into_link_and_controllers_stays_non_negative():
    rows, imp, adm = _simulate(UNCLAMPED)
    assert min(r[4] for r in rows) >= -1e-9
    observed = (
        imp.observer.E_in - imp.observer.E_out + adm.observer.E_in - adm.observer.E_out
        + imp.E_pc + adm.E_pc
    )  # fmt: skip
    assert rows[-1][4] == pytest.approx(observed, rel=1e-9, abs=1e-12)


def test_tdpa_stays_bounded_where_the_uncorrected_link_grows():
    free = max(r[5] for r in _simulate(NO_PC, seconds=6.0)[0])
    kept = max(r[5] for r in _simulate(UNCLAMPED, seconds=6.0)[0])
    assert kept < 0.05 and free > 1.0  # m: the uncorrected loop diverges, TDPA holds


def test_a_clamped_damping_dissipates_what_it_can_and_carries_the_rest():
    params = TdpaParams(damping_max=5.0, correction_max=0.01)
    rows, _, _ = _simulate(params)
    carried = 0
    for m_corr, s_corr, *_ in rows:
        for c in (m_corr, s_corr):
            assert 0 <= c.dissipated <= max(0.0, -c.W_observed) * (1 + 1e-12)
            assert c.W == pytest.approx(c.W_observed + c.dissipated, rel=1e-12, abs=1e-15)
            carried += c.W < -1e-12
    assert carried > 0


def test_observer_books_input_and_output_energy_monotonically():
    obs = PassivityObserver()
    powers = np.random.default_rng(0).normal(size=1000)
    history = []
    for p in powers:
        obs.observe(p, DT)
        history.append((obs.E_in, obs.E_out))
    e_in, e_out = np.array(history).T
    assert np.all(np.diff(e_in) >= 0) and np.all(np.diff(e_out) >= 0)
    assert e_in[-1] - e_out[-1] == pytest.approx(powers.sum() * DT, rel=1e-12)


def test_a_lost_energy_value_is_covered_by_the_largest_received():
    imp = ImpedancePassivityController(UNCLAMPED)
    imp.step(np.zeros(M), np.zeros(M), 2.0, DT)
    imp.step(np.zeros(M), np.zeros(M), 1.0, DT)  # an older, late value
    assert imp.E_in_remote == 2.0


def test_admittance_drift_integrates_the_corrections_and_decays_back():
    params = TdpaParams(drift_time_s=0.1, force_min=0.0, correction_max=math.inf)
    adm = AdmittancePassivityController(params)
    # the remote arm moves against the held force: 1 mJ leaves the channel, nothing came in
    c = adm.step(np.array([-1.0, 0.0]), np.array([1.0, 0.0]), 0.0, DT)
    assert c.W_observed == pytest.approx(-1e-3) and c.dissipated == pytest.approx(1e-3)
    np.testing.assert_allclose(c.value, [0.0, 0.0], atol=1e-12)  # the correction stops it
    np.testing.assert_allclose(adm.position(np.zeros(M)), [1e-3, 0.0], rtol=1e-12)
    drift0 = adm.drift.copy()
    for _ in range(1000):
        adm.step(np.zeros(M), np.zeros(M), 1.0, DT)
    np.testing.assert_allclose(adm.drift, drift0 * (1 - DT / 0.1) ** 1000, rtol=1e-9)


def test_bad_tdpa_parameters_name_the_key():
    with pytest.raises(ConfigError, match="damping_max"):
        TdpaParams(damping_max=-1.0)
    with pytest.raises(ConfigError, match="drift_time_s"):
        TdpaParams(drift_time_s=0.0)


def test_the_damping_force_is_clamped_not_the_damping_so_slow_motion_is_covered():
    imp = ImpedancePassivityController(TdpaParams(damping_force_max=1.0))
    v, f_rx = np.array([1e-6, 0.0]), np.array([0.5, 0.0])  # 0.5 N out of the link, at 1 um/s
    c = imp.step(v, f_rx, 0.0, DT)
    assert c.dissipated == pytest.approx(-c.W_observed) and c.W == pytest.approx(0, abs=1e-18)
    np.testing.assert_allclose(c.value, [0.0, 0.0], atol=1e-12)  # just what stops the outflow
    c = imp.step(np.array([1e-6, 0.0]), np.array([2.0, 0.0]), 0.0, DT)
    assert np.linalg.norm(c.value - np.array([2.0, 0.0])) == pytest.approx(1.0)  # the clamp
    assert c.W < 0  # the rest is carried


def test_the_impedance_port_in_one_call_is_the_damped_force_then_its_clipped_joint_torque():
    from teleop.jit.site_kernel import applied_torque

    rng = np.random.default_rng(5)
    params = TdpaParams(damping_max=3.0)
    fused, steps = ImpedancePassivityController(params), ImpedancePassivityController(params)
    for _ in range(200):
        J, xdot, f_rx = rng.normal(size=(2, 3)), 0.2 * rng.normal(size=2), rng.normal(size=2)
        local, limit, E_remote = 0.1 * rng.normal(size=3), np.full(3, 1.0), 1e-3 * rng.uniform()
        tau = np.empty(3)
        f, clipped, power = fused.torque(J, xdot, f_rx, E_remote, 1e-3, local, limit, tau)
        f_ref, tau_ref = steps.force(xdot, f_rx, E_remote, 1e-3), np.empty(3)
        assert (clipped, power) == applied_torque(J, f_ref, local, limit, xdot, tau_ref)
        np.testing.assert_array_equal(f, f_ref)
        np.testing.assert_array_equal(tau, tau_ref)
    assert fused.E_pc == steps.E_pc > 0  # the damping acted, and the books agree
