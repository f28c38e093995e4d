"""The compiled decomposition and law, block by block, against full-size textbook formulas.

The reference here is the test's own and uses none of the kernels' structure: numpy's pinv and
inverses of the full (n1 + n2)-sized matrices, explicit projectors, finite differences for
the rates. Paper mode: S_inv = pinv(S); consistent: S_inv = M^-1 S^T (S M^-1 S^T)^-1;
Mbar = S_inv^T diag(M1, M2) S_inv; Cbar = S_inv^T diag(C1, C2) S_inv - Mbar Sdot S_inv.
While an inverse is damped, J Jinv != I and S_inv is diag(J1g, J2g) T^-1 with the damped
textbook inverses (T^-1 by numpy), and Mbar = T^-T diag(M1b, M2b) T^-1 (the consistent
variant's damped task inertia is Lambda = (J M^-1 J^T + c I)^-1, which is not Jbar^T M Jbar);
the damping is held at its value at the state along the finite differences (the kernels'
rates treat it as constant). Each test id names the case
(pair, task dimension, mode, condition) and the block it compares.
"""

from __future__ import annotations

import functools
from functools import partial

import numpy as np
import pytest

from teleop import Robot
from teleop.catalog import packaged_urdf_dir
from teleop.control import NullSpaceController, ShapeGains, StandardLaw
from teleop.control.secondary import JointReferenceTask
from teleop.decomposition import PassiveDecomposition
from teleop.robot.robot_state import RobotState

H = 1e-6
THRESHOLD = 1e-2
ROWS = {"pose": None, "pose4": [0, 1, 2, 4], "pose5": [0, 1, 2, 3, 4]}


def _planar(task: str, locked=()) -> Robot:
    path = packaged_urdf_dir() / "planar_3r.urdf"
    return Robot.from_urdf(path, "ee", task, locked_joints=list(locked), gravity=False)


def _erd(name: str, task: str = "pose", locked=None) -> Robot:
    frame = {"ur5": "tool0", "panda": "panda_hand_tcp"}[name]
    return Robot.from_example_robot_data(name, frame=frame, task=task, locked_joints=locked)


PANDA_Q, UR5_Q = [0.0, -0.4, 0.0, -2.0, 0.0, 1.6, 0.8], [0.3, -1.2, 1.5, -1.0, 1.2, 0.4]
WRISTS = ["wrist_2_joint", "wrist_3_joint"]
ARMS = {  # name -> (builder, nominal q, task rows of a pose robot or None)
    "planar1_y": (partial(_planar, "y", ["joint2", "joint3"]), [1.0], None),
    "planar3_y": (partial(_planar, "y"), [0.4, 0.9, 0.7], None),
    "omni2_xy": (partial(Robot.from_urdf, "phantom_omni_2dof", "ee", "xy", gravity=False),
                 [0.26, -0.37], None),
    "planar3_xy": (partial(_planar, "xy"), [1.57, 1.57, 1.57], None),
    "omni3_xyz": (partial(Robot.from_urdf, "phantom_omni_3dof", "ee", "xyz"), [0.2, 0.3, -0.4],
                  None),
    "panda_xyz": (partial(_erd, "panda", "xyz"), PANDA_Q, None),
    "ur5_xyz": (partial(_erd, "ur5", "xyz"), UR5_Q, None),
    "ur5_4": (partial(_erd, "ur5", "pose", WRISTS), UR5_Q[:4], ROWS["pose4"]),
    "panda_4": (partial(_erd, "panda"), PANDA_Q, ROWS["pose4"]),
    "ur5_5": (partial(_erd, "ur5", "pose", WRISTS[1:]), UR5_Q[:5], ROWS["pose5"]),
    "panda_5": (partial(_erd, "panda"), PANDA_Q, ROWS["pose5"]),
    "ur5_pose": (partial(_erd, "ur5"), UR5_Q, None),
    "panda_pose": (partial(_erd, "panda"), PANDA_Q, None),
}  # fmt: skip
PAIRS = [  # (master, slave): task dimensions 1, 2, 3, 3, 4, 5, 6
    ("planar1_y", "planar3_y"),
    ("omni2_xy", "planar3_xy"),
    ("omni3_xyz", "panda_xyz"),
    ("omni3_xyz", "ur5_xyz"),
    ("ur5_4", "panda_4"),
    ("ur5_5", "panda_5"),
    ("ur5_pose", "panda_pose"),
]
CONDITIONS = ["regular", "mapped", "damped_master", "damped_slave", "damped_both", "bound_only"]
MODES = ["paper", "consistent"]
BLOCKS = [
    "Jinv1", "Jinv2", "Mb1", "Mb2", "Mb1_dot", "Mb2_dot", "N1", "N2", "Phi",
    "S", "S_inv_11", "S_inv_12", "S_inv_21", "S_inv_22", "S_dot", "Mbar", "M_L_dot", "M_E_dot",
    "C_L", "C_LE", "C_EL", "C_E", "xL_dot", "xE_dot",
    "split_forces", "joint_torques", "tau1", "tau2", "tau_L", "tau_E", "tau_null",
]  # fmt: skip
RATES = ("Mb1_dot", "Mb2_dot", "S_dot", "M_L_dot", "M_E_dot", "C_L", "C_LE", "C_EL", "C_E")
RATES += ("tau1", "tau2", "tau_L", "tau_E")  # the torques hold Cbar, which holds Sdot


