"""The RK4 stage loop: the classical tableau, checked on closed forms (linear ODE, quadrature)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from teleop.plants.rk4 import rk4_sums

K, C, TAU = 4.0, 0.3, 0.7  # stiffness [1/s^2], damping [1/s], held force [rad/s^2]


def _euclidean(q, v, dt):
    return q + v * dt


def _oscillator(t, q, v):
    """qdd = -K q - C v + TAU and the power TAU v per coordinate (its work a further state)."""
    return -K * q - C * v + TAU, TAU * v


def _step(rates, t, q, v, h):
    sums = rk4_sums(rates, _euclidean, t, q, v, h, rates(t, q, v))
    q1 = _euclidean(q, sums.velocity / 6.0, h)
    return q1, v + h * sums.acceleration / 6.0, h * sums.power / 6.0


@pytest.mark.parametrize("h", [1e-3, 0.05, 0.4])
def test_a_linear_system_steps_by_the_fourth_order_taylor_polynomial_of_exp_hA(h):
    # y = (q, v, W, 1): qdot = v, vdot = -K q - C v + TAU, Wdot = TAU v; RK4 on y' = A y is
    # y+ = (I + hA + (hA)^2/2 + (hA)^3/6 + (hA)^4/24) y.
    A = np.array([[0, 1, 0, 0], [-K, -C, 0, TAU], [0, TAU, 0, 0], [0, 0, 0, 0]], float)
    hA = h * A
    poly = sum(np.linalg.matrix_power(hA, k) / math.factorial(k) for k in range(5))
    q, v = np.array([0.3, -0.2]), np.array([0.5, 1.1])
    q1, v1, work = _step(_oscillator, 0.2, q, v, h)
    for i in range(2):
        expected = poly @ np.array([q[i], v[i], 0.0, 1.0])
        np.testing.assert_allclose([q1[i], v1[i]], expected[:2], rtol=1e-13, atol=1e-15)
    expected_work = sum((poly @ np.array([q[i], v[i], 0.0, 1.0]))[2] for i in range(2))
    assert work.sum() == pytest.approx(expected_work, rel=1e-13, abs=1e-16)


def test_the_stages_sit_at_t_t_half_t_half_and_t_plus_h_like_simpsons_rule():
    # qdd = f(t) alone: RK4's velocity is Simpson's rule, h (f(t) + 4 f(t + h/2) + f(t + h))/6
    def rates(t, q, v):
        return np.array([math.cos(3.0 * t)]), 0.0

    t, h = 0.4, 0.1
    _, v1, _ = _step(rates, t, np.zeros(1), np.zeros(1), h)
    simpson = h * (math.cos(3 * t) + 4 * math.cos(3 * (t + h / 2)) + math.cos(3 * (t + h))) / 6
    assert v1[0] == pytest.approx(simpson, rel=1e-15)


def test_the_local_error_falls_as_the_fifth_power_of_the_step():
    # qdd = -q from (1, 0): exact q(h) = cos h, v(h) = -sin h
    def rates(t, q, v):
        return -q, 0.0

    errors = []
    for h in (0.2, 0.1):
        q1, v1, _ = _step(rates, 0.0, np.ones(1), np.zeros(1), h)
        errors.append(math.hypot(q1[0] - math.cos(h), v1[0] + math.sin(h)))
    assert 2**5 * 0.8 < errors[0] / errors[1] < 2**5 * 1.2


def test_the_configuration_is_moved_by_the_integrate_callable_only():
    calls = []

    def integrate(q, v, dt):
        calls.append((q.copy(), v.copy(), dt))
        return q + v * dt

    q, v, h = np.array([1.0]), np.array([2.0]), 0.1
    a = np.array([-1.0])
    rk4_sums(lambda t, qs, vs: (a, 0.0), integrate, 0.0, q, v, h, (a, 0.0))
    # stage c integrates from q along the previous stage's velocity: v, then v + c h a
    assert [dt for _, _, dt in calls] == [0.05, 0.05, 0.1]
    np.testing.assert_allclose([w[0] for _, w, _ in calls], [2.0, 1.95, 1.95])
    assert all(start[0] == 1.0 for start, _, _ in calls) and q[0] == 1.0
