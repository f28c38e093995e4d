"""The URDF's joints in MuJoCo made to agree with the controller's Pinocchio model.

Locked joints go, limits, effort ranges, damping, friction and armature go off, a mimic
joint merges exactly into a coaxial child joint or stays a stiffened equality, and a
massless moving link gets a tiny mass (``docs/mujoco.md``, section 1).
"""

from __future__ import annotations

import mujoco
import numpy as np

from teleop.errors import RobotModelError
from teleop.robot.robot import Robot
from teleop.robot.urdf_loading import Mimic

#: Time constant [s] and damping ratio of a mimic equality that cannot be merged (MuJoCo's
#: smallest safe one at a 1 ms step is 2 ms; about 1e-4 rad of coupling error).
MIMIC_SOLREF = (0.002, 1.0)
#: Mass [kg] given to a massless moving link, and its inertia [kg m^2].
TINY_MASS_KG, TINY_INERTIA = 1e-12, 1e-14
HINGE_OR_SLIDE = (mujoco.mjtJoint.mjJNT_HINGE, mujoco.mjtJoint.mjJNT_SLIDE)


def match_joints(spec: mujoco.MjSpec, robot: Robot) -> dict[str, Mimic]:
    """All of the module docstring on ``spec``; returns the merged mimics (see below)."""
    _remove_locked_joints(spec, robot)
    merged = _merge_coaxial_mimics(spec, robot)
    _neutralise_joints(spec)
    _give_massless_links_a_mass(spec)
    return merged


def _remove_locked_joints(spec: mujoco.MjSpec, robot: Robot) -> None:
    """Delete the joints the Robot locked (at zero, as Pinocchio does) and their equalities."""
    mimics = {m.joint for m in robot.source.mimics}
    kept = set(robot.joint_names) | {
        m for m in mimics if _follows_kept(robot, m, set(robot.joint_names))
    }
    locked = [j for j in spec.joints if j.name not in kept]
    names = {j.name for j in locked}
    for eq in list(spec.equalities):
        if eq.name1 in names or eq.name2 in names:
            spec.delete(eq)
    for joint in locked:
        spec.delete(joint)
    for eq in spec.equalities:
        eq.solref = list(MIMIC_SOLREF)


def _merge_coaxial_mimics(spec: mujoco.MjSpec, robot: Robot) -> dict[str, Mimic]:
    """Merge each mimic joint that can be merged exactly into its child joint.

    A mimic joint m (on body B) merges into the joint c of B's only child C when B is
    massless, both joints are of one type with one axis through their bodies' origins,
    and C sits at B's origin unrotated: then B and C turn about one axis and
    q_c' = q_m + q_c. Returns the merged mimics by the name of the joint they went into.
    """
    merged = {}
    for mimic in robot.source.mimics:
        joint = spec.joint(mimic.joint)
        if joint is None or not _coaxial_child(joint):
            continue
        child = joint.parent.first_body().first_joint()
        for eq in list(spec.equalities):
            if mimic.joint in (eq.name1, eq.name2):
                spec.delete(eq)
        spec.delete(joint)
        merged[child.name] = mimic
    return merged


def _coaxial_child(joint) -> bool:
    body = joint.parent
    children = body.bodies
    if body.mass >= TINY_MASS_KG or len(body.joints) != 1 or len(children) != 1:
        return False
    child = children[0]
    if len(child.joints) != 1 or np.any(child.pos != 0) or np.any(child.quat != [1, 0, 0, 0]):
        return False
    other = child.joints[0]
    same_axis = np.allclose(
        other.axis / np.linalg.norm(other.axis), joint.axis / np.linalg.norm(joint.axis)
    )
    at_origin = not np.any(joint.pos) and not np.any(other.pos)
    return other.type == joint.type and same_axis and at_origin


def _follows_kept(robot: Robot, joint: str, kept: set[str]) -> bool:
    return any(m.joint == joint and m.mimicked in kept for m in robot.source.mimics)


def _neutralise_joints(spec: mujoco.MjSpec) -> None:
    for joint in spec.joints:
        if joint.type not in HINGE_OR_SLIDE:
            raise RobotModelError(
                f"joint {joint.name!r}: the MuJoCo plant takes hinge and slide joints"
            )
        joint.damping = np.zeros_like(joint.damping)
        joint.frictionloss, joint.armature = 0.0, 0.0
        joint.limited = mujoco.mjtLimited.mjLIMITED_FALSE
        joint.actfrclimited = mujoco.mjtLimited.mjLIMITED_FALSE


def _give_massless_links_a_mass(spec: mujoco.MjSpec) -> None:
    for body in spec.bodies:
        if body.name != "world" and body.joints and body.mass < TINY_MASS_KG:
            body.explicitinertial = True
            body.mass, body.inertia = TINY_MASS_KG, [TINY_INERTIA] * 3
