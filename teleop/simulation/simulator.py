"""`Simulator`: both arms integrated with Pinocchio's forward dynamics, closed by the controller."""

from __future__ import annotations

import sys
import time
from collections.abc import Callable
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np

from teleop.control.teleop_controller import TeleopController
from teleop.environment.environment import Environment
from teleop.errors import ConfigError, listing
from teleop.jit.semi_implicit_kernel import all_finite, semi_implicit_velocities
from teleop.operator.impedance_operator import ImpedanceOperator
from teleop.robot.robot import Robot
from teleop.robot.robot_state import RobotState
from teleop.simulation.run_log import RunLog, log_columns

#: Integrators of the joint dynamics (see :class:`Simulator`).
INTEGRATORS = ("rk4", "semi_implicit")


@dataclass(frozen=True)
class Divergence:
    """Why and when a run stopped early."""

    time_s: float
    cause: str


class Tick(NamedTuple):
    """What a control tick leaves for the physics step that follows it."""

    tau1: np.ndarray
    tau2: np.ndarray
    cause: str | None
    master: RobotState
    slave: RobotState
    tau_h: np.ndarray
    tau_e: np.ndarray


@dataclass(frozen=True)
class RunResult:
    """A finished (or stopped) run.

    Attributes:
        log: One row per control tick.
        diverged: None, or when and why the run stopped.
        wall_clock_s: Time the run took [s].
    """

    log: RunLog
    diverged: Divergence | None
    wall_clock_s: float


