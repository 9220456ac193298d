import casadi as ca
import numpy as np
import pytest

from windshear.guidance.pade import (
    pade_derivative,
    pade_output,
    pade_steady_state,
)
from windshear.symbolic.integrators import rk4_step


def state_space(order, tau):
    """(A, B, C, D) of the implemented realisation, read off by differentiation."""
    x = ca.SX.sym("x", order)
    u = ca.SX.sym("u")
    dx = pade_derivative(x, u, tau, order)
    y = pade_output(x, u, tau, order)
    f = ca.Function("ss", [x, u], [ca.jacobian(dx, x), ca.jacobian(dx, u), ca.jacobian(y, x),
                                   ca.jacobian(y, u)])
    return [np.array(m) for m in f(np.zeros(order), 0.0)]


@pytest.mark.parametrize("tau", [0.05, 0.225, 0.6])
def test_first_order_frequency_response_is_eq_1(tau):
    a, b, c, d = state_space(1, tau)
    for omega in (0.1, 1.0, 5.0, 30.0):
        s = 1j * omega
        implemented = (c @ np.linalg.solve(s * np.eye(1) - a, b) + d).item()
        assert implemented == pytest.approx((1 - tau * s / 2) / (1 + tau * s / 2), rel=1e-12)
        assert abs(implemented) == pytest.approx(1.0)  # all-pass


@pytest.mark.parametrize("order", [2, 3, 5])
def test_higher_orders_match_the_pade_formula_and_approach_the_delay(order):
    # the reference is python-control's own Pade approximation, not our coefficients
    import control

    tau = 0.3
    a, b, c, d = state_space(order, tau)
    numerator, denominator = control.pade(tau, order)
    for omega in (0.5, 2.0, 8.0):
        s = 1j * omega
        implemented = (c @ np.linalg.solve(s * np.eye(order) - a, b) + d).item()
        assert implemented == pytest.approx(np.polyval(numerator, s) / np.polyval(denominator, s),
                                            rel=1e-10)
    # at low frequency the phase approaches that of exp(-tau s)
    s = 1j * 2.0
    implemented = (c @ np.linalg.solve(s * np.eye(order) - a, b) + d).item()
    assert np.angle(implemented) == pytest.approx(-2.0 * tau, abs=1e-3)


def test_first_order_step_response():
    tau, dt = 0.225, 1e-3
    x = np.array(ca.evalf(pade_steady_state(0.0, tau, 1))).ravel()
    times = np.arange(1, 1001) * dt
    outputs = []
    for _ in times:
        x = np.array(ca.evalf(rk4_step(lambda s: pade_derivative(s, 1.0, tau, 1), ca.DM(x),
                                       dt))).ravel()
        outputs.append(float(ca.evalf(pade_output(ca.DM(x), 1.0, tau, 1))))
    # (1 - tau s/2)/(1 + tau s/2) step: y(t) = 1 - 2 exp(-2 t / tau)
    np.testing.assert_allclose(outputs, 1 - 2 * np.exp(-2 * times / tau), atol=1e-9)


def test_steady_state_passes_the_input():
    for order in (1, 2, 4):
        x = pade_steady_state(0.7, 0.2, order)
        assert float(ca.evalf(pade_output(x, 0.7, 0.2, order))) == pytest.approx(0.7)
        assert np.allclose(np.array(ca.evalf(pade_derivative(x, 0.7, 0.2, order))), 0.0)
