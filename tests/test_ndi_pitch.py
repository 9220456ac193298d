"""The NDI pitch law: its terms against the model, and the closed-loop law (11)."""

import math

import casadi as ca
import numpy as np
import pytest

from windshear.guidance.ndi_pitch import ndi_elevator_command, ndi_terms_function
from windshear.guidance.settings import GuidanceSettings
from windshear.symbolic.integrators import rk4_step
from windshear.symbolic.trim import trim_glide_path


def theta_dot(x):
    return x[4] * math.cos(x[6]) - x[5] * math.sin(x[6])


def test_terms_against_finite_differences_of_the_model(aircraft):
    f_wind = aircraft.wind_dynamics_function()
    terms = ndi_terms_function(aircraft)
    trim = trim_glide_path(aircraft, 75.0, math.radians(-3.0), altitude_m=200.0)
    x = trim.state + np.array([0.5, 1.0, -0.3, 0.02, 0.03, -0.01, 0.1, 0.05, 0.02,
                               0, 0, 0, 1e4])
    wind = np.array([-6.0, 2.0, 1.5])
    zero = np.zeros((3, 3))
    f0, fe = (float(v) for v in terms(x, trim.controls, wind))
    for elevator in (-0.1, 0.0, 0.15):
        u = trim.controls.copy()
        u[0] = elevator
        x_dot = np.array(f_wind(x, u, wind, zero)).ravel()
        h = 1e-6
        numeric = (theta_dot(x + h * x_dot) - theta_dot(x - h * x_dot)) / (2 * h)
        assert f0 + fe * elevator == pytest.approx(numeric, rel=1e-6, abs=1e-9)
    assert fe < 0.0  # trailing-edge-down elevator pitches the nose down


def test_unsaturated_closed_loop_follows_eq_11(aircraft):
    settings = GuidanceSettings()
    k1, k2 = settings.ndi_k_theta1_1_s, settings.ndi_k_theta2_1_s2
    f = aircraft.wind_dynamics_function()
    terms = ndi_terms_function(aircraft)
    x_sym = ca.SX.sym("x", 13)
    u_sym = ca.SX.sym("u", 4)
    theta_c = ca.SX.sym("theta_c")
    f0, fe = terms(x_sym, u_sym, ca.DM.zeros(3))
    td = x_sym[4] * ca.cos(x_sym[6]) - x_sym[5] * ca.sin(x_sym[6])
    elevator = ndi_elevator_command(f0, fe, x_sym[7], td, theta_c, k1, k2)
    controls = ca.vertcat(elevator, u_sym[1:4])
    dt = 0.002
    x_next = rk4_step(lambda s: f(s, controls, ca.DM.zeros(3), ca.DM.zeros(3, 3)), x_sym, dt)
    step = ca.Function("step", [x_sym, u_sym, theta_c], [x_next, elevator])

    trim = trim_glide_path(aircraft, 75.0, math.radians(-3.0), altitude_m=500.0)
    step_size = math.radians(1.0)
    target = trim.theta_rad + step_size
    x = trim.state.copy()
    errors, elevators = [], []
    for _ in range(2000):  # 4 s
        x_new, de = step(x, trim.controls, target)
        errors.append(x[7] - target)
        elevators.append(float(de))
        x = np.array(x_new).ravel()
    t = np.arange(2000) * dt
    # e'' + k1 e' + k2 e = 0, e(0) = -step, e'(0) = 0 (zeta = 0.8: underdamped)
    wn = math.sqrt(k2)
    zeta = k1 / (2 * wn)
    wd = wn * math.sqrt(1 - zeta**2)
    analytic = -step_size * np.exp(-zeta * wn * t) * (np.cos(wd * t)
                                                      + zeta * wn / wd * np.sin(wd * t))
    assert max(abs(e) for e in elevators) < math.radians(20.0)  # stayed unsaturated
    np.testing.assert_allclose(errors, analytic, atol=2e-3 * step_size)