class Simulator:
    """Integrates master and slave at the physics rate; the controller runs at the control rate.

    Torques are held between control ticks (zero-order hold). The cumulative works
    ``W = int tau^T v dt`` are integrated with the joint states by the same scheme, so that
    the energy balance ``E(t) - E(0) = W_ctrl + W_human + W_env`` closes to the
    integrator's accuracy. Integrators:

    * ``rk4`` (default): classical Runge-Kutta 4, human and wall forces at every stage,
      the works as extra states: the balance closes to about 1e-7 of the total work.
      Four dynamics and contact passes per arm and physics step.
    * ``semi_implicit``: v+ = v + h qdd(q, v), q+ = q (+) h v+, forces held over the step,
      works with the mean velocity (v + v+)/2 (exact for a constant inertia). Its first
      step after a control tick reuses the tick's M, C, g and contact kinematics, so at
      equal rates the physics costs no Pinocchio pass of its own: the real-time choice.
      First order; the balance closes to about 1e-4 on the shipped pairs.

    Args:
        master, slave: The arms.
        controller: The control step.
        environment: Forces on the slave's end-effector (None: free space).
        operator: The scripted human on the master (None: hands off).
        control_rate_hz: Controller rate [Hz].
        physics_rate_hz: Integration rate [Hz], a multiple of the control rate.
        use_true_human_torque: Give the controller the true human torque (no observer).
        energy_limit_J: Kinetic energy [J] above which the run counts as diverged.
        integrator: ``"rk4"`` or ``"semi_implicit"``.
    """

    def __init__(
        self,
        master: Robot,
        slave: Robot,
        controller: TeleopController,
        environment: Environment | None = None,
        operator: ImpedanceOperator | None = None,
        control_rate_hz: float = 1000.0,
        physics_rate_hz: float = 1000.0,
        use_true_human_torque: bool = False,
        energy_limit_J: float = 1e3,
        integrator: str = "rk4",
    ):
        if integrator not in INTEGRATORS:
            raise ConfigError(
                f"integrator {integrator!r} is not known; integrators: {listing(INTEGRATORS)}"
            )
        ratio = physics_rate_hz / control_rate_hz
        if control_rate_hz <= 0 or ratio < 1 or abs(ratio - round(ratio)) > 1e-9:
            raise ConfigError(
                f"physics rate {physics_rate_hz} Hz must be a positive multiple of the control "
                f"rate {control_rate_hz} Hz"
            )
        self.master, self.slave = master, slave
        self.controller = controller
        self.environment = environment
        self.operator = operator
        self.control_dt = 1.0 / control_rate_hz
        self.substeps = int(round(ratio))
        self.physics_dt = self.control_dt / self.substeps
        self.use_true_human_torque = use_true_human_torque
        self.energy_limit_J = energy_limit_J
        self.integrator = integrator

    # ------------------------------------------------------------------ forces
    def _human(self, t: float, x1, xd1, J1, R1=None) -> np.ndarray:
        if self.operator is None:
            return np.zeros(self.master.nv)
        return self.operator.joint_torque(t, x1, xd1, J1, R1)

    def _wall(self, x2, xd2, J2) -> tuple[np.ndarray, np.ndarray]:
        """Wall force on the position coordinates (the first len(x2) task rows)."""
        k = len(x2)
        if self.environment is None:
            return np.zeros(self.slave.nv), np.zeros(k)
        f = self.environment.force(x2, xd2[:k])
        return J2[:k].T @ f, f

    def _forces(self, t, q1, v1, q2, v2) -> tuple[np.ndarray, np.ndarray]:
        """Human and wall joint torques (tau_h, tau_e) at a state [N m]."""
        tau_h = self._human(t, *self.master.task_kinematics(q1, v1))
        tau_e, _ = self._wall(*self.slave.task_kinematics(q2, v2)[:3])
        return tau_h, tau_e

    def _accelerations(self, t, q1, v1, q2, v2, tau1, tau2):
        tau_h, tau_e = self._forces(t, q1, v1, q2, v2)
        a1 = self.master.forward_dynamics(q1, v1, tau1 + tau_h)
        a2 = self.slave.forward_dynamics(q2, v2, tau2 + tau_e)
        power = np.array([tau1 @ v1 + tau2 @ v2, tau_h @ v1, tau_e @ v2])
        return a1, a2, power

    def _semi_implicit(self, t, q1, v1, q2, v2, tau1, tau2, works, tick: Tick | None = None):
        """One semi-implicit Euler step; ``tick`` supplies the dynamics at (q, v) if given.

        Adds the step's works to ``works`` in place.
        """
        h = self.physics_dt
        m, s = self.master, self.slave
        if tick is None:
            s1, s2 = m.update(q1, v1), s.update(q2, v2)
            tau_h = self._human(t, s1.x, s1.xdot, s1.J, s1.R)
            tau_e, _ = self._wall(s2.x, s2.xdot, s2.J)
        else:
            s1, s2, tau_h, tau_e = tick.master, tick.slave, tick.tau_h, tick.tau_e
        w1, w2 = semi_implicit_velocities(
            s1.M, s1.C, s1.g, v1, tau1, tau_h, s2.M, s2.C, s2.g, v2, tau2, tau_e, h, works
        )
        return m.integrate(q1, w1, h), w1, s.integrate(q2, w2, h), w2

    def _rk4(self, t, q1, v1, q2, v2, tau1, tau2, tick: Tick | None = None):
        """One classical RK4 step; stage c starts from q integrated along the last stage's v.

        ``tick``, when given, supplies the first stage's dynamics and forces at (q, v).
        """
        h = self.physics_dt
        m, s = self.master, self.slave
        if tick is None:
            a1, a2, power = self._accelerations(t, q1, v1, q2, v2, tau1, tau2)
        else:
            tau_h, tau_e = tick.tau_h, tick.tau_e
            a1 = m.acceleration(tick.master, tau1 + tau_h)
            a2 = s.acceleration(tick.slave, tau2 + tau_e)
            power = np.array([tau1 @ v1 + tau2 @ v2, tau_h @ v1, tau_e @ v2])
        w1, w2 = v1, v2  # velocities of the latest stage
        sums = [v1, v2, a1, a2, power]  # RK4 weighted sums (weights 1, 2, 2, 1)
        for c, weight in ((0.5, 2.0), (0.5, 2.0), (1.0, 1.0)):
            qa, qb = m.integrate(q1, w1, c * h), s.integrate(q2, w2, c * h)
            w1, w2 = v1 + c * h * a1, v2 + c * h * a2
            a1, a2, power = self._accelerations(t + c * h, qa, w1, qb, w2, tau1, tau2)
            sums = [acc + weight * x for acc, x in zip(sums, (w1, w2, a1, a2, power), strict=True)]
        vel1, vel2, acc1, acc2, work_rate = (x / 6.0 for x in sums)
        return (
            m.integrate(q1, vel1, h),
            v1 + h * acc1,
            s.integrate(q2, vel2, h),
            v2 + h * acc2,
            h * work_rate,
        )

    # --------------------------------------------------------------------- run
    def run(
        self,
        duration_s: float,
        q1: np.ndarray,
        q2: np.ndarray,
        v1: np.ndarray | None = None,
        v2: np.ndarray | None = None,
        progress: Callable[[float], None] | None = None,
        on_tick: Callable[[float, RunLog], None] | None = None,
    ) -> RunResult:
        """Simulate from (q1, v1), (q2, v2) for ``duration_s`` [s].

        Args:
            duration_s: Simulated time [s].
            q1: Master initial configuration.
            q2: Slave initial configuration.
            v1: Master initial velocity [rad/s] (default zero).
            v2: Slave initial velocity [rad/s] (default zero).
            progress: Called with the completed fraction every 500 ticks.
            on_tick: Called with (t, log) after every logged tick (a live view).
        """
        m, s = self.master, self.slave
        q1, q2 = m.check_q(q1).copy(), s.check_q(q2).copy()
        v1 = np.zeros(m.nv) if v1 is None else m.check_v(v1).copy()
        v2 = np.zeros(s.nv) if v2 is None else s.check_v(v2).copy()
        ticks = int(round(duration_s / self.control_dt))
        log = RunLog(log_columns(m.nv, s.nv, m.task_dim, len(m.task.position_rows)), ticks + 1)
        self.controller.start(q1, v1, q2, v2)
        if self.operator is not None:
            self.operator.start(self.controller.master_state.R)
        works = np.zeros(3)
        diverged = None
        start = time.perf_counter()
        for k in range(ticks + 1):
            t = k * self.control_dt
            tick = self._tick(t, q1, v1, q2, v2, works, log)
            cause = tick.cause
            if on_tick is not None:
                on_tick(t, log)
            if cause is None and k < ticks:
                for j in range(self.substeps):
                    q1, v1, q2, v2 = self._physics_step(t, q1, v1, q2, v2, tick, j, works)
                    t += self.physics_dt
                if not (all_finite(q1, v1) and all_finite(q2, v2)):
                    cause = "non-finite joint state"
                    t = (k + 1) * self.control_dt
            if cause is not None:
                diverged = Divergence(time_s=t, cause=cause)
                break
            if progress is not None and k % 500 == 0:
                progress(t / max(duration_s, 1e-12))
        return RunResult(log, diverged, time.perf_counter() - start)

    def _physics_step(self, t, q1, v1, q2, v2, tick: Tick, substep: int, works: np.ndarray):
        """Advance one physics step from (q, v); the step's works are added to ``works``."""
        reuse = tick if substep == 0 else None
        if self.integrator == "rk4":
            q1, v1, q2, v2, dW = self._rk4(t, q1, v1, q2, v2, tick.tau1, tick.tau2, reuse)
            works += dW
            return q1, v1, q2, v2
        return self._semi_implicit(t, q1, v1, q2, v2, tick.tau1, tick.tau2, works, reuse)

    def _tick(self, t, q1, v1, q2, v2, works, log) -> Tick:
        s1, s2 = self.master.update(q1, v1), self.slave.update(q2, v2)
        tau_h = self._human(t, s1.x, s1.xdot, s1.J, s1.R)
        tau_e, f_e = self._wall(s2.x, s2.xdot, s2.J)
        true_h = tau_h if self.use_true_human_torque else None
        if self.operator is not None:
            self.controller.set_clutch(self.operator.clutch_pressed(t))
        out = self.controller.control(s1, s2, tau_e, self.control_dt, true_h)
        e_kin = s1.kinetic_energy + s2.kinetic_energy
        e_pot = s1.potential_energy + s2.potential_energy
        m, s = self.master, self.slave
        flags_and_energies = np.array(
            [out.clutched, out.saturated, out.damped, e_kin, e_pot], dtype=float
        )
        log.append(
            np.array([t]),
            m.angles(q1),
            v1,
            s.angles(q2),
            v2,
            s1.task_coordinates,
            s2.task_coordinates,
            out.tau1,
            out.tau2,
            tau_h,
            out.tau_h_used,
            tau_e,
            f_e,
            out.xE,
            flags_and_energies,
            works,
        )
        cause = None
        if not all_finite(out.tau1, out.tau2):
            cause = "non-finite control torque (singular Jacobian?)"
        elif e_kin > self.energy_limit_J:
            cause = f"runaway kinetic energy {e_kin:.3g} J > limit {self.energy_limit_J:.3g} J"
        return Tick(out.tau1, out.tau2, cause, s1, s2, tau_h, tau_e)


def terminal_progress(label: str = "simulating") -> Callable[[float], None] | None:
    """A one-line progress bar on stderr when it is a terminal, else None."""
    if not sys.stderr.isatty():
        return None

    def show(fraction: float) -> None:
        done = int(30 * min(fraction, 1.0))
        sys.stderr.write(f"\r{label} [{'#' * done}{'.' * (30 - done)}] {100 * fraction:5.1f}%")
        if fraction >= 1.0:
            sys.stderr.write("\n")
        sys.stderr.flush()

    return show
