"""`MujocoPlant`: one arm simulated by MuJoCo, with real contacts against objects.

The controller keeps its Pinocchio model; the plant is MuJoCo's model of the same URDF
(:func:`~teleop.plants.mujoco_model.build_arm`). q, v are read from MuJoCo and mapped to
the controller's coordinates (the mimic rule ``q_mj = A q + b``); the control torque
drives MuJoCo's motors; contacts come from MuJoCo's solver. Integrators
(``docs/mujoco.md``):

* ``semi_implicit``: MuJoCo's own Euler step (``mj_Euler``: v+ = v + h qdd,
  q+ = q (+) h v+), forces held over the step, works h tau^T (v + v+)/2, the same scheme
  as the Pinocchio plant's.
* ``rk4``: the classical RK4 over ``mj_forward`` (what ``mj_RungeKutta`` does), with the
  external force (the hand's) and the contact torque evaluated at every stage and the
  works integrated as a fifth state, so the energy balance closes to RK4's accuracy.

Contact forces come from an acceleration-level solve, so they depend on the torque held;
the load at the current state is the one under the last torque held.
"""

from __future__ import annotations

from functools import partial
from typing import NamedTuple

import mujoco
import numpy as np

from teleop.jit.semi_implicit_kernel import semi_implicit_works
from teleop.plants.mujoco_contacts import contact_force_on, contact_joint_torque
from teleop.plants.mujoco_model import ArmModel, ArmOptions, build_arm
from teleop.plants.plant import Energy, ExternalForce, ExternalLoad, Plant, PlantStep, StepStart
from teleop.plants.rk4 import rk4_sums
from teleop.robot.robot import Robot

_VEL = int(mujoco.mjtStage.mjSTAGE_VEL)


class _Stage(NamedTuple):
    """Accelerations and powers at one evaluation of the dynamics."""

    qacc: np.ndarray  # MuJoCo's, all dofs (model.nv,) [rad/s^2]
    power: np.ndarray  # (control, external) [W]
    tau_ext: np.ndarray  # external and contact joint torque (nv,) [N m]
    v: np.ndarray  # the arm's velocity in the controller's coordinates (nv,) [rad/s]


