"""The passive decomposition into locked and shape systems (eqs. 19-29)."""

from teleop.decomposition.passive_decomposition import (
    MODES,
    Decomposition,
    PassiveDecomposition,
)
from teleop.decomposition.task_inverse import TaskInverse

__all__ = ["MODES", "Decomposition", "PassiveDecomposition", "TaskInverse"]
