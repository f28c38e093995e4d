"""Site flags the link cannot work with are refused up front: one line, exit 2, nothing run.

A peer host that does not resolve or is an IPv6 address made the master wait for its connect
timeout and exit 4, blaming the peer; an infinite timeout was kept; a packet rate above the
control rate was kept and reported, though no site sends more than a packet a tick.
"""

from __future__ import annotations

import subprocess
import sys

import pytest
from cli_helpers import assert_refused

BOUND = ["--connect-timeout", "2"]  # (code that would wait for the peer waits 2 s at most)


@pytest.fixture
def cli(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    return lambda args, message: assert_refused(
        [*args, "--out", "site", "--host", "127.0.0.1", *BOUND], capsys, tmp_path, message
    )


@pytest.mark.parametrize(
    "peer, message",
    [
        ("no-such-host.invalid:47001", "the host 'no-such-host.invalid' does not resolve"),
        ("[::1]:47001", "the link runs over IPv4, not IPv6"),
        ("::1:47001", "the link runs over IPv4, not IPv6"),
    ],
)
def test_a_peer_the_link_cannot_reach_is_refused_before_waiting(cli, peer, message):
    err = cli(["site", "master", "paper", "--peer", peer], message)
    assert f"--peer {peer!r}" in err and "give the peer's IPv4 address or host name" in err


def test_a_slaves_peer_is_checked_too(cli):
    cli(["site", "slave", "paper", "--listen", "0", "--peer", "[::1]:5"], "not IPv6")


@pytest.mark.parametrize("flag", ["--peer-timeout", "--watchdog-ms", "--fade-ms"])
def test_an_infinite_time_is_refused(cli, flag):
    cli(["site", "slave", "paper", "--listen", "0", flag, "inf"], f"{flag} = inf must be a finite")


def test_an_infinite_connect_timeout_is_refused(tmp_path):
    argv = ["site", "slave", "paper", "--listen", "0", "--host", "127.0.0.1"]
    done = subprocess.run(
        [sys.executable, "-m", "teleop", *argv, "--connect-timeout", "inf", "--out", "site"],
        cwd=tmp_path,
        capture_output=True,
        text=True,
        timeout=120,  # (a site that took it would wait for its peer for ever)
    )
    assert done.returncode == 2, done.stderr
    assert done.stderr.strip() == (
        "teleop site: error: --connect-timeout = inf must be a finite number > 0"
    )
    assert not (tmp_path / "site").exists()


def test_a_packet_rate_above_the_control_rate_is_refused(cli, tmp_path, capsys):
    message = "link.rate_hz must be at most control_rate_hz = 1000"
    cli(["site", "slave", "paper", "--listen", "0", "--set", "link.rate_hz=2000"], message)
    cli(["site", "master", "paper", "--peer", "127.0.0.1:9", "--set", "link.rate_hz=1e4"], message)
    run = ["run", "paper_delayed", "--set", "link.rate_hz=1500", "--out", "run", "--no-plots"]
    assert_refused(run, capsys, tmp_path, "link.rate_hz must be at most control_rate_hz")
