"""Build the split loop from a controller, the master's observer and a link."""

from __future__ import annotations

import numpy as np

from teleop.control.teleop_controller import TeleopController
from teleop.link.channel import Link
from teleop.observer.human_torque_observer import HumanTorqueObserver
from teleop.passivity.energy_tank import TankParams
from teleop.passivity.tdpa import TdpaParams
from teleop.sites.master_site import MasterSite
from teleop.sites.site_passivity import passivity_layers
from teleop.sites.slave_site import SlaveSite
from teleop.sites.split_controller import SplitController


def build_split(
    controller: TeleopController,
    observer: HumanTorqueObserver | None,
    link: Link,
    passivity: str = "none",
    tdpa: TdpaParams | None = None,
    tank: TankParams | None = None,
    saturate: bool = True,
) -> SplitController:
    """The master site (``controller.master``, ``observer``) and the slave site (``controller``).

    Args:
        controller: The decomposed controller; it must have no observer of its own.
        observer: The human-torque observer, run at the master site (None: true torque).
        link: The two channels.
        passivity: ``"none"``, ``"tdpa"`` or ``"tank"``.
        tdpa: TDPA clamps (defaults when None).
        tank: Tank levels (defaults when None).
        saturate: Clip the master's torque to its effort limits at the master site.
    """
    master = controller.master
    limit = np.asarray(master.limits.effort, float) if saturate else None
    layer_m, layer_s = passivity_layers(passivity, tdpa, tank)
    return SplitController(
        MasterSite(master, observer, layer_m, limit),
        SlaveSite(controller, layer_s),
        link,
    )
