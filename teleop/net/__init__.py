"""The two sites as two processes over UDP: transport, pacing, watchdog, merge (docs/network.md)."""

from teleop.net.build import NetParams, site_loop
from teleop.net.pacing import RateLimiter
from teleop.net.udp_channel import UdpChannel, UdpEndpoint
from teleop.net.watchdog import Watchdog, WatchdogParams

__all__ = [
    "NetParams",
    "RateLimiter",
    "UdpChannel",
    "UdpEndpoint",
    "Watchdog",
    "WatchdogParams",
    "site_loop",
]
