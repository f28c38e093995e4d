"""The contact torque is the contacts' J^T f alone, whatever other constraints are active."""

from __future__ import annotations

import mujoco
import numpy as np

from teleop.plants.mujoco_contacts import CONTACT_TYPES, contact_joint_torque

# A hinge arm resting on its lower joint limit with its tip pressed on a fixed box, and a
# second dof with dry friction: limit, friction and contact rows are active together.
ARM = """
<mujoco>
  <option gravity="0 0 -9.81" timestep="0.001"/>
  <worldbody>
    <geom name="box" type="box" size="0.05 0.05 0.05" pos="0.3 0 -0.08"/>
    <body name="link">
      <joint name="j1" type="hinge" axis="0 1 0" range="-0.2 0.5" limited="true"/>
      <geom type="capsule" fromto="0 0 0 0.3 0 0" size="0.01" mass="1"/>
      <body name="tip" pos="0.3 0 0">
        <joint name="j2" type="hinge" axis="0 0 1" frictionloss="0.05"/>
        <geom type="sphere" size="0.02" mass="0.1"/>
      </body>
    </body>
  </worldbody>
</mujoco>
"""


def test_the_contact_types_are_every_contact_member_of_mjtconstraint():
    names = {n for n in mujoco.mjtConstraint.__members__ if "CONTACT" in n}
    assert {mujoco.mjtConstraint(int(t)).name for t in CONTACT_TYPES} == names


def test_contact_torque_is_j_transpose_f_of_the_contacts_only():
    model = mujoco.MjModel.from_xml_string(ARM)
    data = mujoco.MjData(model)
    data.qpos[:] = (0.3, 0.0)  # tip down into the box (positive angle about +y)
    for _ in range(200):  # let it settle on the box
        mujoco.mj_step(model, data)
    mujoco.mj_forward(model, data)
    types = set(data.efc_type.tolist())
    assert data.ncon > 0 and types - set(CONTACT_TYPES.tolist()), types  # more than contacts
    expected = np.zeros(model.nv)
    force, jacp = np.zeros(6), np.zeros((3, model.nv))
    for i in range(data.ncon):  # independent: each contact's world force through its point
        contact = data.contact[i]
        mujoco.mj_contactForce(model, data, i, force)
        world = contact.frame.reshape(3, 3).T @ force[:3]  # on geom2, from geom1
        for geom, sign in ((contact.geom1, -1.0), (contact.geom2, 1.0)):
            body = model.geom_bodyid[geom]
            mujoco.mj_jac(model, data, jacp, None, contact.pos, body)
            expected += sign * jacp.T @ world
    np.testing.assert_allclose(contact_joint_torque(model, data), expected, atol=1e-10)
    assert not np.allclose(data.qfrc_constraint, expected, atol=1e-6)  # the rest is not in it
