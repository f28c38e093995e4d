"""Base class of the slave's secondary tasks: a cost g(q) and its gradient, eq. (38)."""

from __future__ import annotations

from abc import ABC, abstractmethod

import numpy as np


class SecondaryTask(ABC):
    """A scalar cost g(q) on the slave's joints that the null-space controller lowers.

    Subclasses supply :meth:`cost` and :meth:`gradient`; tasks add (``a + b``) and
    scale (``2.0 * a``) into a :class:`WeightedSum`.
    """

    name: str = "task"

    @abstractmethod
    def cost(self, q: np.ndarray) -> float:
        """The cost g(q) [rad^2 or task units]."""

    @abstractmethod
    def gradient(self, q: np.ndarray) -> np.ndarray:
        """Its gradient dg/dq (nv,)."""

    def __add__(self, other: SecondaryTask) -> WeightedSum:
        return WeightedSum([(1.0, self), (1.0, other)])

    def __rmul__(self, weight: float) -> WeightedSum:
        return WeightedSum([(float(weight), self)])


class WeightedSum(SecondaryTask):
    """A weighted sum of secondary tasks: g = sum_i w_i g_i."""

    name = "weighted_sum"

    def __init__(self, terms: list[tuple[float, SecondaryTask]]):
        self.terms: list[tuple[float, SecondaryTask]] = []
        for weight, task in terms:
            if isinstance(task, WeightedSum):
                self.terms += [(weight * w, t) for w, t in task.terms]
            else:
                self.terms.append((weight, task))

    def cost(self, q: np.ndarray) -> float:
        """Weighted sum of the costs."""
        return float(sum(w * t.cost(q) for w, t in self.terms))

    def gradient(self, q: np.ndarray) -> np.ndarray:
        """Weighted sum of the gradients."""
        (w, task), *rest = self.terms
        grad = task.gradient(q) if w == 1.0 else w * task.gradient(q)
        for w, task in rest:
            grad = grad + w * task.gradient(q)
        return grad
