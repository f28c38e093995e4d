"""The control step: laws (compiled standard law, laws in Python), gains, null space, clutch."""

from teleop.control.control_law import ControlLaw, Law, LawInputs, LawTorques
from teleop.control.decomposed_control_law import StandardLaw
from teleop.control.gains import NullSpaceGains, ShapeGains
from teleop.control.null_space_controller import NullSpaceController
from teleop.control.teleop_controller import ControlOutput, TeleopController

__all__ = [
    "ControlLaw",
    "ControlOutput",
    "Law",
    "LawInputs",
    "LawTorques",
    "NullSpaceController",
    "NullSpaceGains",
    "ShapeGains",
    "StandardLaw",
    "TeleopController",
]
