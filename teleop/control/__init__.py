"""The control step: laws (compiled, in Python), gains, null space and its tank, energy books."""

from teleop.control.control_law import ControlLaw, Law, LawInputs, LawTorques
from teleop.control.decomposed_control_law import StandardLaw
from teleop.control.energy_terms import TERMS, EnergyLedger
from teleop.control.gains import NullSpaceGains, ShapeGains
from teleop.control.null_space_controller import NullSpaceController
from teleop.control.null_space_tank import NullSpaceTank
from teleop.control.teleop_controller import ControlOutput, TeleopController

__all__ = [
    "ControlLaw",
    "ControlOutput",
    "EnergyLedger",
    "Law",
    "LawInputs",
    "LawTorques",
    "NullSpaceController",
    "NullSpaceGains",
    "NullSpaceTank",
    "ShapeGains",
    "StandardLaw",
    "TERMS",
    "TeleopController",
]
