"""Hostile datagrams against two site processes on loopback (issue 26, docs/network.md §9).

Every process is started on 127.0.0.1 and killed by its PID on the way out; every wait is
bounded; the attacker is a thread of this process (tests/hostile_helpers.py) that stops at
a deadline and is joined. What must hold: a forged, tampered, replayed, foreign or absurd
packet never changes what the slave does (the run ends as the clean run does: the merged
coordination error within the 0.5 mm of tests/test_net_sites.py, exit 0), and each is
counted by its reason; a stranger's first packets take no slot; a restarted master starts
a new session that the slave accepts, and forged packets do not keep its watchdog up.
"""

import os
import socket
import struct
import threading
import time
from dataclasses import replace

import numpy as np
import pytest
from hostile_helpers import LAST_SEQ, Relay
from net_helpers import CONNECT, PRIORITY, STARTUP_S, STEADY, SiteProcess, site_log, summary

from teleop.cli.main import main
from teleop.configs import PairConfig
from teleop.link.auth import LinkKeys
from teleop.link.packet import HEADER, Packet
from teleop.link.session import MasterSession
from teleop.net.watchdog import LOST, UP
from teleop.simulation import Scenario
from teleop.sites.layouts import StateMessage, state_codec

RUN_S = 5.0


def _key(tmp_path) -> tuple[bytes, list[str]]:
    """A key file in tmp_path: its secret and the flags that give it."""
    path = tmp_path / "link.key"
    path.write_bytes(os.urandom(32))
    path.chmod(0o600)
    return path.read_bytes(), ["--key-file", str(path)]


def _refused(folder) -> dict:
    """The reasons a site refused datagrams for, with their counts (the others are 0)."""
    return {reason: n for reason, n in summary(folder)["rejected"].items() if n}


def _like_the_simulated_run(tmp_path) -> None:
    """The merged run's coordination error is the simulated run's, to 0.5 mm."""
    folders = [str(tmp_path / "master"), str(tmp_path / "slave")]
    assert main(["merge", *folders, "--out", str(tmp_path / "merged"), "--no-plots"]) == 0
    got = summary(tmp_path / "merged")["coordination_error_m"]
    config = PairConfig.load("paper").with_overrides(duration_s=RUN_S, settling_time_s=4.0)
    ref = Scenario.from_config(config)
    expected = ref.summary(ref.run())["coordination_error_m"]
    for key in ("settled", "final"):
        assert abs(got[key] - expected[key]) < 0.5e-3, (key, got, expected)


@pytest.mark.parametrize("keyed", [True, False], ids=["key", "no-key"])
def test_forged_and_tampered_datagrams_change_nothing_and_are_counted(tmp_path, keyed):
    secret, key = _key(tmp_path) if keyed else (None, [])
    settle = ["--set", "settling_time_s=4.0", "--watchdog-ms", "500"]
    common = ["--duration", str(RUN_S), *PRIORITY, *CONNECT, *STEADY, *settle, *key]
    slave = SiteProcess(["slave", "paper", "--listen", "0", "--out", str(tmp_path / "slave"),
                         *common], tmp_path)  # fmt: skip
    master = None
    try:
        with Relay(slave.port(), secret, STARTUP_S + RUN_S + 90) as relay:
            peer = ["--peer", f"127.0.0.1:{relay.port}"]
            out = ["--out", str(tmp_path / "master")]
            master = SiteProcess(["master", "paper", *peer, *out, *common], tmp_path)
            assert master.finish(STARTUP_S + RUN_S + 60) == 0, master.stderr
            assert slave.finish(30) == 0, slave.stderr
    finally:
        for p in (master, slave):
            if p is not None:
                p.kill()
    for site in ("slave", "master"):
        sent = relay.sent[site]
        assert sent and min(sent.values()) >= 20  # every attack, one in EVERY packets
        assert _refused(tmp_path / site) == dict(sent), site  # each refused, by its reason
        s = summary(tmp_path / site)
        assert s["packets"]["lost"] == 0 and s["watchdog"]["watchdog_fired"] == 0
        assert s["session"]["authenticated"] is keyed and s["session"]["sessions"] == 1
    assert sent["non_finite"] > 0 and relay.sent["slave"]["seq_jump"] > 0
    _like_the_simulated_run(tmp_path)  # and the slave did what it does without them


