import dataclasses

import numpy as np
import pytest

from teleop.errors import ConfigError
from teleop.jit.tank_kernel import torque_gate
from teleop.link import ChannelParams, PacketLayout, simulated_link
from teleop.passivity import EnergyTank, TankInbox, TankParams

DT = 1e-3


def test_scaling_is_zero_at_the_low_level_one_above_the_band_and_continuous():
    p = TankParams(initial_J=0.0, low_J=0.01, band_J=0.02, max_J=1.0)
    levels = np.linspace(0.0, 0.05, 50001)
    s = []
    for h in levels:
        tank = EnergyTank(TankParams(initial_J=h, low_J=p.low_J, band_J=p.band_J, max_J=p.max_J))
        s.append(tank.scaling())
    s = np.array(s)
    assert np.all(s[levels <= 0.01] == 0) and np.all(s[levels >= 0.03] == 1)
    assert np.all(np.diff(s) >= 0)
    step = levels[1] - levels[0]
    assert np.max(np.abs(np.diff(s))) <= 1.5 / p.band_J * step * (1 + 1e-9)  # slope of 3u^2-2u^3
    slope = np.diff(s) / step
    assert np.max(np.abs(np.diff(slope))) < 1e-2 * np.max(slope)  # slope continuous too


def test_predicted_draw_limits_the_scale_to_the_room_above_the_low_level():
    tank = EnergyTank(TankParams(initial_J=0.5, low_J=0.01, band_J=0.02, max_J=1.0))
    assert tank.scaling(predicted_draw_J=0.1) == 1.0
    assert tank.scaling(predicted_draw_J=0.98) == pytest.approx(0.5)


def test_the_budget_vanishes_at_the_low_level_rises_smoothly_and_caps_the_power():
    p = TankParams(initial_J=0.0, low_J=0.01, band_J=0.02, max_J=1.0, drain_time_s=0.2)
    levels = np.linspace(0.0, 0.05, 50001)
    tanks = [EnergyTank(dataclasses.replace(p, initial_J=h)) for h in levels]
    budget = np.array([tank.budget_J(DT) for tank in tanks])
    room = levels - p.low_J
    assert np.all(budget[levels <= p.low_J] == 0) and np.all(np.diff(budget) >= 0)
    above = levels >= p.low_J + p.band_J  # a full budget: the room over dt / T_drain samples
    np.testing.assert_allclose(budget[above], room[above] * DT / p.drain_time_s, rtol=1e-12)
    assert np.all(budget <= np.maximum(room, 0) * DT / p.drain_time_s * (1 + 1e-12))
    slope = np.diff(budget) / (levels[1] - levels[0])
    assert np.max(np.abs(np.diff(slope))) < 1e-2 * np.max(slope)  # continuous with its slope
    # a sample longer than T_drain may spend the whole room
    full = EnergyTank(dataclasses.replace(p, initial_J=0.04))
    assert full.budget_J(1.0) == pytest.approx(0.03)


def _driven_arm(tank, seconds=5.0, seed=0):
    """A 2-joint 'arm' of unit inertias pushed by an aggressive PD to random targets."""
    rng = np.random.default_rng(seed)
    q, v, target = np.zeros(2), np.zeros(2), np.zeros(2)
    levels = []
    for k in range(int(seconds / DT)):
        if k % 300 == 0:
            target = rng.uniform(-1, 1, size=2)
        tau = 400.0 * (target - q) - 2.0 * v
        # the draw of the held torque over the sample, tau^T (v dt + tau dt^2) (unit inertia)
        tau = tank.scaling(predicted_draw_J=float(tau @ (v * DT + tau * DT**2))) * tau
        q_new = q + DT * (v + DT * tau)  # semi-implicit Euler, torque held over the sample
        v = v + DT * tau
        tank.update(tau, q_new - q)
        q = q_new
        levels.append(tank.level)
    return np.array(levels), q


def test_the_tank_never_goes_below_zero_and_starves_the_torque_when_empty():
    tank = EnergyTank(TankParams(initial_J=0.2, low_J=0.01, band_J=0.02, max_J=1.0))
    levels, _ = _driven_arm(tank)
    assert levels.min() >= 0.01 - 1e-12  # the exact prediction keeps it above H_low
    assert levels.min() < 0.03  # it did run low: the PD wants far more than 0.2 J
    assert tank.drawn_J > 0.2 and tank.stored_J > 0


def test_the_gate_keeps_a_driven_arm_above_the_low_level_and_lets_its_brakes_through():
    tank = EnergyTank(TankParams(initial_J=0.2, low_J=0.01, band_J=0.02, max_J=1.0))
    rng = np.random.default_rng(0)
    q, v, target, M = np.zeros(2), np.zeros(2), np.zeros(2), np.eye(2)  # unit inertias
    levels, whole_brakes = [], 0
    for k in range(5000):
        if k % 300 == 0:
            target = rng.uniform(-1, 1, size=2)
        tau = 400.0 * (target - q) - 2.0 * v
        s = torque_gate(M, v, tau, DT, tank.budget_J(DT))
        whole_brakes += s == 1.0 and tau @ v < 0 and tank.level < 0.015
        tau = s * tau
        q_new = q + DT * (v + DT * tau)  # semi-implicit Euler, torque held over the sample
        v = v + DT * tau
        tank.update(tau, q_new - q)
        q = q_new
        levels.append(tank.level)
    assert min(levels) >= 0.01 - 1e-12  # the bound keeps it above H_low
    assert min(levels) < 0.015  # it did run down: the PD wants far more than 0.2 J
    assert whole_brakes > 0  # at an empty tank, braking still went through whole
    assert tank.stored_J > 0.005  # the brakes harvested, and that paid for more pushing


