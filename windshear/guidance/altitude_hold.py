"""Altitude-hold controller, eqs. (13)-(14): a PID on the altitude error, filtered.

``theta_c_dot + K_uc theta_c = K_uc u_c`` (13),
``u_c = K_ph dh + K_dh d(dh)/dt + K_ih integral(dh)`` (14), ``dh = h_c - h``.

The gains are the settings' ``hold_kp_rad_m``, ``hold_kd_rad_s_m``, ``hold_ki_rad_m_s`` times a
per-run scale ``(s_pi, s_d)``: ``s_pi`` multiplies K_ph and K_ih together (the PI zero stays where
it is), ``s_d`` multiplies K_dh. The paper gives none of these gains; the scales let one compiled
loop fly every candidate of their identification (:mod:`windshear.montecarlo.calibration`).
"""


def hold_pid(altitude_error_m, altitude_error_rate_m_s, altitude_error_integral_m_s, settings,
             scale_pi=1.0, scale_d=1.0):
    """u_c of eq. (14), rad."""
    s = settings
    return (scale_pi * (s.hold_kp_rad_m * altitude_error_m
                        + s.hold_ki_rad_m_s * altitude_error_integral_m_s)
            + scale_d * s.hold_kd_rad_s_m * altitude_error_rate_m_s)


def hold_filter_derivative(theta_c_rad, u_c_rad, settings):
    """theta_c_dot of eq. (13), rad/s."""
    return settings.hold_filter_gain_1_s * (u_c_rad - theta_c_rad)


def bumpless_integral(theta_c_rad, altitude_error_m, altitude_error_rate_m_s, settings,
                      scale_pi=1.0, scale_d=1.0):
    """Integral state (m s) that makes u_c equal the current pitch command (bumpless engagement)."""
    s = settings
    return ((theta_c_rad - scale_d * s.hold_kd_rad_s_m * altitude_error_rate_m_s) / scale_pi
            - s.hold_kp_rad_m * altitude_error_m) / s.hold_ki_rad_m_s