def _hellos(scenario: Scenario) -> dict:
    """A stranger's datagrams, by the reason the slave refuses them (valid: answered)."""
    master = scenario.master
    s1 = master.update(scenario.q1_0, np.zeros(master.nv))
    codec = state_codec(s1)
    stranger = MasterSession(LinkKeys(), 1000.0)  # no key: it can tag as anyone

    def hello(x: np.ndarray) -> bytes:
        message = StateMessage(replace(s1, x=x), np.zeros(master.nv), False, 0.0)
        return stranger.seal(codec, Packet(0, -1.0, message))

    forged = {
        "non_finite": hello(np.array([np.nan, s1.x[1]])),  # x1 = NaN
        "out_of_range": hello(np.array([1e300, s1.x[1]])),  # x1 = 1e300
        "valid": hello(s1.x),
    }
    stranger.current = stranger.agreed((stranger.half, 777), None, 0.0)  # a guessed session
    message = StateMessage(s1, np.zeros(master.nv), False, 0.0)
    forged["wrong_session"] = stranger.seal(codec, Packet(LAST_SEQ, 0.0, message))
    return forged


def test_a_strangers_first_packets_take_no_slot_and_the_master_then_runs(tmp_path):
    common = ["--duration", "2", *PRIORITY, *CONNECT]  # no key: the first valid hello only
    slave = SiteProcess(["slave", "paper", "--listen", "0", "--out", str(tmp_path / "slave"),
                         *common], tmp_path)  # fmt: skip
    master = None
    try:
        port = slave.port()
        forged = _hellos(Scenario.from_config(PairConfig.load("paper")))
        with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as stranger:
            stranger.bind(("127.0.0.1", 0))
            stranger.settimeout(10.0)
            for data in forged.values():
                stranger.sendto(data, ("127.0.0.1", port))
            answer = stranger.recv(1000)  # the valid hello is answered ...
            assert struct.unpack_from("<d", answer, 32)[0] == -1.0
            time.sleep(0.5)
            assert not any("running" in line for line in slave.lines)  # ... and nothing runs
            master = SiteProcess(["master", "paper", "--peer", f"127.0.0.1:{port}", "--out",
                                  str(tmp_path / "master"), *common], tmp_path)  # fmt: skip
            assert master.finish(STARTUP_S + 60) == 0, master.stderr
            assert slave.finish(30) == 0, slave.stderr
    finally:
        for p in (master, slave):
            if p is not None:
                p.kill()
    s, m = summary(tmp_path / "slave"), summary(tmp_path / "master")
    assert _refused(tmp_path / "slave") == {"non_finite": 1, "out_of_range": 1, "wrong_session": 1}
    assert s["peer"] == ["127.0.0.1", m["port"]] and s["session"]["sessions"] == 1
    assert s["session"]["id"] == m["session"]["id"] and s["loop"]["ticks"] == 2001
    assert s["watchdog"]["ticks"]["connecting"] == 0  # the loop began at the master's packet


