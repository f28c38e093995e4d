"""One arm as a MuJoCo model, built from the URDF its Pinocchio ``Robot`` came from.

The URDF goes through ``mujoco.MjSpec.from_file``; then the spec is made to agree with
the controller's model (``docs/mujoco.md``):

* ``package://`` mesh paths resolve against the robot's package folders; collision meshes
  MuJoCo cannot decode (Collada ``.dae``) are dropped with their geoms;
* joints the ``Robot`` locked (a Panda's fingers) are removed, with their equalities;
* joint limits, effort limits (``actfrcrange`` would clamp), URDF damping, friction and
  armature are switched off: neither plant has them, and the controller does no model of
  them;
* the joints are matched by :mod:`teleop.plants.mujoco_joints`: a massless moving link
  gets a tiny mass (MuJoCo needs one);
* a mimic joint on a massless link whose one child joint turns about the same axis
  through the same point (the Omni's parallelogram, then ``joint3``) is merged into that
  child joint, exactly: the child's MuJoCo angle becomes the sum of the two. Any other
  mimic joint stays MuJoCo's ``mjEQ_JOINT`` equality, a soft constraint, stiffened
  (``solref`` = ``MIMIC_SOLREF``). Either way the controller's coordinates map onto
  MuJoCo's linearly, ``q_mj = A q + b``, ``v_mj = A v``, and a torque as
  ``tau_mj = A^+T tau`` (the same power);
* a motor actuator (gear 1, unclamped) drives each of the arm's MuJoCo joints;
* a site ``teleop_frame`` sits at the Pinocchio frame's placement (fixed joints are merged
  away, so ``ee`` or ``tool0`` are no bodies of MuJoCo's);
* an arm without collision geometry (the paper's two, the generated Omni) gets a sphere
  at that frame; the arm's geoms do not collide with each other (self-collision is off);
* an optional payload [kg] sits at the frame, in the plant only (model mismatch).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import mujoco
import numpy as np

from teleop.environment.wall import Wall
from teleop.errors import RobotModelError, listing
from teleop.plants.mujoco_joints import HINGE_OR_SLIDE, match_joints
from teleop.plants.objects import SceneObject, mj_quat, wall_box
from teleop.robot.robot import Robot
from teleop.robot.urdf_loading import Mimic

SITE = "teleop_frame"
#: Mesh formats MuJoCo decodes; collision geoms of other meshes (Collada) are dropped.
_DECODED = (".stl", ".obj", ".msh")
INTEGRATORS = {
    "rk4": mujoco.mjtIntegrator.mjINT_RK4,
    "semi_implicit": mujoco.mjtIntegrator.mjINT_EULER,
}
_JOINT = mujoco.mjtTrn.mjTRN_JOINT


@dataclass(frozen=True)
class ArmOptions:
    """How the arm's MuJoCo model is built.

    Attributes:
        timestep_s: Physics step [s].
        integrator: ``"rk4"`` or ``"semi_implicit"`` (MuJoCo's Euler).
        collision_radius_m: Radius of the sphere at the frame for arms without collision
            geometry [m].
        payload_kg: Point mass at the frame, in the plant only [kg] (0: none).
        objects: Objects in the arm's world (its base frame).
        walls: Spring-damper walls, each built as a box (:func:`wall_box`) on the task's
            position axes; its faces move in by the tip sphere's radius when there is one.
    """

    timestep_s: float = 1e-3
    integrator: str = "rk4"
    collision_radius_m: float = 0.01
    payload_kg: float = 0.0
    objects: tuple[SceneObject, ...] = ()
    walls: tuple[Wall, ...] = ()


@dataclass(frozen=True)
class ArmModel:
    """A compiled MuJoCo model of one arm and the map to the controller's coordinates.

    Attributes:
        model: The compiled ``mujoco.MjModel`` (arm, objects, walls).
        qpos: MuJoCo qpos addresses of the arm's joints (n_mj,).
        dofs: MuJoCo dof addresses of the arm's joints (n_mj,).
        A: Map from the controller's joint angles (nv,) to those joints, ``q_mj = A q + b``;
            also ``v_mj = A v`` (one-dof joints).
        b: Offsets of mimic joints (n_mj,) [rad].
        site: The id of the site at the controller's frame.
        arm_bodies: Ids of the bodies that move with the arm.
        A_pinv: The pseudo-inverse of A (nv, n_mj): q = A^+ (q_mj - b), tau_mj = A^+T tau.
        motors: For each actuator, the row of its joint among the arm's MuJoCo joints.
        collision_sphere: Whether a sphere was added at the frame (no URDF collision geometry).
    """

    model: mujoco.MjModel
    qpos: np.ndarray
    dofs: np.ndarray
    A: np.ndarray
    b: np.ndarray
    A_pinv: np.ndarray
    motors: np.ndarray
    site: int
    arm_bodies: np.ndarray
    collision_sphere: bool


def build_arm(robot: Robot, options: ArmOptions | None = None) -> ArmModel:
    """Build and compile the MuJoCo model of ``robot`` with ``options`` (see the module).

    Raises:
        RobotModelError: the robot has no URDF source, or MuJoCo cannot compile it.
    """
    options = options or ArmOptions()
    if robot.source is None:
        raise RobotModelError(f"{robot.name}: the MuJoCo plant needs the robot's URDF file")
    spec = _load_spec(robot)
    merged = match_joints(spec, robot)
    body, placement = _frame_body(spec, robot)
    body.add_site(name=SITE, pos=list(placement.translation), quat=mj_quat(placement.rotation))
    sphere = _add_contact_geometry(spec, body, placement.translation, options.collision_radius_m)
    if options.payload_kg > 0:
        _add_payload(body, placement.translation, options.payload_kg)
    for joint in spec.joints:
        spec.add_actuator(name=f"motor_{joint.name}", target=joint.name, trntype=_JOINT)
    _set_options(spec, robot, options)
    inset = options.collision_radius_m if sphere else 0.0
    axes = robot.task.position_rows
    walls = (wall_box(w, axes, inset, i) for i, w in enumerate(options.walls))
    for obj in (*options.objects, *walls):
        obj.add_to(spec)
    try:
        model = spec.compile()
    except ValueError as err:
        raise RobotModelError(f"MuJoCo cannot compile {robot.name}: {err}") from None
    return _arm_model(model, robot, merged, sphere)


def _load_spec(robot: Robot) -> mujoco.MjSpec:
    path = Path(robot.source.path)
    try:
        spec = mujoco.MjSpec.from_file(str(path))
    except ValueError as err:
        raise RobotModelError(f"MuJoCo cannot read {str(path)!r}: {err}") from None
    for mesh in list(spec.meshes):
        if Path(mesh.file).suffix.lower() not in _DECODED:  # e.g. Collada: no decoder
            for geom in [g for g in spec.geoms if g.meshname == mesh.name]:
                spec.delete(geom)
            spec.delete(mesh)
        elif mesh.file.startswith("package://"):
            mesh.file = _resolve_package(mesh.file, robot.source.package_dirs)
    return spec


def _resolve_package(uri: str, package_dirs) -> str:
    relative = uri[len("package://") :]
    for folder in package_dirs:
        candidate = Path(folder) / relative
        if candidate.is_file():
            return str(candidate)
    raise RobotModelError(
        f"mesh {uri!r} not found under the package folders {listing(package_dirs)}"
    )


def _frame_body(spec: mujoco.MjSpec, robot: Robot):
    """The spec body of the frame's parent joint, and the frame's placement in it."""
    model = robot.model
    frame = model.frames[model.getFrameId(robot.frame)]
    joint = spec.joint(model.names[frame.parentJoint])
    if joint is None:
        raise RobotModelError(
            f"{robot.name}: joint {model.names[frame.parentJoint]!r} not in MuJoCo's model"
        )
    return joint.parent, frame.placement


def _add_contact_geometry(spec: mujoco.MjSpec, body, position, radius_m: float) -> bool:
    """Arm geoms touch objects only; a sphere at the frame if the URDF has no collision geoms.

    An arm geom has conaffinity 0 (objects have contype = conaffinity = 1), so two arm geoms
    never collide. Returns whether the sphere was added.
    """
    sphere = not any(g.contype or g.conaffinity for g in spec.geoms)
    for geom in spec.geoms:
        geom.conaffinity = 0
        geom.contype = 1 if geom.contype else 0
    if sphere:
        geom = body.add_geom(name="teleop_tip", type=mujoco.mjtGeom.mjGEOM_SPHERE)
        geom.size[0], geom.pos = radius_m, list(position)
        geom.mass, geom.contype, geom.conaffinity = 0.0, 1, 0
    return sphere


def _add_payload(body, position, mass_kg: float) -> None:
    payload = body.add_body(name="teleop_payload", pos=list(position))
    payload.explicitinertial = True
    payload.mass = mass_kg
    payload.inertia = [0.4 * mass_kg * 0.02**2] * 3  # a 2 cm solid sphere [kg m^2]


def _set_options(spec: mujoco.MjSpec, robot: Robot, options: ArmOptions) -> None:
    spec.option.timestep = options.timestep_s
    spec.option.integrator = INTEGRATORS[options.integrator]
    spec.option.gravity = list(robot.model.gravity.linear)
    spec.option.enableflags |= mujoco.mjtEnableBit.mjENBL_ENERGY


def _arm_model(model: mujoco.MjModel, robot: Robot, merged: dict[str, Mimic], sphere: bool):
    independent = {name: k for k, name in enumerate(robot.joint_names)}
    mimics = {m.joint: m for m in robot.source.mimics}
    hinge_or_slide = {int(t) for t in HINGE_OR_SLIDE}
    arm = [j for j in range(model.njnt) if int(model.jnt_type[j]) in hinge_or_slide]
    A, b = np.zeros((len(arm), robot.nv)), np.zeros(len(arm))
    for row, jid in enumerate(arm):
        name = model.joint(jid).name
        rule = mimics.get(name, merged.get(name))
        if name in independent:
            A[row, independent[name]] = 1.0
        if rule is not None:  # a mimic joint, or one merged into this joint
            A[row, independent[rule.mimicked]] += rule.multiplier
            b[row] += rule.offset
    roots = {model.jnt_bodyid[j] for j in arm}
    bodies = [i for i in range(1, model.nbody) if _descends(model, i, roots)]
    return ArmModel(
        model=model,
        qpos=model.jnt_qposadr[arm].copy(),
        dofs=model.jnt_dofadr[arm].copy(),
        A=A,
        b=b,
        A_pinv=np.linalg.pinv(A),
        motors=np.array([arm.index(j) for j in model.actuator_trnid[:, 0]], dtype=int),
        site=mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SITE, SITE),
        arm_bodies=np.array(bodies, dtype=int),
        collision_sphere=sphere,
    )


def _descends(model: mujoco.MjModel, body: int, roots: set[int]) -> bool:
    while body > 0:
        if body in roots:
            return True
        body = model.body_parentid[body]
    return False
