"""The link between the master site and the slave site: packets, channels, passivity layers.

See docs/delay.md for the site split, the channel model and the packet layout.
"""

from teleop.link.channel import Channel, ChannelStats, Link
from teleop.link.packet import Packet, PacketError, PacketLayout
from teleop.link.simulated_channel import ChannelParams, SimulatedChannel, simulated_link

__all__ = [
    "Channel",
    "ChannelParams",
    "ChannelStats",
    "Link",
    "Packet",
    "PacketError",
    "PacketLayout",
    "SimulatedChannel",
    "simulated_link",
]
