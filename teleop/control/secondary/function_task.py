"""Any user function of q as a secondary task, differentiated numerically."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from teleop.control.secondary.secondary_task import SecondaryTask


class FunctionTask(SecondaryTask):
    """g(q) = f(q) for a user callable; gradient by central differences.

    Args:
        function: q -> float.
        step: Finite-difference step [rad].
        name: A label for logs.
    """

    def __init__(
        self, function: Callable[[np.ndarray], float], step: float = 1e-6, name: str = "function"
    ):
        self.function = function
        self.step = step
        self.name = name

    def cost(self, q: np.ndarray) -> float:
        """f(q)."""
        return float(self.function(q))

    def gradient(self, q: np.ndarray) -> np.ndarray:
        """Central differences (f(q + h e_k) - f(q - h e_k)) / 2h."""
        grad = np.empty(q.shape[0])
        dq = np.zeros(q.shape[0])
        for k in range(q.shape[0]):
            dq[k] = self.step
            grad[k] = (self.function(q + dq) - self.function(q - dq)) / (2 * self.step)
            dq[k] = 0.0
        return grad
