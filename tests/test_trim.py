import math

import numpy as np
import pytest

from windshear.symbolic.integrators import rk4_step_function, simulate_fixed_step
from windshear.symbolic.states import OUTPUT_INDEX
from windshear.symbolic.trim import TrimError, trim_glide_path

CALM = [0.0, 0.0, 2000.0, 0.0, 0.0]


@pytest.mark.parametrize("speed, wind", [(75.0, (0.0, 0.0, 0.0)), (68.0, (-9.0, 3.0, 0.6)),
                                         (90.0, (5.0, 0.0, -1.0))])
def test_trim_is_an_equilibrium_of_the_model(aircraft, speed, wind):
    # checked on the model itself, not on the solver's own residual: the body accelerations and
    # rates vanish, and the ground path descends at 3 deg
    import casadi as ca

    from windshear.symbolic.kinematics import body_to_ned

    trim = trim_glide_path(aircraft, speed, math.radians(-3.0), altitude_m=180.0,
                           wind_ned_m_s=wind)
    x_dot = np.array(ca.evalf(aircraft.derivatives(
        ca.DM(trim.state), ca.DM(trim.controls), ca.DM(wind), ca.DM.zeros(3, 3)))).ravel()
    assert np.max(np.abs(x_dot[0:6])) < 1e-7
    assert x_dot[12] == pytest.approx(0.0, abs=1e-6)  # thrust at its command
    velocity_ned = np.array(ca.evalf(body_to_ned(*trim.state[6:9]))) @ trim.state[0:3]
    ground_gamma = math.atan2(-velocity_ned[2], math.hypot(velocity_ned[0], velocity_ned[1]))
    assert ground_gamma == pytest.approx(math.radians(-3.0), abs=1e-9)
    air = trim.state[0:3] - np.array(ca.evalf(body_to_ned(*trim.state[6:9]))).T @ np.array(wind)
    assert np.linalg.norm(air) == pytest.approx(speed, abs=1e-9)
    assert 0.0 < trim.throttle < 1.0


def test_matches_the_data_sheet_check_point(aircraft):
    # the data sheet's own trim check (free air, sea-level density): alpha ~ 5.3 deg, CL ~ 1.41,
    # elevator ~ -3.3 deg, ~33 % thrust
    from windshear.symbolic.aircraft import Aircraft

    free_air = Aircraft(aircraft.airframe, ground_effect=False)
    trim = trim_glide_path(free_air, 75.0, math.radians(-3.0))
    assert math.degrees(trim.alpha_rad) == pytest.approx(5.3, abs=0.1)
    assert math.degrees(trim.elevator_rad) == pytest.approx(-3.3, abs=0.1)
    assert trim.state[12] == pytest.approx(0.33 * 4 * 193497.6 * 0.94, rel=0.05)


def test_trimmed_aircraft_holds_its_glide_path_for_60_s(aircraft, dynamics, outputs):
    """Controls frozen at trim, still air. The trim is an exact equilibrium; the only disturbance
    is the density rising as the aircraft descends (drho/dh / rho = -9.6e-5 per m at 1000 m).
    The extra lift accelerates it upward by g k |h_dot| t, so after 5 s it is at most
    g k |h_dot| t^3 / 6 = 8 cm above the ideal path (speed loss lowers this): bound 0.1 m.
    Over 60 s the only disturbance is the density rising by 2.3 % over the 235 m descent: more
    lift at the same speed flattens the path (a phugoid-like drift, no controller to hold the
    slope). Physical bounds for that drift: altitude within 20 m of the ideal path (0.5 % of the
    4.5 km flown), airspeed within 1.5 m/s, flight-path angle within 0.5 deg."""
    gamma = math.radians(-3.0)
    trim = trim_glide_path(aircraft, 75.0, gamma, altitude_m=1000.0)
    dt = 0.02
    history = simulate_fixed_step(rk4_step_function(dynamics, dt), trim.state, 3000,
                                  trim.controls, CALM)
    t = np.arange(history.shape[0]) * dt
    ground_speed = 75.0  # still air: airspeed = ground speed
    ideal_altitude = 1000.0 + ground_speed * math.sin(gamma) * t
    deviation = np.abs(history[:, 11] - ideal_altitude)
    assert np.max(deviation[t <= 5.0]) < 0.1
    assert np.max(deviation) < 20.0
    y = np.array(outputs.map(history.shape[0])(history.T, trim.controls, CALM))
    assert np.max(np.abs(y[OUTPUT_INDEX["airspeed_m_s"]] - 75.0)) < 1.5
    assert np.max(np.abs(y[OUTPUT_INDEX["gamma_ground_rad"]] - gamma)) < math.radians(0.5)
    assert np.max(np.abs(history[:, 6])) < 1e-9  # wings stay level


def test_below_stall_speed_is_a_clear_error(aircraft):
    with pytest.raises(TrimError, match="exceeds CL_max"):
        trim_glide_path(aircraft, 40.0, altitude_m=300.0)


def test_thrust_out_of_range_is_a_clear_error(aircraft):
    with pytest.raises(TrimError, match="thrust out of range"):
        trim_glide_path(aircraft, 200.0, altitude_m=300.0)  # drag about 1.3 MN, thrust 0.73
    with pytest.raises(TrimError, match="thrust out of range"):
        trim_glide_path(aircraft, 75.0, math.radians(12.0), altitude_m=300.0)


@pytest.mark.parametrize("microburst", [[2.0, 2.0, 2000.0, -1500.0, 0.0],
                                   [3.0, 1.0, 1500.0, -2600.0, 300.0]])
def test_symbolic_jacobians_against_finite_differences(aircraft, dynamics, microburst):
    import casadi as ca

    trim = trim_glide_path(aircraft, 75.0, math.radians(-3.0), altitude_m=150.0,
                           x_m=-2400.0)
    x0 = trim.state + np.array([1.0, 0.5, -0.4, 0.01, -0.02, 0.015, 0.05, 0.02, 0.03,
                                0.0, 30.0, 0.0, 5000.0])
    u0 = trim.controls + np.array([0.01, 0.02, -0.01, 0.1])
    x, u = ca.SX.sym("x", 13), ca.SX.sym("u", 4)
    jac = ca.Function("dynamics_jacobian", [x, u],
                      [ca.jacobian(dynamics(x, u, microburst), ca.vertcat(x, u))])
    analytic = np.array(jac(x0, u0))
    z0 = np.concatenate([x0, u0])
    scale = np.maximum(np.abs(z0), 1.0) * 1e-6
    numeric = np.zeros_like(analytic)
    for k in range(z0.size):
        dz = np.zeros_like(z0)
        dz[k] = scale[k]
        plus = np.array(dynamics((z0 + dz)[:13], (z0 + dz)[13:], microburst)).ravel()
        minus = np.array(dynamics((z0 - dz)[:13], (z0 - dz)[13:], microburst)).ravel()
        numeric[:, k] = (plus - minus) / (2.0 * scale[k])
    np.testing.assert_allclose(analytic, numeric, rtol=1e-5, atol=1e-7 * np.abs(analytic).max())
