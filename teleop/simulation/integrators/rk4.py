"""Classical Runge-Kutta 4: the accurate integrator (energy balance to about 1e-7)."""

from __future__ import annotations

from teleop.simulation.integrators.integrator import Integrator, PairState, TickDynamics


class RK4(Integrator):
    """Classical RK4 on (q, v, W), human and wall forces evaluated at every stage.

    Stage c starts from q integrated along the previous stage's velocity. Four dynamics and
    contact passes per arm and step (three when the step starts at a control tick, whose
    dynamics serve the first stage).
    """

    name = "rk4"

    def step(self, t, state, tau1, tau2, h, works, tick: TickDynamics | None = None):
        """See :meth:`Integrator.step`."""
        dyn = self.dynamics
        m, s = dyn.master, dyn.slave
        q1, v1, q2, v2 = state
        if tick is None:
            a1, a2, power = dyn.accelerations(t, q1, v1, q2, v2, tau1, tau2)
        else:
            a1, a2, power = dyn.accelerations_at(
                tick.master, tick.slave, tau1, tau2, tick.tau_h, tick.tau_e
            )
        w1, w2 = v1, v2  # velocities of the latest stage
        sums = [v1, v2, a1, a2, power]  # RK4 weighted sums (weights 1, 2, 2, 1)
        for c, weight in ((0.5, 2.0), (0.5, 2.0), (1.0, 1.0)):
            qa, qb = m.integrate(q1, w1, c * h), s.integrate(q2, w2, c * h)
            w1, w2 = v1 + c * h * a1, v2 + c * h * a2
            a1, a2, power = dyn.accelerations(t + c * h, qa, w1, qb, w2, tau1, tau2)
            sums = [acc + weight * x for acc, x in zip(sums, (w1, w2, a1, a2, power), strict=True)]
        vel1, vel2, acc1, acc2, work_rate = (x / 6.0 for x in sums)
        works += h * work_rate
        return PairState(
            m.integrate(q1, vel1, h), v1 + h * acc1, s.integrate(q2, vel2, h), v2 + h * acc2
        )
