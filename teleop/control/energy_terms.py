"""The controller's work term by term: the energy books of the decomposed law (docs/energy.md).

Each control tick k holds its torque over the control period (zero-order hold). A term's
joint torque tau_i(k) (for the decomposed law S^T of its task force: tau1 = J1^T (Psi^T f_L +
f_E), tau2 = J2^T (Phi^T f_L - f_E), eq. 29; the null-space parts are joint torques already)
then does the exact work

    W_i(k) = tau_i(k)^T (q(k+1) - q(k))            [J]

over the period, whatever the motion within it (q in joint coordinates; for continuous
joints the displacement in velocity space). The terms add up to the applied torque, so their
works add up to the sampled control work, which the plants integrate as W_ctrl (to the
integrator's accuracy).
"""

from __future__ import annotations

import numpy as np

from teleop.jit.energy_kernel import book_period

#: Terms the standard law's kernel gives (rows of :attr:`LawTorques.terms`).
LAW_TERMS = (
    "shape_spring",
    "shape_damping",
    "force_cancel",
    "coupling",
    "null_gradient",
    "null_damping",
)
#: All terms of the applied torque: the law's, gravity compensation, the torque removed by
#: saturation (applied minus commanded), and ``other`` (a law in Python, the clutch's hold).
TERMS = LAW_TERMS + ("gravity_comp", "saturation", "other")
#: Log columns of the cumulative works [J], in :data:`TERMS` order.
COLUMNS = tuple(f"W_{name}" for name in TERMS)
GRAVITY, SATURATION, OTHER = (TERMS.index(n) for n in ("gravity_comp", "saturation", "other"))
NULL_GRADIENT, NULL_DAMPING = LAW_TERMS.index("null_gradient"), LAW_TERMS.index("null_damping")


def log_columns(tank: bool) -> tuple[tuple[str, str], ...]:
    """(name, unit) of the log's energy columns.

    The works by term [J] (:data:`COLUMNS`), and with a null-space tank its level ``H_null``
    [J] and its factor ``null_scale`` on the gradient torque.
    """
    extra = (("H_null", "J"), ("null_scale", "1")) if tank else ()
    return tuple((c, "J") for c in COLUMNS) + extra


class EnergyLedger:
    """Cumulative works of the terms of the held torques (see the module).

    Args:
        n1: Master joints (velocity dimension).
        n2: Slave joints.
        wrap: Wrap displacements to (-pi, pi] (some joint is continuous, its angle jumps
            by 2 pi where it crosses pi; a control period's displacement is far below pi).

    Attributes:
        works: Cumulative work of each term (len(TERMS),) [J], through the last advance.
        interval: Work of each term over the last period (len(TERMS),) [J].
    """

    def __init__(self, n1: int, n2: int, wrap: bool = False):
        self.n1, self.n2, self.wrap = n1, n2, wrap
        self.start(None)

    def start(self, theta1: np.ndarray | None, theta2: np.ndarray | None = None) -> None:
        """Reset the books at the joint coordinates theta1 (n1,), theta2 (n2,) [rad]."""
        self.works = np.zeros(len(TERMS))
        self.interval = np.zeros(len(TERMS))
        self._held = np.zeros((len(TERMS), self.n1 + self.n2))
        self._angles = None if theta1 is None else np.concatenate((theta1, theta2))

    def new_terms(self) -> np.ndarray:
        """A zeroed (len(TERMS), n1 + n2) array for the coming tick's term torques [N m]."""
        return np.zeros((len(TERMS), self.n1 + self.n2))

    def advance(self, theta1: np.ndarray, theta2: np.ndarray) -> np.ndarray:
        """Book the held torques over the motion to theta1, theta2 [rad]; the period's works.

        Returns:
            The works of the period by term (len(TERMS),) [J].
        """
        if self._angles is None:
            self._angles = np.concatenate((theta1, theta2))
        else:
            args = self._held, self._angles, theta1, theta2, self.wrap, self.works, self.interval
            book_period(*args)
        return self.interval

    def hold(self, terms: np.ndarray) -> None:
        """The term torques (len(TERMS), n1 + n2) [N m] held over the coming period."""
        self._held = terms

    def law_terms(self, law) -> np.ndarray:
        """The term torques of a :class:`LawTorques` (without terms: all as ``other``).

        Terms of all :data:`TERMS` rows are used as they are (the rows after the law's zero).
        """
        if law.terms is not None and law.terms.shape[0] == len(TERMS):
            return law.terms
        terms = self.new_terms()
        if law.terms is not None:
            terms[: len(LAW_TERMS)] = law.terms
        else:
            n1 = len(law.tau1)
            terms[OTHER, :n1] = law.tau1
            terms[OTHER, n1:] = law.tau2 + law.tau_null
        return terms

    def by_term(self) -> dict[str, float]:
        """Cumulative works by term name [J]."""
        return {name: float(w) for name, w in zip(TERMS, self.works, strict=True)}
