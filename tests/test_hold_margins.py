"""The altitude-hold loop's linear analysis: linearisation checked against the nonlinear model."""

import casadi as ca
import numpy as np
import pytest

from windshear.guidance.hold_margins import HoldLoopPlant, hold_loop_margins, margin_table
from windshear.guidance.pilot import PilotParameters
from windshear.symbolic.integrators import rk4_step


def _swept_response(plant, omega, amplitude_deg=0.2, dt=0.01, periods=12):
    """P(j omega) measured on the *nonlinear* plant: a small sinusoid on theta_c, h fitted by a
    sinusoid plus a quadratic trend over the last half of the run."""
    amplitude_rad = np.radians(amplitude_deg)
    n_x = 13
    z = ca.SX.sym("z", n_x + plant.extra_trim.size)
    u = ca.SX.sym("theta_c")
    f = lambda state: plant.full_derivative(state[:n_x], state[n_x:], u)  # noqa: E731
    step = ca.Function("step", [z, u], [rk4_step(f, z, dt)])
    steps = int(round(periods * 2 * np.pi / omega / dt))
    t = np.arange(1, steps + 1) * dt
    inputs = plant.theta_trim_rad + amplitude_rad * np.sin(omega * (t - dt))
    z0 = np.concatenate([plant.x_trim, plant.extra_trim])
    h = np.array(step.mapaccum(steps)(z0, inputs[None, :]))[11] - plant.x_trim[11]
    keep = t > t[-1] / 2
    basis = np.column_stack([np.sin(omega * t), np.cos(omega * t), np.ones_like(t), t, t**2])
    coefficients, *_ = np.linalg.lstsq(basis[keep], h[keep], rcond=None)
    # h = a (Re P sin + Im P cos) for theta_c = a sin(omega t); half a step of phase from RK4's
    # zero-order hold of the input
    return (coefficients[0] + 1j * coefficients[1]) / amplitude_rad * np.exp(1j * omega * dt / 2)


@pytest.mark.slow
@pytest.mark.parametrize("pilot", [None, PilotParameters.mean()])
def test_linearisation_matches_a_frequency_sweep_of_the_nonlinear_plant(pilot):
    plant = HoldLoopPlant(pilot=pilot)
    for omega in (0.6, 1.3):  # around the hold loop's crossovers
        linear = plant.frequency_response(omega)[0]
        swept = _swept_response(plant, omega)
        assert abs(swept - linear) < 0.03 * abs(linear), omega


def test_the_pitch_loop_poles_are_those_eq_11_promises():
    plant = HoldLoopPlant()
    k1, k2 = plant.settings.ndi_k_theta1_1_s, plant.settings.ndi_k_theta2_1_s2
    expected = np.roots([1.0, k1, k2])
    poles = np.linalg.eigvals(plant.A)
    for root in expected:
        assert np.min(np.abs(poles - root)) < 1e-6


def test_margins_shrink_with_the_gains_and_with_the_pilot():
    rows = margin_table(scales=(0.5, 1.0, 2.0))
    alone = {r["scale"]: r for r in rows if r["pilot"] == "no pilot"}
    pilot = {r["scale"]: r for r in rows if r["pilot"] == "mean pilot"}
    for table in (alone, pilot):
        assert table[0.5]["phase_margin_deg"] > table[1.0]["phase_margin_deg"] > \
            table[2.0]["phase_margin_deg"]
    for scale in (0.5, 1.0, 2.0):
        assert pilot[scale]["phase_margin_deg"] < alone[scale]["phase_margin_deg"]
        assert pilot[scale]["gain_margin_db"] < alone[scale]["gain_margin_db"]
        # a negative margin is exactly a growing oscillation of the closed loop
        for table in (alone, pilot):
            row = table[scale]
            assert (row["gain_margin_db"] < 0) == (row["oscillatory_pole_max_real_1_s"] > 0)


def test_a_slower_pilot_loses_more_phase():
    slow = PilotParameters(reaction_delay_s=0.4, neuromuscular_lag_s=0.3,
                           altitude_noise_variance_m2=9.0, pitch_noise_variance_rad2=0.0,
                           motor_noise_variance_rad2=0.0)
    mean = hold_loop_margins(HoldLoopPlant(pilot=PilotParameters.mean()), 0.5, 0.5)
    slower = hold_loop_margins(HoldLoopPlant(pilot=slow), 0.5, 0.5)
    assert slower["phase_margin_deg"] < mean["phase_margin_deg"]
