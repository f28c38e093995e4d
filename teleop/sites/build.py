"""Build the split loop from a controller, the master's observer and a link."""

from __future__ import annotations

import numpy as np

from teleop.control.teleop_controller import TeleopController
from teleop.errors import ConfigError, listing
from teleop.link.channel import Link
from teleop.observer.human_torque_observer import HumanTorqueObserver
from teleop.passivity.energy_tank import TankParams
from teleop.passivity.tdpa import TdpaParams
from teleop.sites.commanded_slave_site import CommandedSlaveSite
from teleop.sites.controller_master_site import ControllerMasterSite
from teleop.sites.master_controlled import MasterControlledSplit
from teleop.sites.master_site import MasterSite
from teleop.sites.passivity_base import MasterPassivity, SlavePassivity
from teleop.sites.site_passivity import passivity_layers
from teleop.sites.slave_site import SlaveSite
from teleop.sites.split_controller import SplitController

CONTROLLER_SITES = ("slave", "master")


def build_split(
    controller: TeleopController,
    observer: HumanTorqueObserver | None,
    link: Link,
    passivity: str = "none",
    tdpa: TdpaParams | None = None,
    tank: TankParams | None = None,
    saturate: bool = True,
    controller_site: str = "slave",
    every: tuple[int, int] = (1, 1),
) -> SplitController | MasterControlledSplit:
    """The master site (``controller.master``, ``observer``) and the slave site (``controller``).

    Args:
        controller: The decomposed controller; it must have no observer of its own.
        observer: The human-torque observer, run at the master site (None: true torque).
        link: The two channels.
        passivity: ``"none"``, ``"tdpa"`` or ``"tank"``.
        tdpa: TDPA clamps (defaults when None).
        tank: Tank levels (defaults when None).
        saturate: Clip the torque a site applies to its arm's effort limits at that site.
        controller_site: Where the controller runs: ``"slave"`` (a
            :class:`SplitController`) or ``"master"`` (a :class:`MasterControlledSplit`).
        every: (master, slave) control period of each site [ticks of the run].
    """
    if controller_site not in CONTROLLER_SITES:
        raise ConfigError(
            f"link controller_site = {controller_site!r} is not known; use "
            f"{listing(CONTROLLER_SITES)}"
        )
    layers = passivity_layers(passivity, tdpa, tank)
    if controller_site == "master":
        return _master_controlled(controller, observer, link, layers, saturate, every)
    master = controller.master
    limit = np.asarray(master.limits.effort, float) if saturate else None
    return SplitController(
        MasterSite(master, observer, layers[0], limit), SlaveSite(controller, layers[1]), link,
        every,
    )  # fmt: skip


def _master_controlled(
    controller: TeleopController,
    observer: HumanTorqueObserver | None,
    link: Link,
    layers: tuple[MasterPassivity, SlavePassivity],
    saturate: bool,
    every: tuple[int, int],
) -> MasterControlledSplit:
    """The controller at the master site (with ``observer``), a commanded slave site.

    The passivity layers change sides with the port: the slave site is the impedance side
    (``layers[0]``, the master layer of a slave-site controller), the controller site the
    admittance side.

    Raises:
        ConfigError: The controller's null-space controller has a tank (its books live at
            the controller, the slave site computes the null-space torque).
    """
    null = controller.null_space
    if null is not None and null.tank is not None:
        raise ConfigError(
            'link.controller_site = "master" cannot guard the null space with a tank '
            '(null_space.passivity = "tank"): the slave site computes the null-space torque; '
            'use link.controller_site = "slave" or null_space.passivity = "none"'
        )
    arms = (controller.master, controller.slave)
    limits = tuple(np.asarray(a.limits.effort, float) for a in arms) if saturate else None
    impedance, admittance = layers
    slave_limit = None if limits is None else limits[1]
    return MasterControlledSplit(
        ControllerMasterSite(controller, observer, admittance, limits),
        CommandedSlaveSite(arms[1], null, controller.decomposition, impedance, slave_limit),
        link,
        every,
    )