def test_the_books_close_after_every_operation():
    tank = EnergyTank(TankParams(initial_J=0.3, max_J=0.5))
    inbox = TankInbox(tank)
    rng = np.random.default_rng(2)
    for seq in range(2000):
        op = rng.integers(4)
        if op == 0:
            tank.update(rng.normal(size=3), rng.normal(size=3) * 1e-2)
        elif op == 1:
            tank.add(rng.normal() * 0.05)
        elif op == 2:
            tank.withdraw_transfer()
        else:
            inbox.accept(seq, abs(rng.normal()) * 0.05)
        assert tank.balance_J() == pytest.approx(tank.level, abs=1e-12)
        assert tank.level <= 0.5
    assert tank.overflow_J > 0


def test_update_books_the_work_of_the_held_torque():
    tank = EnergyTank(TankParams(initial_J=0.5, max_J=1.0))
    work = tank.update(np.array([2.0, -1.0]), np.array([0.01, 0.03]))
    assert work == pytest.approx(-0.01)
    assert tank.level == pytest.approx(0.51) and tank.stored_J == pytest.approx(0.01)


def test_inbox_rejects_duplicates_and_invalid_packets_and_credits_a_late_one_once():
    tank = EnergyTank(TankParams(initial_J=0.0))
    inbox = TankInbox(tank)
    assert inbox.accept(3, 0.01)
    assert not inbox.accept(3, 0.01)  # the held newest packet, read again
    assert inbox.accept(2, 0.005) and not inbox.accept(2, 0.005)  # a late one, once
    assert not inbox.accept(4, -1.0) and not inbox.accept(5, float("nan"))
    assert inbox.accept(6, 0.02)
    assert tank.level == pytest.approx(0.035) and inbox.rejected == 4


ENERGY = PacketLayout(5, (("energy", 1),))


def test_energy_crossing_a_lossy_link_is_conserved_except_what_is_lost():
    ch = ChannelParams(delay_s=0.02, jitter_s=0.01, loss=0.1, burst_enter=0.01, burst_leave=0.3)
    link = simulated_link(ch, ch, seed=5)
    params = TankParams(initial_J=0.5, desired_J=0.1, max_J=2.0, transfer_fraction=0.05)
    a, b = EnergyTank(params), EnergyTank(params)
    inbox_a, inbox_b = TankInbox(a), TankInbox(b)
    carried = {"ab": {}, "ba": {}}
    rng = np.random.default_rng(9)
    for k in range(4000):
        t = k * DT
        a.add(rng.normal() * 1e-3)  # each site's arm stores and draws a little
        b.add(rng.normal() * 1e-3)
        for tank, channel, book in (
            (a, link.master_to_slave, "ab"),
            (b, link.slave_to_master, "ba"),
        ):
            if channel.ready(t):
                e = tank.withdraw_transfer()
                carried[book][k] = e
                channel.send(t, ENERGY.compose(k, t, energy=e))
        for inbox, channel in ((inbox_b, link.master_to_slave), (inbox_a, link.slave_to_master)):
            p = channel.receive(t)
            if p is not None:
                inbox.accept(p.seq, ENERGY.field(p, "energy")[0])
        assert a.level >= 0 and b.level >= 0
    credited = b.received_J + a.received_J
    sent = a.sent_J + b.sent_J
    assert sent == pytest.approx(sum(carried["ab"].values()) + sum(carried["ba"].values()))
    assert 0 < sent - credited < sent  # some energy lost on the way, most arrived
    total = a.level + b.level
    expected = (
        2 * params.initial_J + a.stored_J + b.stored_J - a.drawn_J - b.drawn_J
        - a.overflow_J - b.overflow_J - (sent - credited)
    )  # fmt: skip
    assert total == pytest.approx(expected, abs=1e-12)
    assert link.master_to_slave.lost > 0 and inbox_b.rejected > 0


@pytest.mark.parametrize(
    "kw, key",
    [
        ({"low_J": -1.0}, "low_J"),
        ({"initial_J": float("inf")}, "initial_J"),
        ({"low_J": 0.9, "band_J": 0.2, "max_J": 1.0}, "max_J"),
        ({"transfer_fraction": 1.5}, "transfer_fraction"),
        ({"drain_time_s": 0.0}, "drain_time_s"),
    ],
)
def test_bad_tank_parameters_name_the_key(kw, key):
    with pytest.raises(ConfigError, match=key):
        TankParams(**kw)
