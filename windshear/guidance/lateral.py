"""Lateral loops, the same for every strategy (the paper controls only the elevator).

On the approach the ailerons hold the runway centreline (a localizer loop: a bank command from
the lateral deviation and its rate, :func:`localizer_bank_command`); once the escape starts they
level the wings. The rudder damps yaw and suppresses sideslip throughout. Sign
conventions of :mod:`windshear.symbolic.states`: positive aileron rolls right-wing-down,
positive rudder yaws nose-left (Cn_dr < 0).
"""


import casadi as ca

from windshear.base.units import STANDARD_GRAVITY_M_S2

__all__ = ["aileron_command", "localizer_bank_command", "rudder_command"]


def aileron_command(phi_rad, p_rad_s, settings, bank_command_rad=0.0):
    """Aileron (rad) that holds the commanded bank (wings level by default).

    Parameters
    ----------
    phi_rad : casadi.SX
        Bank angle, rad.
    p_rad_s : casadi.SX
        Roll rate, rad/s.
    settings : GuidanceSettings
        Holds the roll gains.
    bank_command_rad : casadi.SX or float
        Commanded bank, rad.

    Returns
    -------
    casadi.SX
        Aileron, rad.
    """
    return (-settings.roll_gain * (phi_rad - bank_command_rad)
            - settings.roll_rate_gain_s * p_rad_s)


def localizer_bank_command(y_m, y_rate_m_s, settings):
    """Bank (rad) that brings the aircraft back to the centreline y = 0.

    In a coordinated turn the lateral acceleration is about ``g tan(phi)``, so the command
    ``phi_c = -(omega^2 y + 2 zeta omega dy/dt) / g`` makes the deviation a second-order response
    of ``localizer_frequency_rad_s`` and damping 0.7, limited to ``localizer_bank_max_rad``.

    Parameters
    ----------
    y_m : casadi.SX
        Lateral deviation from the centreline, m (east positive).
    y_rate_m_s : casadi.SX
        Its rate, m/s.
    settings : GuidanceSettings
        Holds the loop's frequency and bank limit.

    Returns
    -------
    casadi.SX
        Bank command, rad.
    """
    omega = settings.localizer_frequency_rad_s
    command = -(omega**2 * y_m + 2.0 * 0.7 * omega * y_rate_m_s) / STANDARD_GRAVITY_M_S2
    limit = settings.localizer_bank_max_rad
    return ca.fmin(ca.fmax(command, -limit), limit)


def rudder_command(r_rad_s, beta_rad, settings):
    """Rudder (rad): yaw damping and sideslip suppression.

    Parameters
    ----------
    r_rad_s : casadi.SX
        Yaw rate, rad/s.
    beta_rad : casadi.SX
        Sideslip, rad.
    settings : GuidanceSettings
        Holds the yaw-rate and sideslip gains.

    Returns
    -------
    casadi.SX
        Rudder, rad.
    """
    return settings.yaw_rate_gain_s * r_rad_s - settings.sideslip_gain * beta_rad