class Flood:
    """A thread sending forged state packets to a port, one a millisecond, until stopped."""

    def __init__(self, port: int, nbytes: int):
        self.port, self.nbytes, self.sent = port, nbytes, 0
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._run, daemon=True)

    def __enter__(self):
        self._thread.start()
        return self

    def __exit__(self, *exc):
        self._stop.set()
        self._thread.join(timeout=10)

    def _run(self) -> None:
        end = time.monotonic() + 300.0
        rng = np.random.default_rng(0)
        with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
            while not self._stop.is_set() and time.monotonic() < end:
                n = (self.nbytes - HEADER.size - 16) // 8
                halves = rng.integers(1, 2**63, 2)
                stamp = -1.0 if self.sent % 2 else 0.001 * self.sent  # hellos and data
                body = HEADER.pack(b"TLNK", 2, 1, n, int(halves[0]), 0 if stamp < 0 else
                                   int(halves[1]), self.sent, stamp)  # fmt: skip
                s.sendto(body + rng.random(n).tobytes() + os.urandom(16), ("127.0.0.1", self.port))
                self.sent += 1
                time.sleep(1e-3)


def test_a_restarted_master_starts_a_new_session_and_forgeries_keep_nothing_up(tmp_path):
    _, key = _key(tmp_path)
    watchdog = ["--watchdog-ms", "200", *key]
    slave = SiteProcess(["slave", "paper", "--listen", "0", "--out", str(tmp_path / "slave"),
                         "--duration", "20", "--peer-timeout", "30", *PRIORITY, *CONNECT,
                         *watchdog], tmp_path)  # fmt: skip
    masters = []
    try:
        port = slave.port()
        for name in ("a", "b"):  # the same master, twice: whichever connects first is killed
            masters.append(SiteProcess(["master", "paper", "--peer", f"127.0.0.1:{port}", "--out",
                                        str(tmp_path / name), "--duration", "60", *PRIORITY,
                                        *CONNECT, *watchdog], tmp_path))  # fmt: skip
        first = _first_running(masters)
        second = masters[1 - masters.index(first)]
        second.wait_for("waiting for the peer")
        time.sleep(1.0)  # its hellos are refused while the first master's session is live
        nbytes = state_codec(_start_state()).nbytes
        with Flood(port, nbytes) as flood:
            first.kill()  # SIGKILL: a crashed master
            second.wait_for("running", 30.0)
            time.sleep(1.0)
        assert slave.finish(60) == 0, slave.stderr
    finally:
        for p in (*masters, slave):
            p.kill()
    s = summary(tmp_path / "slave")
    assert s["session"]["sessions"] == 2 and s["exit"]["status"] == 0
    refused = _refused(tmp_path / "slave")
    assert refused["busy"] > 0  # the second master's hellos while the first was live
    forged = refused.get("bad_mac", 0) + refused.get("wrong_session", 0)
    # every datagram the socket gave was the masters' (their packets, handshakes, the busy
    # hellos) or a forgery refused (a loaded machine's kernel may drop some of the flood)
    p = s["packets"]
    masters = p["received"] + s["session"]["handshake_packets"] + refused["busy"]
    assert forged == p["datagrams"] - masters and forged > 0.2 * flood.sent
    log = site_log(tmp_path / "slave")
    stamp, state = log.column("rx_stamp"), log.column("link_state")
    restart = int(np.flatnonzero(np.diff(stamp) < -0.5)[0]) + 1  # the second master's stamps
    assert np.any(state[:restart] == LOST)  # lost between the masters, forgeries or not
    # up on the new session (a stall of a loaded machine may fire the watchdog now and then)
    assert np.mean(state[restart:] == LOST) < 0.05 and state[-1] == UP
    # the slave now follows the second master: its tick times, from its start
    assert stamp[restart] < 0.5 < stamp[restart - 1] and np.all(np.diff(stamp[restart:]) >= 0)


def _first_running(masters) -> SiteProcess:
    """The master that connected first (bounded wait)."""
    end = time.monotonic() + STARTUP_S
    while time.monotonic() < end:
        for m in masters:
            if any("running" in line for line in m.lines):
                return m
        time.sleep(0.02)
    raise AssertionError(f"no master connected: {[m.lines for m in masters]}")


def _start_state():
    scenario = Scenario.from_config(PairConfig.load("paper"))
    return scenario.master.update(scenario.q1_0, np.zeros(scenario.master.nv))
