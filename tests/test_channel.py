"""Channel model against its parameters (to sampling error: 4-sigma bounds)."""

import math

import numpy as np
import pytest

from teleop.errors import ConfigError
from teleop.link import ChannelParams, Packet, SimulatedChannel, simulated_link
from teleop.link.simulated_channel import DRAW_BLOCK

N = 20000
EMPTY = np.zeros(0)


def _channel(seed=1, **kw):
    return SimulatedChannel(ChannelParams(**kw), np.random.default_rng(seed))


def _delays(channel, n=N):
    """Each packet sent alone, so its arrival time is observable [s]."""
    out = np.empty(n)
    for k in range(n):
        t = 10.0 * k
        channel.send(t, Packet(k, t, EMPTY))
        arrival = channel.next_arrival()
        out[k] = arrival - t
        assert channel.receive(arrival).seq == k
    return out


# kurtosis of the jitter distributions (sets the sampling error of the sample std)
KURTOSIS = {"uniform": 1.8, "normal": 3.0, "exponential": 9.0}


@pytest.mark.parametrize("kind", sorted(KURTOSIS))
def test_delay_mean_and_std_match_the_parameters(kind):
    delay, jitter = 0.05, 0.01
    d = _delays(_channel(delay_s=delay, jitter_s=jitter, jitter=kind))
    assert abs(d.mean() - delay) < 4 * jitter / math.sqrt(N)
    se_std = jitter * math.sqrt((KURTOSIS[kind] - 1) / (4 * N))
    assert abs(d.std() - jitter) < 4 * se_std
    assert d.min() >= 0


def test_jitter_distributions_have_their_own_shape():
    delay, jitter = 0.05, 0.01
    u = _delays(_channel(delay_s=delay, jitter_s=jitter, jitter="uniform"))
    e = _delays(_channel(delay_s=delay, jitter_s=jitter, jitter="exponential"))
    half_width = math.sqrt(3) * jitter
    assert u.min() >= delay - half_width and u.max() <= delay + half_width
    assert e.min() >= delay - jitter - 1e-12  # shifted exponential: a floor, a long tail
    assert e.max() > delay + 4 * jitter


def test_constant_delay_without_jitter_is_exact():
    d = _delays(_channel(delay_s=0.123), n=200)
    np.testing.assert_allclose(d, 0.123, rtol=0, atol=1e-9)


def _loss_sequence(channel, n):
    """Whether each of n packets (zero delay) was lost."""
    lost = np.empty(n, dtype=bool)
    for k in range(n):
        before = channel.lost
        channel.send(k * 1e-3, Packet(k, k * 1e-3, EMPTY))
        lost[k] = channel.lost > before
        received = channel.receive(k * 1e-3)
        assert lost[k] or received.seq == k
    return lost


def test_independent_loss_rate_matches_the_parameter():
    p = 0.05
    lost = _loss_sequence(_channel(loss=p), N)
    assert abs(lost.mean() - p) < 4 * math.sqrt(p * (1 - p) / N)


def _bursts(lost):
    """Lengths of the runs of consecutive lost packets."""
    edges = np.diff(np.concatenate([[0], lost.astype(int), [0]]))
    return np.flatnonzero(edges == -1) - np.flatnonzero(edges == 1)


def test_gilbert_elliott_bursts_and_stationary_loss_match_the_chain():
    enter, leave, n = 0.02, 0.25, 100000
    lost = _loss_sequence(_channel(burst_enter=enter, burst_leave=leave), n)
    pi = enter / (enter + leave)
    lam = 1 - enter - leave  # lag-1 correlation of the two-state chain
    se_rate = math.sqrt(pi * (1 - pi) / n * (1 + lam) / (1 - lam))
    assert abs(lost.mean() - pi) < 4 * se_rate
    bursts = _bursts(lost)
    se_mean = math.sqrt(1 - leave) / leave / math.sqrt(len(bursts))
    assert abs(bursts.mean() - 1 / leave) < 4 * se_mean
    p1 = np.mean(bursts == 1)  # geometric: P(length 1) = leave
    assert abs(p1 - leave) < 4 * math.sqrt(leave * (1 - leave) / len(bursts))


def test_independent_loss_has_no_bursts_to_speak_of():
    lost = _loss_sequence(_channel(loss=0.05), N)
    assert abs(_bursts(lost).mean() - 1 / 0.95) < 0.05


def _reference_arrivals(seed, n, dt, delay, jitter):
    """Arrival times from the documented draw order: per block of DRAW_BLOCK packets, two
    uniforms per packet, then one jitter uniform per packet."""
    rng = np.random.default_rng(seed)
    e = np.empty(0)
    while len(e) < n:
        rng.random((DRAW_BLOCK, 2))
        e = np.concatenate((e, math.sqrt(3) * jitter * (2 * rng.random(DRAW_BLOCK) - 1)))
    return np.array([k * dt + max(0.0, delay + e[k]) for k in range(n)])


