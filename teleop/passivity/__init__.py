"""Passivity layers: energy tanks (shared by the link and the null space) and the TDPA."""

from teleop.passivity.energy_tank import EnergyTank, TankInbox, TankParams
from teleop.passivity.tdpa import (
    AdmittancePassivityController,
    ImpedancePassivityController,
    PassivityObserver,
    PortCorrection,
    TdpaParams,
)

__all__ = [
    "AdmittancePassivityController",
    "EnergyTank",
    "ImpedancePassivityController",
    "PassivityObserver",
    "PortCorrection",
    "TankInbox",
    "TankParams",
    "TdpaParams",
]
