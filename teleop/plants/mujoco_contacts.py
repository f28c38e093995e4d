"""The arm's share of MuJoCo's contact forces: joint torque and net force on the arm.

``qfrc_constraint`` holds every constraint's force (contacts, joint limits, the mimic
equality); the contact part alone is ``J_c^T f_c`` over the contact rows of ``efc_force``
(``mj_mulJacTVec`` with the other rows zeroed), ``docs/mujoco.md``.
"""

from __future__ import annotations

import mujoco
import numpy as np

#: The contact rows' types, named one by one: their place in mjtConstraint is not a contract
#: (mujoco 4.2 added mjCNSTR_FRICTION_CAPSTAN after them).
CONTACT_TYPES = np.array(
    [
        int(mujoco.mjtConstraint.mjCNSTR_CONTACT_FRICTIONLESS),
        int(mujoco.mjtConstraint.mjCNSTR_CONTACT_PYRAMIDAL),
        int(mujoco.mjtConstraint.mjCNSTR_CONTACT_ELLIPTIC),
    ]
)


def contact_joint_torque(model: mujoco.MjModel, data: mujoco.MjData) -> np.ndarray:
    """Generalized force of all contacts, sum_i J_i^T f_i (model.nv,) [N m or N]."""
    out = np.zeros(model.nv)
    if data.nefc == 0:
        return out
    force = np.where(np.isin(data.efc_type, CONTACT_TYPES), data.efc_force, 0.0)
    mujoco.mj_mulJacTVec(model, data, out, force)
    return out


def contact_force_on(
    model: mujoco.MjModel, data: mujoco.MjData, arm_geoms: np.ndarray
) -> np.ndarray:
    """Net contact force (3,) [N] in world axes on the arm's geoms.

    Args:
        model: The model.
        data: Its data after a forward pass.
        arm_geoms: Per geom of the model, whether it belongs to the arm (ngeom,) bool.

    MuJoCo's contact frame has its normal from geom1 to geom2 and the force pushes geom2
    along it, so a contact adds +F on geom2's side and -F on geom1's.
    """
    total = np.zeros(3)
    if data.ncon == 0:
        return total
    contacts = data.contact
    on1, on2 = arm_geoms[contacts.geom1], arm_geoms[contacts.geom2]
    local = np.zeros(6)
    for i in np.flatnonzero(on1 != on2):
        mujoco.mj_contactForce(model, data, int(i), local)
        world = contacts.frame[i].reshape(3, 3).T @ local[:3]
        total += world if on2[i] else -world
    return total
