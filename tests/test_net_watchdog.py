"""Watchdog (docs/network.md, section 4): link states, firing, the master's feedback gain."""

import numpy as np

from teleop.net.watchdog import CONNECTING, DEGRADED, LOST, UP, Watchdog, WatchdogParams


def test_the_watchdog_walks_through_its_states_and_fires_once_per_loss():
    w = Watchdog(WatchdogParams(watchdog_s=0.05, degraded_s=0.01, fade_s=0.02))
    assert w.update(0.0, None) == CONNECTING
    assert w.update(0.005, 0.0) == UP
    assert w.update(0.03, 0.0) == DEGRADED
    assert w.update(0.0501, 0.0) == LOST and w.fired == 1
    assert w.update(0.06, 0.0) == LOST and w.fired == 1
    assert w.update(0.07, 0.07) == UP
    assert w.update(0.2, 0.07) == LOST and w.fired == 2
    assert abs(w.first_fire_s - 0.0501) < 1e-12


def test_the_feedback_gain_fades_to_zero_within_the_fade_time_and_back():
    p = WatchdogParams(watchdog_s=0.05, fade_s=0.02)
    w = Watchdog(p)
    t = np.arange(0.0, 0.2, 1e-3)
    gains = []
    for now in t:
        last = now if now < 0.05 else 0.05  # packets every tick until 0.05 s
        if now >= 0.16:
            last = now  # back at 0.16 s
        w.update(now, last)
        gains.append(w.gain)
    gains = np.array(gains)
    fire = 0.05 + p.watchdog_s
    assert np.all(gains[t <= fire] == 1.0)
    assert np.all(gains[(t >= fire + p.fade_s + 1e-3) & (t < 0.16)] == 0.0)
    assert np.all(np.diff(gains) >= -1e-3 / p.fade_s - 1e-12)  # linear, no jump
    assert gains[-1] == 1.0 and np.all(gains[(t > 0.16) & (t < 0.16 + p.fade_s - 2e-3)] < 1.0)


def test_a_peer_lost_for_the_peer_timeout_is_gone():
    w = Watchdog(WatchdogParams(watchdog_s=0.05, peer_timeout_s=1.0))
    w.update(0.0, 0.0)
    w.update(0.06, 0.0)
    assert not w.gone(1.0)
    assert w.gone(1.07)
