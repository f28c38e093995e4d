"""An attacker on loopback for the network tests: a relay between two sites that also forges.

:class:`Relay` stands between a master site and a slave site (the master's ``--peer`` is the
relay's front port): it forwards every datagram both ways, in order, and after some of them
sends a forged one (:func:`attack`): a flipped byte, a duplicate, the genuine bytes from a
third socket, values out of any range re-tagged with the key (as a sender with a bug that
knows the key would), halves that are not the session's, the last sequence number. Every
loop is bounded in time; the thread is joined on the way out.
"""

from __future__ import annotations

import os
import select
import socket
import struct
import threading
import time
from collections import Counter

from teleop.link.auth import MASTER_TO_SLAVE, SLAVE_TO_MASTER, LinkKeys, tag
from teleop.link.packet import HEADER

TAG = 16
LAST_SEQ = 2**64 - 1
EVERY = 100  # one attack of each kind per this many genuine packets of a direction
ATTACK_STAMPS = (0.2, 3.5)  # only after packets stamped in this span [s]: both sites run


class Relay:
    """A relay between a master (front) and a slave (back), bounded by ``timeout_s``.

    Args:
        slave_port: The slave site's UDP port on 127.0.0.1.
        secret: The link's secret, or None (the public one): the forger re-tags with it.
        timeout_s: The relay stops after this long at the latest [s].
    """

    def __init__(self, slave_port: int, secret: bytes | None, timeout_s: float):
        self.slave = ("127.0.0.1", slave_port)
        self.front, self.back, self.stranger = (_socket() for _ in range(3))
        self.keys = LinkKeys(secret)
        self.master = None  # the master's address (from its first datagram)
        self.sent = {"slave": Counter(), "master": Counter()}  # forged, by expected reason
        self._seen = Counter()
        self._last_state = None
        self._end = time.monotonic() + timeout_s
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._run, daemon=True)

    @property
    def port(self) -> int:
        """The port the master sends to."""
        return self.front.getsockname()[1]

    def __enter__(self) -> Relay:
        self._thread.start()
        return self

    def __exit__(self, *exc) -> None:
        self._stop.set()
        self._thread.join(timeout=10)
        for s in (self.front, self.back, self.stranger):
            s.close()

    def _run(self) -> None:
        while not self._stop.is_set() and time.monotonic() < self._end:
            ready, _, _ = select.select([self.front, self.back], [], [], 0.05)
            for sock in ready:
                data, address = sock.recvfrom(65535)
                if sock is self.front:
                    self.master = address
                    self.back.sendto(data, self.slave)
                    self._attack("slave", data)
                elif self.master is not None:
                    self.front.sendto(data, self.master)
                    self._attack("master", data)

    def _send(self, to: str, reason: str, data: bytes, via=None) -> None:
        """Send a forged datagram to ``to``; ``reason``: why the site must refuse it."""
        sock = via or (self.back if to == "slave" else self.front)
        sock.sendto(data, self.slave if to == "slave" else self.master)
        self.sent[to][reason] += 1

    def _attack(self, to: str, data: bytes) -> None:
        """After the k-th genuine data packet towards ``to``, one attack (by k mod EVERY)."""
        if len(data) < HEADER.size + TAG:
            return
        stamp = struct.unpack_from("<d", data, 32)[0]
        if not ATTACK_STAMPS[0] <= stamp <= ATTACK_STAMPS[1]:
            return  # the handshake is left alone, and the ends (a site that is gone counts none)
        if to == "slave":
            self._last_state = data
        self._seen[to] += 1
        step = self._seen[to] % EVERY
        direction = MASTER_TO_SLAVE if to == "slave" else SLAVE_TO_MASTER
        first = 6 if to == "slave" else 0  # x1[0] of the paper's state packet, or f1[0]
        if step == 10:
            self._send(to, "bad_mac", _flipped(data, HEADER.size + 2))
        elif step == 20:
            self._send(to, "replay", data)
        elif step == 30:
            self._send(to, "stranger", data, via=self.stranger)
        elif step == 40:
            self._send(to, "bad_mac", _with_seq(data, LAST_SEQ))  # not re-tagged
        elif step == 50:  # x1[0] = NaN (the slave: after q, v, g), f1[0] = NaN (the master)
            self._send(to, "non_finite", self._forged(data, direction, first, float("nan")))
        elif step == 60 and to == "slave":  # M1[0, 0] = inf (after q, v, g, x, xdot: 10)
            self._send(to, "non_finite", self._forged(data, direction, 10, float("inf")))
        elif step == 70:  # x1[0] = 1e300 (the slave), f1[0] = 1e6 N (the master)
            value = 1e300 if to == "slave" else 1e6
            self._send(to, "out_of_range", self._forged(data, direction, first, value))
        elif step == 80:
            halves = os.urandom(16)
            self._send(to, "wrong_session", data[:8] + halves + data[24:])
        elif step == 90:
            self._send(to, "seq_jump", self._forged(data, direction, None, None, LAST_SEQ))
        elif step == 95 and to == "master" and self._last_state is not None:
            self._send(to, "garbage", self._last_state)  # the other direction's packet

    def _forged(self, data: bytes, direction: bytes, index, value, seq=None) -> bytes:
        """``data`` re-tagged with the session's key: value ``index`` set, numbered ``seq``.

        The default number is the next one (ahead of the genuine packet just relayed, so
        that the window lets it through to the value checks).
        """
        body = bytearray(data[:-TAG])
        m, s, old = struct.unpack_from("<QQQ", body, 8)
        struct.pack_into("<Q", body, 24, old + 1 if seq is None else seq)
        if index is not None:
            struct.pack_into("<d", body, HEADER.size + 8 * index, value)
        return bytes(body) + tag(self.keys.derive(direction, m, s), bytes(body))


def _socket() -> socket.socket:
    s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    s.bind(("127.0.0.1", 0))
    return s


def _flipped(data: bytes, offset: int) -> bytes:
    out = bytearray(data)
    out[offset] ^= 0x01
    return bytes(out)


def _with_seq(data: bytes, seq: int) -> bytes:
    out = bytearray(data)
    struct.pack_into("<Q", out, 24, seq)
    return bytes(out)


__all__ = ["ATTACK_STAMPS", "EVERY", "LAST_SEQ", "Relay"]
