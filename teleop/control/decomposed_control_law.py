"""`StandardLaw`: the shape (32), locked (35) and null-space (37) laws as one compiled call.

The kernel (:mod:`teleop.jit.decomposed_control_kernel`) forms only what the torques need,
through the same compiled products that fill the full
:class:`~teleop.decomposition.Decomposition`; ``tests/test_decomposition_reference.py`` checks
both against textbook formulas.
"""

from __future__ import annotations

import numpy as np

from teleop.control.control_law import Law, LawTorques
from teleop.control.energy_terms import LAW_TERMS, NULL_DAMPING, NULL_GRADIENT, TERMS
from teleop.control.gains import ShapeGains
from teleop.control.null_space_controller import NullSpaceController
from teleop.decomposition.passive_decomposition import PassiveDecomposition
from teleop.jit.decomposed_control_kernel import decomposed_control
from teleop.robot.robot_state import RobotState


class StandardLaw(Law):
    """The decomposed bilateral control law of one tick, compiled.

        tau_E = Cbar_EL xL_dot - Kv xE_dot - Kp xE - tau_fE                        (32)
        tau_L = Cbar_LE xE_dot                                                     (35)
        tau_null = N (-K_null grad g - D_null v_N)                                 (37)

    With a tank on the null-space controller the projected gradient torque is scaled by the
    tank's factor (:mod:`teleop.control.null_space_tank`); without one, the torques are those
    of the kernel. The term torques for the energy books come with them
    (:attr:`LawTorques.terms`).

    Substituted in (30)-(31) the shape system becomes Mbar_E xE_ddot + (Cbar_E + Kv) xE_dot
    + Kp xE = 0 (33), and the operator feels the locked inertia M1b + M2b (36).

    Args:
        shape: Shape gains (read at every call: changing them takes effect).
        null_space: Null-space controller (its task gradient is evaluated in Python;
            its gains are read at every call), or None.
    """

    def __init__(self, shape: ShapeGains, null_space: NullSpaceController | None = None):
        self.shape = shape
        self.null_space = null_space

    def evaluate(
        self,
        s1: RobotState,
        s2: RobotState,
        xE: np.ndarray,
        tau_h: np.ndarray,
        tau_e: np.ndarray,
        decomposer: PassiveDecomposition,
    ) -> LawTorques:
        """The torques at the states (see :class:`~teleop.control.control_law.LawInputs`).

        ``decomposer`` gives the mode and the singular-value threshold.
        """
        null = self.null_space
        n1, n2, m = len(s1.v), len(s2.v), len(xE)
        if null is None:
            tau_n = damping = np.zeros(n2)
        else:
            tau_n, damping = null.gradient_torque(s2), null.gains.damping
        out = np.empty(n1 + 2 * n2 + 2 * m)
        terms = np.zeros((len(TERMS), n1 + n2))  # the kernel fills the law's rows
        damped = decomposed_control(
            s1.J, s1.Jdot, s1.M, s1.C, s1.xdot,
            s2.J, s2.Jdot, s2.M, s2.C, s2.xdot, s2.v,
            xE, tau_h, tau_e, self.shape.kp, self.shape.kv, tau_n, damping,
            decomposer.mode_code, decomposer.singular_threshold, out, terms[: len(LAW_TERMS)],
        )  # fmt: skip
        a, b, c, d = n1, n1 + n2, n1 + n2 + m, n1 + n2 + 2 * m
        tau_null = out[d:]
        if null is not None and null.tank is not None:
            tau_null = null.tank.scaled(terms[NULL_GRADIENT, n1:], terms[NULL_DAMPING, n1:], s2.v)
        return LawTorques(out[:a], out[a:b], out[b:c], out[c:d], tau_null, damped, terms)
