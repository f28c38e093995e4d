"""The passive decomposition into locked and shape systems (eqs. 19-29)."""

from teleop.decomposition.passive_decomposition import (
    MODES,
    Decomposition,
    PassiveDecomposition,
)
from teleop.decomposition.task_inverse import (
    EuclideanInverse,
    InertiaWeightedInverse,
    JacobianInverse,
    TaskInverse,
)

__all__ = [
    "MODES",
    "Decomposition",
    "EuclideanInverse",
    "InertiaWeightedInverse",
    "JacobianInverse",
    "PassiveDecomposition",
    "TaskInverse",
]