def test_reordered_packets_are_dropped_and_the_newest_kept():
    n, dt, delay, jitter = 5000, 1e-3, 0.02, 0.01
    ch = _channel(seed=7, delay_s=delay, jitter_s=jitter)
    arrival = _reference_arrivals(7, n, dt, delay, jitter)
    newest = []
    for k in range(n + 100):
        t = k * dt
        if k < n:
            ch.send(t, Packet(k, t, EMPTY))
        p = ch.receive(t)
        newest.append(-1 if p is None else p.seq)
        arrived = np.flatnonzero(arrival <= t + 1e-9)
        assert newest[-1] == (arrived.max() if len(arrived) else -1)
    assert np.all(np.diff(newest) >= 0)
    later_newer = [np.any(arrival[k + 1 :] < arrival[k]) for k in range(n)]
    assert ch.late_dropped == sum(later_newer) > 0
    assert ch.delivered + ch.late_dropped == ch.sent == n


def _run(link, n=3000):
    out = []
    for k in range(n):
        t = k * 1e-3
        link.master_to_slave.send(t, Packet(k, t, np.array([k])))
        link.slave_to_master.send(t, Packet(k, t, np.array([-k])))
        a, b = link.master_to_slave.receive(t), link.slave_to_master.receive(t)
        out.append((a and a.seq, b and b.seq))
    return out, link.master_to_slave.stats(), link.slave_to_master.stats()


def test_same_seed_same_run_and_another_seed_another():
    p = ChannelParams(delay_s=0.01, jitter_s=0.005, jitter="normal", loss=0.05, burst_enter=0.01)
    a = _run(simulated_link(p, p, seed=3))
    assert a == _run(simulated_link(p, p, seed=3))
    assert a != _run(simulated_link(p, p, seed=4))
    assert a[1] != a[2]  # the two directions draw from their own generators


def test_zero_delay_lossless_link_at_the_control_rate_delivers_every_packet_at_its_tick():
    p = ChannelParams(rate_hz=1000.0)
    assert p.ideal
    link = simulated_link(p, p, seed=0)
    for k in range(20000):
        t = k * 1e-3
        sent = Packet(k, t, np.array([float(k)]))
        assert link.master_to_slave.send(t, sent)
        assert link.master_to_slave.receive(t) is sent
    assert link.master_to_slave.stats() == (20000, 0, 0, 20000)


def test_packet_rate_below_the_control_rate_sends_every_kth_tick_and_holds():
    ch = _channel(rate_hz=250.0)
    went = []
    for k in range(1000):
        t = k * 1e-3
        went.append(ch.send(t, Packet(k, t, EMPTY)))
        assert ch.receive(t).seq == k - k % 4
    assert np.flatnonzero(went).tolist() == list(range(0, 1000, 4))
    assert ch.sent == 250


@pytest.mark.parametrize(
    "kw, key",
    [
        ({"delay_s": -1.0}, "delay_s"),
        ({"jitter_s": float("nan")}, "jitter_s"),
        ({"jitter": "pareto"}, "'uniform', 'normal', 'exponential'"),
        ({"loss": 1.0}, "loss"),
        ({"burst_leave": 0.0}, "burst_leave"),
        ({"rate_hz": 0.0}, "rate_hz"),
    ],
)
def test_bad_channel_parameters_name_the_key(kw, key):
    with pytest.raises(ConfigError, match=key):
        _channel(**kw)


def test_a_block_of_packet_fates_is_the_gilbert_elliott_chain_stepped_packet_by_packet():
    from teleop.jit.channel_kernel import LOST, block_delays

    rng = np.random.default_rng(3)
    params = ChannelParams(delay_s=0.01, jitter_s=0.004, loss=0.1, burst_enter=0.05,
                           burst_leave=0.3)  # fmt: skip
    draws = np.vstack((rng.random((2, 500)), rng.standard_normal(500)))
    for bad0 in (False, True):
        delays, bad_end = block_delays(draws, params, bad0)
        bad, expected = bad0, []
        for u_loss, u_state, e in draws.T:
            bad = u_state >= params.burst_leave if bad else u_state < params.burst_enter
            lost = bad or u_loss < params.loss
            expected.append(LOST if lost else max(0.0, params.delay_s + params.jitter_s * e))
        np.testing.assert_array_equal(delays, expected)
        assert bad_end == bad
        assert 0.1 < np.mean(delays == LOST) < 0.5  # both kinds of loss occur


def test_an_unpaced_packet_goes_out_at_once_and_leaves_the_packet_rate_alone():
    ch = SimulatedChannel(ChannelParams(rate_hz=250.0), np.random.default_rng(0))
    for k in range(3):
        assert ch.send(0.0, Packet(k, 0.0, np.zeros(1)), paced=False)  # hellos while waiting
    assert ch.send(0.0, Packet(3, 0.0, np.zeros(1)))  # the run's first packet: slot 0 is free
    assert not ch.send(0.001, Packet(4, 0.001, np.zeros(1)))
    assert ch.stats().sent == 4
