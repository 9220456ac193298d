"""The pilot's filters sampled as their mean over a step (windshear.guidance.step_mean)."""

import math

import casadi as ca
import numpy as np
import pytest
from scipy import integrate
from scipy.integrate import solve_ivp
from scipy.linalg import expm

from windshear.guidance.neuromuscular import neuromuscular_derivative
from windshear.guidance.pade import pade_derivative, pade_output
from windshear.guidance.step_mean import step_mean_output


def _mean(derivative, output, state, dt):
    x = ca.SX.sym("x", len(state))
    value = step_mean_output(derivative, output, x, dt)
    return float(ca.Function("mean", [x], [value])(state))


@pytest.mark.parametrize("dt", [0.005, 0.01, 0.02])
def test_lag_mean_matches_the_exact_mean_of_a_first_order_lag(dt):
    tau, u, y0 = 0.15, 0.03, -0.01
    exact = u + (y0 - u) * tau / dt * (1 - math.exp(-dt / tau))
    value = _mean(lambda y: neuromuscular_derivative(y, u, tau), lambda y: y, [y0], dt)
    assert value == pytest.approx(exact, rel=1e-4)  # RK4's truncation at dt / tau <= 0.13
    # the step's start value, held, is off by the first order in dt
    assert abs(y0 - exact) > 100 * abs(value - exact)


@pytest.mark.parametrize("order, tau", [(1, 0.05), (2, 0.225), (3, 0.225)])
def test_pade_mean_matches_the_integral_of_its_output(order, tau):
    # a jump of the command at the step's start: the Pade's non-minimum-phase transient; order 1
    # (the paper's) at Table 1's shortest delay, whose pole 2 / tau is the fastest (RK4 at 0.4)
    u, dt = 0.26, 0.01
    state0 = np.zeros(order)

    def rhs(_, x):
        return np.array(ca.DM(pade_derivative(ca.DM(x), u, tau, order))).ravel()
    fine = solve_ivp(rhs, (0.0, dt), state0, dense_output=True, rtol=1e-11, atol=1e-13)
    times = np.linspace(0.0, dt, 2001)
    outputs = [float(pade_output(ca.DM(fine.sol(t)), u, tau, order)) for t in times]
    exact = integrate.trapezoid(outputs, times) / dt
    value = _mean(lambda x: pade_derivative(x, u, tau, order),
                  lambda x: pade_output(x, u, tau, order), state0, dt)
    assert value == pytest.approx(exact, abs=1e-3 * abs(u))
    start = float(pade_output(ca.DM(state0), u, tau, order))
    assert abs(start - exact) > 20 * abs(value - exact)  # the start value is the inverted jump


def test_mean_of_a_linear_filter_against_the_matrix_exponential():
    # x' = A x + b u, y = c x: the mean over the step from the augmented matrix exponential
    a = np.array([[0.0, 1.0], [-40.0, -9.0]])
    b, c, u, dt = np.array([0.0, 1.0]), np.array([3.0, -0.5]), 0.7, 0.01
    x0 = np.array([0.01, -0.2])
    augmented = np.zeros((4, 4))
    augmented[:2, :2], augmented[:2, 2], augmented[3, :2] = a, b * u, c
    end = expm(augmented * dt) @ np.array([*x0, 1.0, 0.0])
    value = _mean(lambda x: ca.mtimes(ca.DM(a), x) + ca.DM(b * u),
                  lambda x: ca.dot(ca.DM(c), x), x0, dt)
    assert value == pytest.approx(end[3] / dt, rel=1e-7)


@pytest.mark.slow
def test_the_default_step_stays_within_tolerance_of_a_finer_one_on_the_same_encounters(tmp_path):
    """A small study (30 samples, the pilot, pitch and altitude 30 m guidance: the case the coarse
    steps of windshear 0.5 biased most) at the default 0.01 s and at 0.005 s: every case's paired
    difference in P(crash) has an interval containing 0 and an exact McNemar p above 0.05, and the
    median |dh_min| is under 0.05 m (docs/validation.md's 500-sample study: 0.019 m at the
    default, 0.034 to 0.076 m for the unconverged loops). windshear 0.5's loop (0.02 s, filters
    sampled at the step's start) fails the same check on the same encounters."""
    from windshear.analyses.step_convergence import compare_runs
    from windshear.montecarlo import load_study_frame
    from windshear.montecarlo.study import run_study
    from windshear.study.config import config_from_dict

    raw = {"study": {"samples": 30, "seed": 20070301, "strategies": ["pitch", "altitude"],
                     "commanded_altitudes_m": [30], "pilot": [True]}}
    frames = {}
    for dt, sampling in ((0.005, "step_mean"), (0.01, "step_mean"), (0.02, "step_start")):
        config = config_from_dict({**raw, "simulation": {"time_step_s": dt,
                                                         "pilot_filter_sampling": sampling}})
        run_study(config, tmp_path / f"dt{dt}", backend="vm", threads=2, progress=False)
        frames[dt] = load_study_frame(tmp_path / f"dt{dt}")
    comparison = compare_runs(frames[0.005], frames[0.01])
    for case in comparison["cases"]:
        assert case["ci"][0] <= 0.0 <= case["ci"][1] and case["mcnemar_p"] > 0.05, case
    assert comparison["abs_dh_min_m"]["median"] < 0.05
    assert compare_runs(frames[0.005], frames[0.02])["abs_dh_min_m"]["median"] > 0.05
