"""Nonlinear-dynamic-inversion pitch-angle controller, eqs. (2)-(11).

``theta_ddot = f_theta0 + f_theta_e * delta_e`` is obtained from the symbolic aircraft model by
differentiation, not typed in: theta_dot = q cos(phi) - r sin(phi) (Euler kinematics), so
theta_ddot = q_dot cos(phi) - r_dot sin(phi) - (q sin(phi) + r cos(phi)) phi_dot, with q_dot,
r_dot from the moment equations. ``f_theta_e = d theta_ddot / d delta_e`` (a symbolic Jacobian)
and ``f_theta0 = theta_ddot`` at delta_e = 0; theta_ddot is affine in delta_e because the
elevator enters the moments linearly (eqs. 4-7 are the special case of the paper's model).

As the paper notes, the controller uses the *ground-relative* rates p, q, r (the states): the
pilot cannot sense the air mass's rotation, so the controller's model sets the wind gradients to
zero (air data V, alpha, beta still come from the measured air-relative velocity).

Control law (2)-(3): ``delta_e = (u_theta - f_theta0) / f_theta_e``,
``u_theta = theta_c_ddot - K1 (theta_dot - theta_c_dot) - K2 (theta - theta_c)``; unsaturated,
the pitch error obeys (11): ``e'' + K1 e' + K2 e = 0``.
"""

from __future__ import annotations

import casadi as ca

from windshear.symbolic.aircraft import Aircraft
from windshear.symbolic.kinematics import euler_rates

__all__ = ["pitch_acceleration", "ndi_terms_function", "ndi_elevator_command"]


def pitch_acceleration(aircraft: Aircraft, x, u, wind_ned, wind_jacobian_ned):
    """theta_ddot (rad/s^2) of the full model, as a CasADi expression.

    Parameters
    ----------
    aircraft : windshear.symbolic.aircraft.Aircraft
        The symbolic aircraft.
    x : casadi.SX (13,)
        Aircraft state.
    u : casadi.SX (4,)
        Controls.
    wind_ned : casadi.SX (3,)
        Wind at the aircraft, NED, m/s.
    wind_jacobian_ned : casadi.SX (3, 3)
        Its gradient, 1/s.

    Returns
    -------
    casadi.SX
        theta_ddot, rad/s^2.
    """
    x_dot = aircraft.derivatives(x, u, wind_ned, wind_jacobian_ned, saturate=False)
    phi, p, q, r = x[6], x[3], x[4], x[5]
    phi_dot, _, _ = euler_rates(phi, x[7], p, q, r)
    return x_dot[4] * ca.cos(phi) - x_dot[5] * ca.sin(phi) - (q * ca.sin(phi) + r * ca.cos(phi)) * phi_dot


def ndi_terms_function(aircraft: Aircraft) -> ca.Function:
    """``ndi_terms(x, u, wind_ned) -> (f_theta0, f_theta_e)`` with the wind gradients unknown (0).

    u[0] (the elevator) is ignored: the terms are evaluated at delta_e = 0 and differentiated.

    Parameters
    ----------
    aircraft : windshear.symbolic.aircraft.Aircraft
        The symbolic aircraft whose pitch acceleration is inverted.

    Returns
    -------
    casadi.Function
        The two NDI terms, from the symbolic Jacobian.
    """
    x = ca.SX.sym("x", 13)
    u = ca.SX.sym("u", 4)
    wind = ca.SX.sym("wind_ned_m_s", 3)
    elevator = ca.SX.sym("elevator_rad")
    controls = ca.vertcat(elevator, u[1:4])
    theta_ddot = pitch_acceleration(aircraft, x, controls, wind, ca.SX.zeros(3, 3))
    f_theta_e = ca.jacobian(theta_ddot, elevator)
    f_theta0 = ca.substitute(theta_ddot, elevator, 0.0)
    f_theta_e = ca.substitute(f_theta_e, elevator, 0.0)
    return ca.Function("ndi_pitch_terms", [x, u, wind], [f_theta0, f_theta_e],
                       ["x", "u", "wind_ned_m_s"], ["f_theta0_rad_s2", "f_theta_e_rad_s2"])


def ndi_elevator_command(f_theta0, f_theta_e, theta_rad, theta_dot_rad_s, theta_c_rad,
                         k_theta1, k_theta2, theta_c_dot=0.0, theta_c_ddot=0.0):
    """Elevator command (rad) of eqs. (2)-(3).

    Parameters
    ----------
    f_theta0 : casadi.SX
        theta_ddot at zero elevator, rad/s^2.
    f_theta_e : casadi.SX
        d theta_ddot / d elevator, 1/s^2.
    theta_rad, theta_dot_rad_s : casadi.SX
        Observed pitch (rad) and pitch rate (rad/s).
    theta_c_rad : casadi.SX
        Pitch command, rad.
    k_theta1 : float
        K_theta1, 1/s.
    k_theta2 : float
        K_theta2, 1/s^2.
    theta_c_dot, theta_c_ddot : casadi.SX or float
        Rate (rad/s) and acceleration (rad/s^2) of the command (feedforward).

    Returns
    -------
    casadi.SX
        Elevator command, rad.
    """
    u_theta = (theta_c_ddot - k_theta1 * (theta_dot_rad_s - theta_c_dot)
               - k_theta2 * (theta_rad - theta_c_rad))
    return (u_theta - f_theta0) / f_theta_e
