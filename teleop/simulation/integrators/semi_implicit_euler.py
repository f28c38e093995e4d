"""Semi-implicit (symplectic) Euler: the real-time integrator."""

from __future__ import annotations

import numpy as np

from teleop.jit.semi_implicit_kernel import semi_implicit_velocities
from teleop.simulation.integrators.integrator import Integrator, PairState, TickDynamics


class SemiImplicitEuler(Integrator):
    """v+ = v + h qdd(q, v), q+ = q (+) h v+, external forces held over the step.

    The works are h tau^T (v + v+)/2, exact for a constant inertia. A step that starts at a
    control tick reuses the tick's M, C, g and contact kinematics, so at equal rates the
    physics costs no Pinocchio pass of its own. First order: the energy balance closes to
    about 1e-5 - 1e-4 of the total work at 1 kHz, and halves with the step.
    """

    name = "semi_implicit"

    def step(self, t, state, tau1, tau2, h, works, tick: TickDynamics | None = None):
        """See :meth:`Integrator.step`."""
        dyn = self.dynamics
        m, s = dyn.master, dyn.slave
        q1, v1, q2, v2 = state
        if tick is None:
            s1, s2 = m.update(q1, v1), s.update(q2, v2)
            tau_h = dyn.human(t, s1.x, s1.xdot, s1.J, s1.R)
            tau_e, _ = dyn.wall(s2.x, s2.xdot, s2.J)
        else:
            s1, s2, tau_h, tau_e = tick
        w1, w2 = np.empty(len(v1)), np.empty(len(v2))
        semi_implicit_velocities(
            s1.M, s1.C, s1.g, v1, tau1, tau_h, s2.M, s2.C, s2.g, v2, tau2, tau_e, h, works, w1, w2
        )
        return PairState(m.integrate(q1, w1, h), w1, s.integrate(q2, w2, h), w2)