@functools.cache
def _arm(name: str) -> Robot:
    return ARMS[name][0]()


def _state(name: str, q, v, L=None) -> RobotState:
    """The arm's state, its task rows selected and (master) mapped by x -> L x."""
    s, rows = _arm(name).update(q, v), ARMS[name][2]
    n = len(s.v)  # (a one-joint arm's update gives J of shape (1,): made (m, n) here)
    J, Jd = np.reshape(s.J, (-1, n)), np.reshape(s.Jdot, (-1, n))
    xd, x = np.atleast_1d(s.xdot), np.atleast_1d(s.task_coordinates)
    if rows is not None:
        J, Jd, xd, x = J[rows], Jd[rows], xd[rows], x[rows]
    L = np.eye(len(xd)) if L is None else L
    return RobotState(s.q, s.v, s.M, s.C, s.g, L @ x, L @ xd, L @ J, L @ Jd)


def _textbook_inverse(J, M, mode: str, reg: float):
    """(Jinv, Mb, N) with the Gram regularization ``reg`` (0: the exact inverses)."""
    n, eye = J.shape[1], np.eye(J.shape[0])
    if mode == "paper":
        Jinv = np.linalg.pinv(J) if reg == 0 else J.T @ np.linalg.inv(J @ J.T + reg * eye)
        return Jinv, Jinv.T @ M @ Jinv, np.eye(n) - Jinv @ J  # (9), (21)-(22), (37)
    Minv = np.linalg.inv(M)
    Lam = np.linalg.inv(J @ Minv @ J.T + reg * eye)
    Jbar = Minv @ J.T @ Lam
    return Jbar, Lam, np.eye(n) - J.T @ Jbar.T


def _regularization(s: RobotState, mode: str, threshold: float) -> float:
    """Nakamura-Hanafusa lambda^2 from the smallest eigenvalue of J J^T (LAPACK)."""
    sigma2 = max(np.linalg.eigvalsh(s.J @ s.J.T)[0], 0.0)
    lam2 = 0.0 if sigma2 >= threshold**2 else (1 - sigma2 / threshold**2) * threshold**2
    return lam2 if mode == "paper" else lam2 * np.trace(np.linalg.inv(s.M)) / len(s.v)


def _blocks(s1, s2, mode: str, regs) -> dict:
    """Textbook S, S_inv, Mbar, inverses and projectors at one state, full size."""
    m, n1 = s1.J.shape
    J1g, A, N1 = _textbook_inverse(s1.J, s1.M, mode, regs[0])
    J2g, B, N2 = _textbook_inverse(s2.J, s2.M, mode, regs[1])
    Phi, eye = np.linalg.solve(np.linalg.solve(B, A) + np.eye(m), np.eye(m)), np.eye(m)  # (20)
    T = np.block([[eye - Phi, Phi], [eye, -eye]])
    S = T @ _diag(s1.J, s2.J)  # (19)
    M = _diag(s1.M, s2.M)
    if any(regs):
        T_inv = np.linalg.inv(T)
        S_inv, Mbar = _diag(J1g, J2g) @ T_inv, T_inv.T @ _diag(A, B) @ T_inv
    else:
        if mode == "paper":
            S_inv = np.linalg.pinv(S)
        else:
            S_inv = np.linalg.inv(M) @ S.T @ np.linalg.inv(S @ np.linalg.inv(M) @ S.T)
        Mbar = S_inv.T @ M @ S_inv  # (26)
    out = dict(Jinv1=J1g, Jinv2=J2g, Mb1=A, Mb2=B, N1=N1, N2=N2, Phi=Phi, S=S, M=M)
    out.update(S_inv=S_inv, Mbar=Mbar, n1=n1, m=m)
    return out


