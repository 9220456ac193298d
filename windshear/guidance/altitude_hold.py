"""Altitude-hold controller, eqs. (13)-(14): a PID on the altitude error, filtered.

``theta_c_dot + K_uc theta_c = K_uc u_c`` (13),
``u_c = K_ph dh + K_dh d(dh)/dt + K_ih integral(dh)`` (14), ``dh = h_c - h``.

The gains are the settings' ``hold_kp_rad_m``, ``hold_kd_rad_s_m``, ``hold_ki_rad_m_s`` times a
per-run scale ``(s_pi, s_d)``: ``s_pi`` multiplies K_ph and K_ih together (the PI zero stays where
it is), ``s_d`` multiplies K_dh. The paper gives none of these gains; the scales let one compiled
loop fly every candidate of their identification (:mod:`windshear.analyses.calibration`).
"""

__all__ = ["hold_pid", "hold_filter_derivative", "bumpless_integral"]


def hold_pid(altitude_error_m, altitude_error_rate_m_s, altitude_error_integral_m_times_s, settings,
             scale_pi=1.0, scale_d=1.0):
    """u_c of eq. (14), rad.

    Parameters
    ----------
    altitude_error_m : casadi.SX
        h_c minus the observed altitude, m.
    altitude_error_rate_m_s : casadi.SX
        Its rate, m/s.
    altitude_error_integral_m_times_s : casadi.SX
        Its integral, m s.
    settings : GuidanceSettings
        Holds K_ph (rad/m), K_dh (rad s/m) and K_ih (rad/(m s)).
    scale_pi : float or casadi.SX
        Factor on K_ph and K_ih (the run's gain scale s_pi).
    scale_d : float or casadi.SX
        Factor on K_dh (s_d).

    Returns
    -------
    casadi.SX
        u_c, rad.
    """
    s = settings
    return (scale_pi * (s.hold_kp_rad_m * altitude_error_m
                        + s.hold_ki_rad_m_s * altitude_error_integral_m_times_s)
            + scale_d * s.hold_kd_rad_s_m * altitude_error_rate_m_s)


def hold_filter_derivative(theta_c_rad, u_c_rad, settings):
    """theta_c_dot of eq. (13), rad/s.

    Parameters
    ----------
    theta_c_rad : casadi.SX
        Filtered pitch command, rad.
    u_c_rad : casadi.SX
        Its input, the PID output of eq. (14), rad.
    settings : GuidanceSettings
        Holds the filter gain K_uc, 1/s.

    Returns
    -------
    casadi.SX
        theta_c_dot, rad/s.
    """
    return settings.hold_filter_gain_1_s * (u_c_rad - theta_c_rad)


def bumpless_integral(theta_c_rad, altitude_error_m, altitude_error_rate_m_s, settings,
                      scale_pi=1.0, scale_d=1.0):
    """Integral state (m s) that makes u_c equal the current pitch command (bumpless engagement).

    Parameters
    ----------
    theta_c_rad : casadi.SX
        The pitch command when the hold engages, rad.
    altitude_error_m : casadi.SX
        Altitude error then, m.
    altitude_error_rate_m_s : casadi.SX
        Its rate, m/s.
    settings : GuidanceSettings
        Holds the hold gains.
    scale_pi, scale_d : float or casadi.SX
        The run's gain scales (as in :func:`hold_pid`).

    Returns
    -------
    casadi.SX
        The integral state, m s.
    """
    s = settings
    return ((theta_c_rad - scale_d * s.hold_kd_rad_s_m * altitude_error_rate_m_s) / scale_pi
            - s.hold_kp_rad_m * altitude_error_m) / s.hold_ki_rad_m_s
