"""The master site and the slave site of a split loop, joined by a link (docs/delay.md)."""

from teleop.sites.build import build_split
from teleop.sites.master_site import MasterAction, MasterSite
from teleop.sites.site_passivity import PASSIVITY, passivity_layers
from teleop.sites.slave_site import SlaveSite, SlaveStep
from teleop.sites.split_controller import LinkRecord, SplitController

__all__ = [
    "PASSIVITY",
    "LinkRecord",
    "MasterAction",
    "MasterSite",
    "SlaveSite",
    "SlaveStep",
    "SplitController",
    "build_split",
    "passivity_layers",
]
