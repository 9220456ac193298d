"""Climb-rate controller, eq. (12): the pitch that gives a commanded climb rate."""

import casadi as ca

__all__ = ["climb_rate_pitch_command", "scheduled_climb_rate"]


def climb_rate_pitch_command(alpha_rad, airspeed_m_s, climb_rate_command_m_s):
    """theta_c = alpha + asin(h_dot_c / V) (12), rad; negative h_dot_c descends.

    The ratio is clipped to [-0.5, 0.5] (30 deg of flight path) so that the arcsine exists
    when the airspeed collapses.

    Parameters
    ----------
    alpha_rad : casadi.SX
        Angle of attack, rad.
    airspeed_m_s : casadi.SX
        Airspeed, m/s.
    climb_rate_command_m_s : casadi.SX
        Commanded climb rate h_dot_c, m/s.

    Returns
    -------
    casadi.SX
        theta_c, rad.
    """
    ratio = ca.fmin(ca.fmax(climb_rate_command_m_s / airspeed_m_s, -0.5), 0.5)
    return alpha_rad + ca.asin(ratio)


def scheduled_climb_rate(altitude_error_m, gain_1_s, max_rate_m_s):
    """Rate mode of altitude guidance (Sec. IV.D): h_dot_c = clip(K (h_c - h), +-max), m/s.

    The commanded rate shrinks as the altitude approaches h_c and is zero at h_c; the same law
    climbs back to h_c after a stall-prevention dip.

    Parameters
    ----------
    altitude_error_m : casadi.SX
        h_c minus the observed altitude, m.
    gain_1_s : float
        K, 1/s.
    max_rate_m_s : float
        Largest commanded rate, m/s.

    Returns
    -------
    casadi.SX
        h_dot_c, m/s.
    """
    return ca.fmin(ca.fmax(gain_1_s * altitude_error_m, -max_rate_m_s), max_rate_m_s)
