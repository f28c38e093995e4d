"""The paper's robots as URDF: eqs. (39)-(46) at random configurations."""

from __future__ import annotations

import numpy as np
import pytest
from teleop.urdf import generate

K1, K2, K3, K4 = generate.K1, generate.K2, generate.K3, generate.K4


def eq42(q: np.ndarray) -> np.ndarray:
    l11, l12, lx, ly = 0.133, 0.133, 0.023, 0.168
    return np.array(
        [
            -l12 * np.cos(q[1]) + l11 * np.sin(q[0]) + lx,
            l11 * np.cos(q[0]) + l12 * np.sin(q[1]) - ly,
        ]
    )


def eq46(q: np.ndarray) -> np.ndarray:
    a1, a12, a123 = q[0], q[0] + q[1], q[0] + q[1] + q[2]
    return 0.127 * np.array(
        [np.cos(a1) + np.cos(a12) + np.cos(a123), np.sin(a1) + np.sin(a12) + np.sin(a123)]
    )


def eq39(q: np.ndarray) -> np.ndarray:
    m12 = K2 - 0.5 * K1 * np.sin(q[0] - q[1])
    return np.array([[K3, m12], [m12, K4]])


def test_master_forward_kinematics_is_eq42(master, rng):
    for _ in range(50):
        q = rng.uniform(-2.0, 2.0, 2)
        np.testing.assert_allclose(master.task_position(q), eq42(q), atol=1e-12, rtol=0)


def test_slave_forward_kinematics_is_eq46(slave, rng):
    for _ in range(50):
        q = rng.uniform(-np.pi, np.pi, 3)
        np.testing.assert_allclose(slave.task_position(q), eq46(q), atol=1e-12, rtol=0)


def test_master_uses_absolute_angles_with_two_dofs(master):
    assert (master.nq, master.nv) == (2, 2)
    assert master.joint_names == ["joint2", "joint3"]


def test_master_inertia_matches_eq39_but_for_k2(master, rng):
    for _ in range(50):
        q = rng.uniform(-2.0, 2.0, 2)
        diff = master.mass_matrix(q) - eq39(q)
        np.testing.assert_allclose(diff[[0, 1], [0, 1]], 0.0, atol=1e-12)
        np.testing.assert_allclose(diff[0, 1], -K2, atol=1e-12)


def test_slave_inertia_matches_eq43_within_2e4(slave, rng):
    worst = 0.0
    for _ in range(200):
        q = rng.uniform(-np.pi, np.pi, 3)
        worst = max(worst, np.abs(slave.mass_matrix(q) - generate.printed_slave_inertia(q)).max())
    assert worst <= 2e-4


def test_printed_slave_parameters_are_a_3r_arm_to_the_rounding():
    p = generate.P
    rounding = 1.5e-4  # printed to 4 decimals: 0.5e-4 + 2 x 0.5e-4
    assert p["p1"] == pytest.approx(2 * p["p6"], abs=rounding)
    assert p["p2"] == pytest.approx(2 * p["p7"], abs=rounding)


def test_generator_reproduces_the_shipped_files():
    here = generate.HERE
    assert (here / "phantom_omni_2dof.urdf").read_text() == generate.master_urdf()
    assert (here / "planar_3r.urdf").read_text() == generate.slave_urdf()
    assert (here / "phantom_omni_3dof.urdf").read_text() == generate.omni3_urdf()


def test_omni3_follows_the_published_kinematics(omni3, rng):
    for _ in range(20):
        t1, t2, t3 = rng.uniform(-0.7, 1.4, 3)
        reach = 0.133 * np.cos(t2) + 0.133 * np.sin(t3)
        expected = [reach * np.cos(t1), reach * np.sin(t1), 0.133 * np.sin(t2) - 0.133 * np.cos(t3)]
        np.testing.assert_allclose(
            omni3.task_position(np.array([t1, t2, t3])), expected, atol=1e-12
        )


def test_fitted_links_are_physical():
    for link in (*generate.master_links(), *generate.slave_links(generate.fit_slave_lumped())):
        assert link.mass > 0 and link.izz > 0


def test_master_coriolis_is_the_corrected_c1_not_eq40(master, rng):
    """docs/paper_models.md: the Christoffel-consistent C1 of eq. (39)'s inertia."""
    for _ in range(20):
        q, w = rng.uniform(-1.5, 1.5, 2), rng.uniform(-2.0, 2.0, 2)
        c = 0.5 * K1 * np.cos(q[0] - q[1])
        expected = np.array([[0.0, c * w[1]], [-c * w[0], 0.0]])
        np.testing.assert_allclose(master.update(q, w).C, expected, rtol=0, atol=1e-12)
