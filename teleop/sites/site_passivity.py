"""The passivity layers of ``[link] passivity``: ``none``, ``tdpa`` or ``tank`` (docs/delay.md).

The bases (:mod:`teleop.sites.passivity_base`) are ``none``; the TDPA and tank layers
live in :mod:`teleop.sites.tdpa_passivity` and :mod:`teleop.sites.tank_passivity`.
"""

from __future__ import annotations

from teleop.errors import ConfigError, listing
from teleop.passivity.energy_tank import TankParams
from teleop.passivity.tdpa import TdpaParams
from teleop.sites.passivity_base import MasterPassivity, SlavePassivity
from teleop.sites.tank_passivity import TankMaster, TankSlave
from teleop.sites.tdpa_passivity import TdpaMaster, TdpaSlave

PASSIVITY = ("none", "tdpa", "tank")


def passivity_layers(
    kind: str, tdpa: TdpaParams | None = None, tank: TankParams | None = None
) -> tuple[MasterPassivity, SlavePassivity]:
    """The (master, slave) layers of ``[link] passivity``."""
    if kind == "none":
        return MasterPassivity(), SlavePassivity()
    if kind == "tdpa":
        return TdpaMaster(tdpa), TdpaSlave(tdpa)
    if kind == "tank":
        return TankMaster(tank), TankSlave(tank)
    raise ConfigError(f"link passivity = {kind!r} is not known; use {listing(PASSIVITY)}")
