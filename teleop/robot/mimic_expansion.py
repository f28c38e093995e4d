"""An independent-joint twin of a model with URDF mimic joints.

Pinocchio 4 loads mimic joints (``mimic=True``), but some algorithms reject them (ABA,
energies) and ``getFrameJacobianTimeVariation`` ignores the coupling. A mimic joint is a
linear constraint ``q_e = A q + b``, ``v_e = G v`` with G constant, so the constrained
dynamics follow exactly from the twin model whose mimic joints move freely:

    M = G^T M_e G,   C = G^T C_e G,   g = G^T g_e,   J = J_e G,   Jdot = Jdot_e G.

G constant keeps Mdot = C + C^T.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from teleop.errors import RobotModelError
from teleop.jit.mimic_kernel import columns, congruent, expand, generalized, reduce_dynamics
from teleop.robot.urdf_loading import Mimic


class MimicExpansion:
    """Maps the coordinates of a mimic model onto its independent-joint twin.

    Attributes:
        model: The twin model (every URDF joint independent).
        data: Its data.
        A: Configuration map (nq_e, nq), with ``q_e = A q + b``.
        b: Configuration offset (nq_e,).
        G: Velocity map (nv_e, nv), with ``v_e = G v``.
    """

    def __init__(self, mimic_model: pin.Model, twin: pin.Model, mimics: tuple[Mimic, ...]):
        self.model = twin
        self.data = twin.createData()
        by_name = {m.joint: m for m in mimics}
        self.A = np.zeros((twin.nq, mimic_model.nq))
        self.b = np.zeros(twin.nq)
        self.G = np.zeros((twin.nv, mimic_model.nv))
        for jid in range(1, twin.njoints):
            name = twin.names[jid]
            joint = twin.joints[jid]
            iq, iv = joint.idx_q, joint.idx_v
            if name in by_name:
                self._add_mimic(mimic_model, by_name[name], iq, iv, joint)
                continue
            src = mimic_model.joints[mimic_model.getJointId(name)]
            self.A[iq : iq + joint.nq, src.idx_q : src.idx_q + joint.nq] = np.eye(joint.nq)
            self.G[iv : iv + joint.nv, src.idx_v : src.idx_v + joint.nv] = np.eye(joint.nv)
        self._q_e, self._v_e = np.empty(twin.nq), np.empty(twin.nv)
        self._zero_q, self._zero_v = np.zeros(mimic_model.nq), np.zeros(mimic_model.nv)

    def _add_mimic(self, mimic_model: pin.Model, mimic: Mimic, iq: int, iv: int, joint) -> None:
        if not mimic_model.existJointName(mimic.mimicked):
            raise RobotModelError(
                f"mimic joint {mimic.joint!r} follows {mimic.mimicked!r}, which does not exist"
            )
        src = mimic_model.joints[mimic_model.getJointId(mimic.mimicked)]
        if joint.nq != 1 or joint.nv != 1 or src.nq != 1 or src.nv != 1:
            raise RobotModelError(
                f"mimic joint {mimic.joint!r}: only revolute or prismatic mimics are supported"
            )
        self.A[iq, src.idx_q] = mimic.multiplier
        self.b[iq] = mimic.offset
        self.G[iv, src.idx_v] = mimic.multiplier

    def expand(self, q: np.ndarray, v: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Twin configuration and velocity (A q + b, G v), compiled.

        The two arrays are this object's buffers, overwritten by the next call: pass them
        on to Pinocchio, do not keep them.
        """
        expand(self.A, self.b, self.G, q, v, self._q_e, self._v_e)
        return self._q_e, self._v_e

    def reduce(self, M, C, J, Jdot, v_e) -> tuple[np.ndarray, ...]:
        """(M, C, J, Jdot, xdot) of the mimic model from the twin's and v_e, compiled."""
        n, m = self.G.shape[1], J.shape[0]
        out = (np.empty((n, n)), np.empty((n, n)), np.empty((m, n)), np.empty((m, n)))
        xdot = np.empty(m)
        reduce_dynamics(self.G, M, C, J, Jdot, v_e, *out, xdot)
        return (*out, xdot)

    def q(self, q: np.ndarray) -> np.ndarray:
        """Twin configuration q_e = A q + b (a new array)."""
        return self.expand(q, self._zero_v)[0].copy()

    def v(self, v: np.ndarray) -> np.ndarray:
        """Twin velocity v_e = G v (a new array)."""
        return self.expand(self._zero_q, v)[1].copy()

    def congruent(self, matrix: np.ndarray) -> np.ndarray:
        """G^T X G (nv, nv) for the twin's M or C, compiled."""
        n = self.G.shape[1]
        out = np.empty((n, n))
        congruent(self.G, matrix, out)
        return out

    def columns(self, jacobian: np.ndarray) -> np.ndarray:
        """J G (m, nv) for the twin's Jacobian or its time variation, compiled."""
        out = np.empty((jacobian.shape[0], self.G.shape[1]))
        columns(jacobian, self.G, out)
        return out

    def force(self, f: np.ndarray) -> np.ndarray:
        """G^T f (nv,) for a generalized force of the twin (g, C v + g), compiled."""
        out = np.empty(self.G.shape[1])
        generalized(self.G, f, out)
        return out