def _diag(a, b):
    out = np.zeros((a.shape[0] + b.shape[0], a.shape[1] + b.shape[1]))
    out[: a.shape[0], : a.shape[1]], out[a.shape[0] :, a.shape[1] :] = a, b
    return out


def _case(pair: int, condition: str):
    """(states at time h, threshold [m/rad], rng) of one case, and the damping it intends.

    The master is mapped by L = c Q (Q a rotation) in ``mapped``, and by a scale c in the
    damped conditions, which puts the two smallest singular values where the threshold
    damps one arm and not the other; ``bound_only`` puts the threshold just below both, where
    the cheap determinant bound is inconclusive and the eigenvalue decides (no damping).
    """
    rng = np.random.default_rng(pair)
    names = PAIRS[pair]
    qs = [_arm(n).integrate(np.array(ARMS[n][1]), 0.15 * rng.standard_normal(_arm(n).nv), 1.0)
          for n in names]  # fmt: skip
    vs = [rng.standard_normal(_arm(n).nv) for n in names]
    if condition == "stretched_slave":  # the paper's slave with its links almost aligned
        qs[1] = np.array([0.0, 1e-4, -1e-4])
    s1, s2 = (_state(n, q, v) for n, q, v in zip(names, qs, vs, strict=True))
    m = len(s2.xdot)
    sig1, sig2 = (np.linalg.svd(s.J, compute_uv=False)[-1] for s in (s1, s2))
    L, threshold, damped = None, THRESHOLD, (False, False)
    if condition == "mapped":
        L = 1.7 * np.linalg.qr(rng.standard_normal((m, m)))[0]
    elif condition == "damped_master":
        L, threshold, damped = 0.5 * sig2 / sig1 * np.eye(m), 0.75 * sig2, (True, False)
    elif condition == "damped_slave":
        L, threshold, damped = 2.0 * sig2 / sig1 * np.eye(m), 1.5 * sig2, (False, True)
    elif condition == "damped_both":
        threshold, damped = 1.5 * max(sig1, sig2), (True, True)
    elif condition == "stretched_slave":
        damped = (False, True)
    elif condition == "bound_only":
        threshold = 0.95 * min(sig1, sig2)

    def states(h: float = 0.0):
        q = [_arm(n).integrate(q, v, h) for n, q, v in zip(names, qs, vs, strict=True)]
        return _state(names[0], q[0], vs[0], L), _state(names[1], q[1], vs[1])

    return states, threshold, rng, damped


@functools.cache
def _compare(pair: int, mode: str, condition: str) -> tuple[dict, dict]:
    """(kernel, reference) blocks of one case."""
    states, threshold, rng, intended = _case(pair, condition)
    s1, s2 = states()
    regs = [_regularization(s, mode, threshold) for s in (s1, s2)]
    ref = _blocks(s1, s2, mode, regs)
    plus, minus = (_blocks(*states(h), mode, regs) for h in (H, -H))
    m, n1 = ref["m"], ref["n1"]
    rate = {k: (plus[k] - minus[k]) / (2 * H) for k in ("Mb1", "Mb2", "S", "Mbar")}
    C = _diag(s1.C, s2.C)
    Si = ref["S_inv"]
    Cbar = Si.T @ C @ Si - ref["Mbar"] @ rate["S"] @ Si  # (27)
    v = np.concatenate([s1.v, s2.v])
    rates = ref["S"] @ v  # (23): [xL_dot; xE_dot] = S [v1; v2]
    ref.update(Mb1_dot=rate["Mb1"], Mb2_dot=rate["Mb2"], S_dot=rate["S"])
    ref.update(M_L_dot=rate["Mbar"][:m, :m], M_E_dot=rate["Mbar"][m:, m:])
    ref.update(C_L=Cbar[:m, :m], C_LE=Cbar[:m, m:], C_EL=Cbar[m:, :m], C_E=Cbar[m:, m:])
    ref.update(xL_dot=rates[:m], xE_dot=rates[m:])
    for k, (r, c) in {"11": (0, 0), "12": (0, m), "21": (n1, 0), "22": (n1, m)}.items():
        ref[f"S_inv_{k}"] = Si[r : r + (n1 if r == 0 else len(s2.v)), c : c + m]
    decomposer = PassiveDecomposition(mode, threshold)
    d = decomposer.decompose(s1, s2)
    kern = dict(Jinv1=d.master.Jinv, Jinv2=d.slave.Jinv, Mb1=d.master.Mb, Mb2=d.slave.Mb)
    kern.update(Mb1_dot=d.master.Mb_dot, Mb2_dot=d.slave.Mb_dot, N1=d.master.N, N2=d.slave.N)
    kern.update(Phi=d.Phi, S=d.S, S_dot=d.S_dot, Mbar=d.Mbar, M_L_dot=d.M_L_dot)
    kern.update(M_E_dot=d.M_E_dot, C_L=d.C_L, C_LE=d.C_LE, C_EL=d.C_EL, C_E=d.C_E)
    kern.update(xL_dot=d.xL_dot, xE_dot=d.xE_dot, damped=(d.master.damped, d.slave.damped))
    for k in ("11", "12", "21", "22"):
        r, c = (0 if k[0] == "1" else n1), (0 if k[1] == "1" else m)
        kern[f"S_inv_{k}"] = d.S_inv[r : r + ref[f"S_inv_{k}"].shape[0], c : c + m]
    ref["damped"] = (regs[0] > 0, regs[1] > 0)
    assert ref["damped"] == intended, f"the case does not damp as intended: {ref['damped']}"
    _torques(kern, ref, decomposer, d, s1, s2, Cbar, rng)
    return kern, ref


