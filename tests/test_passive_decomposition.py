"""The decomposition: structure, derivatives, and the passivity properties of both modes."""

from __future__ import annotations

import numpy as np
import pytest

from teleop import Robot
from teleop.decomposition import PassiveDecomposition

H = 1e-6


def random_pair_state(rng):
    q1 = np.array([0.26, -0.37]) + 0.2 * rng.normal(size=2)
    q2 = np.full(3, 1.57) + 0.3 * rng.normal(size=3)
    return q1, rng.normal(size=2), q2, rng.normal(size=3)


def decompose(mode, master, slave, q1, v1, q2, v2):
    return PassiveDecomposition(mode).decompose(master.update(q1, v1), slave.update(q2, v2))


def block_diag(a, b):
    out = np.zeros((a.shape[0] + b.shape[0],) * 2)
    out[: a.shape[0], : a.shape[0]], out[a.shape[0] :, a.shape[0] :] = a, b
    return out


@pytest.mark.parametrize("mode", ["paper", "consistent"])
def test_mbar_is_block_diagonal_with_locked_and_shape_inertias(mode, master, slave, rng):
    for _ in range(5):
        q1, v1, q2, v2 = random_pair_state(rng)
        d = decompose(mode, master, slave, q1, v1, q2, v2)
        M = block_diag(master.mass_matrix(q1), slave.mass_matrix(q2))
        Mbar = d.S_inv.T @ M @ d.S_inv  # eq. (26), formed explicitly
        np.testing.assert_allclose(Mbar, d.Mbar, atol=1e-12)
        np.testing.assert_allclose(Mbar[:2, 2:], 0.0, atol=1e-12)
        A, B = d.master.Mb, d.slave.Mb
        np.testing.assert_allclose(d.M_L, A + B, atol=1e-12)
        shape = np.linalg.inv(np.linalg.inv(A) + np.linalg.inv(B))
        np.testing.assert_allclose(d.M_E, shape, rtol=1e-9, atol=1e-12)


def test_paper_s_inv_is_the_moore_penrose_inverse(master, slave, rng):
    q1, v1, q2, v2 = random_pair_state(rng)
    d = decompose("paper", master, slave, q1, v1, q2, v2)
    np.testing.assert_allclose(d.S_inv, np.linalg.pinv(d.S), atol=1e-10)


def test_consistent_s_inv_is_the_inertia_weighted_inverse(master, slave, rng):
    q1, v1, q2, v2 = random_pair_state(rng)
    d = decompose("consistent", master, slave, q1, v1, q2, v2)
    Minv = np.linalg.inv(block_diag(master.mass_matrix(q1), slave.mass_matrix(q2)))
    S = d.S
    expected = Minv @ S.T @ np.linalg.inv(S @ Minv @ S.T)
    np.testing.assert_allclose(d.S_inv, expected, atol=1e-9)


def test_s_matches_eq19(master, slave, rng):
    q1, v1, q2, v2 = random_pair_state(rng)
    d = decompose("paper", master, slave, q1, v1, q2, v2)
    J1, J2 = master.task_jacobian(q1), slave.task_jacobian(q2)
    M1b = np.linalg.inv(J1).T @ master.mass_matrix(q1) @ np.linalg.inv(J1)
    J2p = np.linalg.pinv(J2)
    M2b = J2p.T @ slave.mass_matrix(q2) @ J2p
    Phi = np.linalg.inv(np.linalg.inv(M2b) @ M1b + np.eye(2))  # eq. (20)
    S = np.block([[(np.eye(2) - Phi) @ J1, Phi @ J2], [J1, -J2]])
    np.testing.assert_allclose(d.S, S, atol=1e-10)
    np.testing.assert_allclose(d.S @ d.S_inv, np.eye(4), atol=1e-12)


@pytest.mark.parametrize("mode", ["paper", "consistent"])
def test_sdot_and_mbar_dot_match_finite_differences(mode, master, slave, rng):
    q1, v1, q2, v2 = random_pair_state(rng)
    d = decompose(mode, master, slave, q1, v1, q2, v2)
    dp = decompose(mode, master, slave, q1 + H * v1, v1, q2 + H * v2, v2)
    dm = decompose(mode, master, slave, q1 - H * v1, v1, q2 - H * v2, v2)
    np.testing.assert_allclose(d.S_dot, (dp.S - dm.S) / (2 * H), atol=1e-8)
    np.testing.assert_allclose(d.Mbar_dot, (dp.Mbar - dm.Mbar) / (2 * H), atol=1e-8)


