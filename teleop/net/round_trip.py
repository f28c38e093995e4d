"""UDP round trip on loopback at a packet rate: an echo process and a paced sender.

``python -m teleop.net.round_trip [N] [BYTES] [RATE_HZ]`` prints the median, p99 and max
round trip [us] and the packets lost, of N packets of BYTES bytes sent at RATE_HZ to an echo
process on 127.0.0.1 (docs/network.md quotes the figures of this machine).
"""

from __future__ import annotations

import multiprocessing as mp
import os
import signal
import socket
import sys
import time

import numpy as np

from teleop.net.pacing import RateLimiter

TIMEOUT_S = 0.2  # a packet not back after this counts as lost [s]


def _echo(port_queue, count: int) -> None:
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
        s.bind(("127.0.0.1", 0))
        s.settimeout(5.0)
        port_queue.put(s.getsockname()[1])
        for _ in range(count):
            try:
                data, address = s.recvfrom(65507)
            except TimeoutError:
                return
            s.sendto(data, address)


def round_trip(count: int = 2000, size: int = 200, rate_hz: float = 1000.0) -> dict:
    """Round-trip times [s] of ``count`` packets of ``size`` bytes at ``rate_hz``."""
    queue = mp.Queue()
    echo = mp.Process(target=_echo, args=(queue, count), daemon=True)
    echo.start()
    try:
        port = queue.get(timeout=30)
        rtt = _send(port, count, size, rate_hz)
    finally:
        if echo.is_alive():
            os.kill(echo.pid, signal.SIGKILL)
        echo.join(timeout=5)
    got = np.array([r for r in rtt if r is not None])
    return {
        "packets": count,
        "bytes": size,
        "rate_hz": rate_hz,
        "lost": count - len(got),
        "median_s": float(np.median(got)),
        "p99_s": float(np.percentile(got, 99)),
        "max_s": float(got.max()),
    }


def _send(port: int, count: int, size: int, rate_hz: float) -> list:
    payload = bytearray(size)
    out = []
    limiter = RateLimiter(1.0 / rate_hz)
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
        s.settimeout(TIMEOUT_S)
        limiter.restart()
        for i in range(count):
            payload[:4] = i.to_bytes(4, "little")
            t0 = time.perf_counter()
            s.sendto(payload, ("127.0.0.1", port))
            try:
                while int.from_bytes(s.recv(65507)[:4], "little") != i:
                    pass
                out.append(time.perf_counter() - t0)
            except TimeoutError:
                out.append(None)
            limiter.sleep()
    return out


if __name__ == "__main__":
    args = [float(a) for a in sys.argv[1:4]]
    n, nbytes, rate = (
        (int(args[0]) if args else 2000),
        (int(args[1]) if len(args) > 1 else 200),
        (args[2] if len(args) > 2 else 1000.0),
    )
    r = round_trip(n, nbytes, rate)
    print(
        f"UDP round trip on loopback, {r['packets']} packets of {r['bytes']} B at "
        f"{r['rate_hz']:g} Hz: median {1e6 * r['median_s']:.0f} us, p99 "
        f"{1e6 * r['p99_s']:.0f} us, max {1e6 * r['max_s']:.0f} us, lost {r['lost']}"
    )