def _torques(kern, ref, decomposer, d, s1, s2, Cbar, rng) -> None:
    """The compiled law (32), (35), (37) and the decomposition's products, against textbook."""
    m, n1, n2 = len(s1.xdot), len(s1.v), len(s2.v)
    tau_h, tau_e, xE = rng.standard_normal(n1), rng.standard_normal(n2), rng.standard_normal(m)
    shape = ShapeGains(rng.uniform(10, 100, m), rng.uniform(1, 10, m))
    task = JointReferenceTask(s2.q + 0.1)
    null = NullSpaceController(task, rng.uniform(1, 5, n2), rng.uniform(0.1, 2, n2))
    law = StandardLaw(shape, null).evaluate(s1, s2, xE, tau_h, tau_e, decomposer)
    f = ref["S_inv"].T @ np.concatenate([tau_h, tau_e])  # (28)-(29)
    xL_dot, xE_dot = ref["xL_dot"], ref["xE_dot"]
    tau_L = Cbar[:m, m:] @ xE_dot
    tau_E = Cbar[m:, :m] @ xL_dot - shape.kv * xE_dot - shape.kp * xE - f[m:]
    tau = ref["S"].T @ np.concatenate([tau_L, tau_E])
    P = np.eye(n2) - ref["Jinv2"] @ s2.J  # self-motion velocity projector
    tau_null = ref["N2"] @ (null.gradient_torque(s2) - null.gains.damping * (P @ s2.v))
    ref.update(tau1=tau[:n1], tau2=tau[n1:], tau_L=tau_L, tau_E=tau_E, tau_null=tau_null)
    kern.update(tau1=law.tau1, tau2=law.tau2, tau_L=law.tau_L, tau_E=law.tau_E)
    kern.update(tau_null=law.tau_null)
    ref["split_forces"] = f
    kern["split_forces"] = np.concatenate(d.split_forces(tau_h, tau_e))
    ref["joint_torques"] = tau
    kern["joint_torques"] = np.concatenate(d.joint_torques(tau_L, tau_E))
    kern["law_damped"] = law.damped


CASES = [(p, mode, c) for p in range(len(PAIRS)) for mode in MODES for c in CONDITIONS]
CASES += [(1, mode, "stretched_slave") for mode in MODES]


def _case_id(case) -> str:
    p, mode, c = case
    master, slave = PAIRS[p]
    return f"{master}-{slave}-{mode}-{c}"


@pytest.mark.parametrize("case", CASES, ids=_case_id)
def test_damping_flags_match_the_textbook_singular_value_rule(case):
    kern, ref = _compare(*case)
    assert kern["damped"] == ref["damped"], f"damped (master, slave): {kern['damped']}"
    assert kern["law_damped"] == any(ref["damped"]), "the compiled law's damped flag"


@pytest.mark.parametrize("block", BLOCKS)
@pytest.mark.parametrize("case", CASES, ids=_case_id)
def test_kernel_block_matches_the_textbook_formula(case, block):
    kern, ref = _compare(*case)
    got, want = np.asarray(kern[block]), np.asarray(ref[block])
    assert got.shape == want.shape, f"{block}: shape {got.shape} != {want.shape}"
    tol = 1e-5 if block in RATES else 1e-8
    scale = max(np.abs(want).max(), 1.0 if block in ("N1", "N2") else 1e-8)
    err = np.abs(got - want).max() / scale
    assert err <= tol, f"{block} differs from the textbook formula by {err:.2e} of its size"