def test_consistent_mode_is_skew_symmetric_to_round_off(master, slave, rng):
    for _ in range(10):
        q1, v1, q2, v2 = random_pair_state(rng)
        d = decompose("consistent", master, slave, q1, v1, q2, v2)
        K = d.Mbar_dot - 2 * d.Cbar
        np.testing.assert_allclose(K + K.T, 0.0, atol=1e-8)
        np.testing.assert_allclose(d.C_LE, -d.C_EL.T, atol=1e-8)


def test_paper_mode_breaks_skew_symmetry_when_slave_is_redundant(master, slave, rng):
    """docs/decomposition.md: with Euclidean inverses and n2 > n1 both properties fail."""
    worst_skew = worst_coupling = 0.0
    for _ in range(10):
        q1, v1, q2, v2 = random_pair_state(rng)
        d = decompose("paper", master, slave, q1, v1, q2, v2)
        K = d.Mbar_dot - 2 * d.Cbar
        worst_skew = max(worst_skew, np.abs(K + K.T).max())
        worst_coupling = max(worst_coupling, np.abs(d.C_LE + d.C_EL.T).max())
    assert worst_skew > 1e-2
    assert worst_coupling > 1e-2


@pytest.fixture(scope="module")
def square_slave():
    """A 2-dof planar arm: n2 = n1, where both modes must coincide."""
    from teleop.catalog import packaged_urdf_dir

    return Robot.from_urdf(
        packaged_urdf_dir() / "planar_3r.urdf", "ee", "xy", locked_joints=["joint3"], gravity=False
    )


def test_modes_agree_when_slave_is_square(master, square_slave, rng):
    assert square_slave.nv == 2
    for _ in range(5):
        q1, v1 = np.array([0.26, -0.37]) + 0.2 * rng.normal(size=2), rng.normal(size=2)
        q2, v2 = np.array([1.2, 1.0]) + 0.2 * rng.normal(size=2), rng.normal(size=2)
        a = decompose("paper", master, square_slave, q1, v1, q2, v2)
        b = decompose("consistent", master, square_slave, q1, v1, q2, v2)
        np.testing.assert_allclose(a.S_inv, b.S_inv, atol=1e-9)
        np.testing.assert_allclose(a.Cbar, b.Cbar, atol=1e-8)
        K = a.Mbar_dot - 2 * a.Cbar
        np.testing.assert_allclose(K + K.T, 0.0, atol=1e-8)


@pytest.mark.parametrize("mode", ["paper", "consistent"])
def test_null_space_torque_does_not_reach_the_task(mode, master, slave, rng):
    q1, v1, q2, v2 = random_pair_state(rng)
    st = slave.update(q2, v2)
    inv = PassiveDecomposition(mode).decompose(master.update(q1, v1), st).slave
    tau = rng.normal(size=3)
    np.testing.assert_allclose(st.J @ inv.Jinv, np.eye(2), atol=1e-12)
    projected = inv.null_torque(st.v, tau, np.zeros(1))
    np.testing.assert_allclose(projected, inv.N @ tau, atol=1e-14)
    if mode == "consistent":  # dynamically consistent: no task acceleration
        np.testing.assert_allclose(st.J @ np.linalg.solve(st.M, projected), 0.0, atol=1e-10)
    else:  # kinematic: the torque is orthogonal to the Jacobian's row space
        np.testing.assert_allclose(st.J @ projected, 0.0, atol=1e-12)


def test_unknown_mode_names_the_valid_ones():
    from teleop.errors import ConfigError

    with pytest.raises(ConfigError, match="'paper', 'consistent'"):
        PassiveDecomposition("fast")


@pytest.mark.parametrize("mode", ["paper", "consistent"])
def test_inverses_are_damped_at_a_singularity(mode, master, slave):
    s1 = master.update(np.array([0.26, -0.37]))
    stretched = slave.update(np.zeros(3))  # all links along +X: rank-1 Jacobian
    d = PassiveDecomposition(mode).decompose(s1, stretched)
    assert d.slave.damped and d.damped and not d.master.damped
    assert np.all(np.isfinite(d.slave.Jinv)) and np.all(np.isfinite(d.slave.Mb))
    assert np.all(np.isfinite(d.Cbar)) and np.all(np.isfinite(d.S_inv))
    regular = PassiveDecomposition(mode).decompose(s1, slave.update(np.array([0.3, 1.0, 0.8])))
    assert not regular.damped