class MujocoPlant(Plant):
    """One arm in MuJoCo; see the module docstring.

    Args:
        robot: The controller's model of the arm (its URDF, frame, locked joints).
        options: How the MuJoCo model is built (step, integrator, objects, payload).
        external: A force from outside (the hand on the master); contacts are MuJoCo's.

    Attributes:
        robot: The controller's ``Robot``.
        arm: The compiled MuJoCo model and the coordinate map.
        data: MuJoCo's data (the plant's state; read-only outside this class).
        loose_objects: Names of the loose objects (see :meth:`object_poses`).
    """

    def __init__(
        self,
        robot: Robot,
        options: ArmOptions | None = None,
        external: ExternalForce | None = None,
    ):
        super().__init__(external)
        self.options = options or ArmOptions()
        self.robot = robot
        self.arm: ArmModel = build_arm(robot, self.options)
        self.data = mujoco.MjData(self.arm.model)
        self._rk4 = self.options.integrator == "rk4"
        arm, model = self.arm, self.arm.model
        loose = [b for b in range(1, model.nbody) if b not in set(arm.arm_bodies)]
        self._object_dofs = np.array(
            [d for d in range(model.nv) if model.dof_bodyid[d] in loose], int
        )
        self._object_bodies = np.array(loose, int)
        #: Names of the loose objects (bodies on a free joint), in the config's order.
        self.loose_objects = tuple(o.name for o in self.options.objects if o.loose)
        self._loose_ids = np.array([model.body(n).id for n in self.loose_objects], int)
        self._arm_geoms = np.isin(model.geom_bodyid, arm.arm_bodies)
        self._iq, self._iv = _slice_if_contiguous(arm.qpos), _slice_if_contiguous(arm.dofs)
        self._motor_map = arm.A_pinv.T[arm.motors]  # ctrl = A^+T tau, per actuator
        self._continuous = robot.nq != robot.nv
        self._no_torque = np.zeros(robot.nv)
        # MuJoCo's arrays, as views kept once (each attribute read builds a new view)
        self._qpos, self._qvel, self._qacc = self.data.qpos, self.data.qvel, self.data.qacc
        self._applied = self.data.qfrc_applied
        self._A_pinv, self._A_pinv_T = arm.A_pinv, np.ascontiguousarray(arm.A_pinv.T)
        self.reset(robot.neutral(), np.zeros(robot.nv))

    # ------------------------------------------------------------------ state
    def reset(self, q: np.ndarray, v: np.ndarray) -> None:
        """Arm at (q [rad], v [rad/s]); objects at their initial poses, at rest."""
        model, data, arm = self.arm.model, self.data, self.arm
        mujoco.mj_resetData(model, data)
        data.qpos[arm.qpos] = arm.A @ self.robot.angles(self.robot.check_q(q)) + arm.b
        data.qvel[arm.dofs] = arm.A @ self.robot.check_v(v)
        mujoco.mj_forward(model, data)

    @property
    def q(self) -> np.ndarray:
        """Current configuration in the controller's coordinates (nq,) [rad]."""
        return self._q_of(self._qpos)

    @property
    def v(self) -> np.ndarray:
        """Current joint velocity in the controller's coordinates (nv,) [rad/s]."""
        return self._A_pinv @ self._qvel[self._iv]

    def _q_of(self, qpos: np.ndarray) -> np.ndarray:
        angles = self._A_pinv @ (qpos[self._iq] - self.arm.b)
        return self.robot.configuration(angles) if self._continuous else angles

    def body_position(self, name: str) -> np.ndarray:
        """World position [m] of a MuJoCo body (e.g. a loose object) at the current state."""
        return self.data.xpos[self.arm.model.body(name).id].copy()

    def object_poses(self) -> np.ndarray:
        """Poses of the loose objects at the current state, (7 n,).

        Per object (in :attr:`loose_objects` order) its position [m] in MuJoCo's world (the
        arm's base frame) and its (w, x, y, z) quaternion; empty without loose objects.
        """
        ids = self._loose_ids
        return np.hstack([self.data.xpos[ids], self.data.xquat[ids]]).ravel()

    # ------------------------------------------------------------------- step
    def step(
        self, t: float, tau: np.ndarray, h: float, start: StepStart | None = None
    ) -> PlantStep:
        """See :meth:`Plant.step`; ``start`` is not needed (MuJoCo has its own dynamics)."""
        tau = np.asarray(tau, dtype=float)
        self.data.ctrl[:] = self._motor_map @ tau
        if self._rk4:
            return self._rk4_step(t, tau, h)
        return self._euler_step(t, tau, h)

    def _euler_step(self, t: float, tau: np.ndarray, h: float) -> PlantStep:
        model, data = self.arm.model, self.data
        first = self._evaluate(t, tau, data.qpos, data.qvel, current=True)
        model.opt.timestep = h
        mujoco.mj_Euler(model, data)
        mujoco.mj_forward(model, data)
        v = self.v
        w_control, w_external = semi_implicit_works(first.v, v, tau, first.tau_ext, h)
        return PlantStep(self.q, v, w_control, w_external)

    def _rk4_step(self, t: float, tau: np.ndarray, h: float) -> PlantStep:
        model, data, qpos, qvel = self.arm.model, self.data, self._qpos, self._qvel
        q0, v0 = qpos.copy(), qvel.copy()
        first = self._evaluate(t, tau, q0, v0, current=True)
        rates = partial(self._rates, tau=tau)
        sums = rk4_sums(rates, self._integrated, t, q0, v0, h, (first.qacc, first.power))
        qpos[:] = self._integrated(q0, sums.velocity / 6.0, h)
        qvel[:] = v0 + h * sums.acceleration / 6.0
        mujoco.mj_forward(model, data)
        power = sums.power
        return PlantStep(self._q_of(qpos), self.v, h * power[0] / 6.0, h * power[1] / 6.0)

    def _rates(self, t, qpos, qvel, tau) -> tuple[np.ndarray, np.ndarray]:
        """RK4's rates at a stage: MuJoCo's qacc (model.nv,) and the powers (control, external)."""
        stage = self._evaluate(t, tau, qpos, qvel, current=False)
        return stage.qacc, stage.power

    def _integrated(self, qpos: np.ndarray, vel: np.ndarray, dt: float) -> np.ndarray:
        """MuJoCo's qpos (+) vel dt over the whole scene (a new array; qpos is kept)."""
        out = qpos.copy()
        mujoco.mj_integratePos(self.arm.model, out, vel, dt)
        return out

    def _evaluate(self, t, tau, qpos, qvel, current: bool) -> _Stage:
        """Dynamics at (qpos, qvel) under tau and the external force at time t [s].

        ``current``: data is already forwarded at this state (only the torques changed), so
        the position and velocity stages are skipped.
        """
        model, data = self.arm.model, self.data
        v = self._A_pinv @ qvel[self._iv]
        tau_ext = self._no_torque
        if self.external is not None:
            tau_ext = self.external(t, self.robot.task_kinematics(self._q_of(qpos), v)).tau
            self._applied[self._iv] = self._A_pinv_T @ tau_ext
        if current:
            mujoco.mj_forwardSkip(model, data, _VEL, 0)
        else:
            self._qpos[:], self._qvel[:] = qpos, qvel
            mujoco.mj_forward(model, data)
        if data.ncon:
            tau_ext = tau_ext + self._contact_torque()
        return _Stage(self._qacc.copy(), np.array([tau @ v, tau_ext @ v]), tau_ext, v)

    # ------------------------------------------------------------ what it feels
    def load(self, t: float, kin) -> ExternalLoad:
        """The contact torque at the current state [N m], plus the external force's.

        The contact part is the one under the last torque held; ``f`` is the net contact
        force on the arm [N], on the task's position axes.
        """
        tau = self._contact_torque()
        force = contact_force_on(self.arm.model, self.data, self._arm_geoms)
        force = force[self.robot.task.position_rows]
        if self.external is not None:
            tau = tau + self.external(t, kin).tau
        return ExternalLoad(tau, force)

    def _contact_torque(self) -> np.ndarray:
        """The contacts' joint torque on the arm, A^T J_c^T f_c (nv,) [N m], at data's state.

        From the last forward pass (``mujoco_contacts.contact_joint_torque``), mapped to the
        controller's coordinates so that the power is MuJoCo's.
        """
        return self.arm.A.T @ contact_joint_torque(self.arm.model, self.data)[self._iv]

    def energy(self, state=None) -> Energy:
        """The arm's kinetic and potential energy [J] from MuJoCo's (``mjENBL_ENERGY``).

        MuJoCo's energy covers the whole scene; the loose objects' share (their kinetic
        energy from the mass matrix, their potential -m g^T c) is taken out.
        """
        model, data = self.arm.model, self.data
        potential, kinetic = float(data.energy[0]), float(data.energy[1])
        if len(self._object_bodies):
            vel = np.zeros(model.nv)
            vel[self._object_dofs] = data.qvel[self._object_dofs]
            momentum = np.empty(model.nv)
            mujoco.mj_mulM(model, data, momentum, vel)  # M v_objects
            kinetic -= 0.5 * float(vel @ momentum)
            masses = model.body_mass[self._object_bodies]
            potential += float(masses @ (data.xipos[self._object_bodies] @ model.opt.gravity))
        return Energy(kinetic, potential)


def _slice_if_contiguous(index: np.ndarray) -> slice | np.ndarray:
    """A slice for consecutive addresses (a view, no copy), else the index array."""
    if len(index) and np.array_equal(index, np.arange(index[0], index[0] + len(index))):
        return slice(int(index[0]), int(index[0]) + len(index))
    return index
