"""Controllers of the decomposed loop: shape (32), locked (35), null space (37)-(38)."""

from teleop.control.decomposed_control_law import DecomposedControlLaw, LawTorques
from teleop.control.locked_controller import LockedController
from teleop.control.null_space_controller import NullSpaceController
from teleop.control.shape_controller import ShapeController
from teleop.control.teleop_controller import ControlOutput, TeleopController

__all__ = [
    "ControlOutput",
    "DecomposedControlLaw",
    "LawTorques",
    "LockedController",
    "NullSpaceController",
    "ShapeController",
    "TeleopController",
]
