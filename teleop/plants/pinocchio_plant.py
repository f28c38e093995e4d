"""`PinocchioPlant`: an arm integrated on Pinocchio's M, C, g; ``rk4`` and ``semi_implicit``."""

from __future__ import annotations

from functools import partial

import numpy as np

from teleop.jit.semi_implicit_kernel import semi_implicit_velocity
from teleop.plants.plant import ExternalForce, Plant, PlantStep, StepStart
from teleop.plants.rk4 import rk4_sums
from teleop.robot.robot import Robot


class PinocchioPlant(Plant):
    """An arm whose physics is its own Pinocchio model, eq. (1).

    Its dynamics are

        M(q) qdd + C(q, v) v + g(q) = tau + tau_ext.

    Subclasses are the integration schemes (:attr:`name` is the config's ``integrator``).
    The works are integrated with the state by the same scheme, so the energy balance
    closes to the scheme's accuracy (``docs/energy.md``).

    Args:
        robot: The arm (also :attr:`model`: a :class:`StepStart` from a tick that updated
            this robot is reused).
        external: The external force on the arm (None: none).
    """

    name: str

    def __init__(self, robot: Robot, external: ExternalForce | None = None):
        super().__init__(external)
        self.model = robot
        self._no_torque = np.zeros(robot.nv)
        self.q: np.ndarray | None = None  # set by reset()
        self.v: np.ndarray | None = None

    def reset(self, q: np.ndarray, v: np.ndarray) -> None:
        """Set the joint state (q [rad], v [rad/s])."""
        self.q, self.v = np.array(q, dtype=float), np.array(v, dtype=float)

    def external_torque(self, t: float, q: np.ndarray, v: np.ndarray) -> np.ndarray:
        """The external joint torque [N m] at time t [s] and (q, v): one kinematics pass."""
        if self.external is None:
            return self._no_torque
        return self.external(t, self.model.task_kinematics(q, v)).tau

    def _moved(self, q: np.ndarray, v: np.ndarray, w_control: float, w_external: float):
        self.q, self.v = q, v
        return PlantStep(q, v, w_control, w_external)


class RK4Plant(PinocchioPlant):
    """Classical RK4 on (q, v, W), the external force evaluated at every stage.

    The stage loop is :func:`~teleop.plants.rk4.rk4_sums`: stage c starts from q integrated
    along the previous stage's velocity. Four dynamics and contact passes per step (three
    when the step starts at a control tick, whose dynamics serve the first stage). The energy
    balance closes to about 1e-7 of the total work.
    """

    name = "rk4"

    def step(self, t, tau, h, start: StepStart | None = None) -> PlantStep:
        """See :meth:`Plant.step`."""
        robot, q, v = self.model, self.q, self.v
        rates = partial(self._rates, tau=tau)
        if start is None:
            first = rates(t, q, v)
        else:
            tau_ext = start.load.tau
            first = (start.state.acceleration(tau + tau_ext), np.array([tau @ v, tau_ext @ v]))
        sums = rk4_sums(rates, robot.integrate, t, q, v, h, first)
        vel, acc, power = sums.velocity / 6.0, sums.acceleration / 6.0, sums.power / 6.0
        q1, v1 = robot.integrate(q, vel, h), v + h * acc
        return self._moved(q1, v1, h * power[0], h * power[1])

    def _rates(self, t, q, v, tau):
        """Acceleration [rad/s^2] and the powers (control, external torque) [W]."""
        tau_ext = self.external_torque(t, q, v)
        return self.model.forward_dynamics(q, v, tau + tau_ext), np.array([tau @ v, tau_ext @ v])


class SemiImplicitPlant(PinocchioPlant):
    """Semi-implicit (symplectic) Euler: v+ = v + h qdd(q, v), q+ = q (+) h v+.

    The external force is held over the step; the works are h tau^T (v + v+)/2, exact for a
    constant inertia. A step that starts at a control tick reuses the tick's M, C, g and
    external load, so at equal rates the physics costs no Pinocchio pass of its own: the
    real-time choice. First order: the energy balance closes to about 1e-5 - 1e-4 of the
    total work at 1 kHz, and halves with the step.
    """

    name = "semi_implicit"

    def step(self, t, tau, h, start: StepStart | None = None) -> PlantStep:
        """See :meth:`Plant.step`."""
        if start is None:
            state = self.model.update(self.q, self.v)
            tau_ext = self.load(t, state).tau
        else:
            state, tau_ext = start.state, start.load.tau
        w = np.empty(len(self.v))
        w_control, w_external = semi_implicit_velocity(
            state.M, state.C, state.g, self.v, tau, tau_ext, h, w
        )
        return self._moved(self.model.integrate(self.q, w, h), w, w_control, w_external)


#: Pinocchio plants by the config's ``integrator`` name.
INTEGRATORS: dict[str, type[PinocchioPlant]] = {
    RK4Plant.name: RK4Plant,
    SemiImplicitPlant.name: SemiImplicitPlant,
}
