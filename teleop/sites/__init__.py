"""The master site and the slave site of a split loop, joined by a link (docs/delay.md)."""

from teleop.sites.build import build_split
from teleop.sites.commanded_slave_site import CommandedSlaveSite, SlaveAction
from teleop.sites.controller_master_site import ControllerMasterSite, ControllerStep
from teleop.sites.master_controlled import CommandRecord, MasterControlledSplit
from teleop.sites.master_site import MasterAction, MasterSite
from teleop.sites.site_passivity import PASSIVITY, passivity_layers
from teleop.sites.slave_site import SlaveSite, SlaveStep
from teleop.sites.split_controller import LinkRecord, SplitController
from teleop.sites.split_loop import SplitLoop

__all__ = [
    "PASSIVITY",
    "CommandRecord",
    "CommandedSlaveSite",
    "ControllerMasterSite",
    "ControllerStep",
    "LinkRecord",
    "MasterAction",
    "MasterControlledSplit",
    "MasterSite",
    "SlaveAction",
    "SlaveSite",
    "SlaveStep",
    "SplitController",
    "SplitLoop",
    "build_split",
    "passivity_layers",
]
