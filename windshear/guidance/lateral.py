"""Lateral loops, the same for every strategy (the paper controls only the elevator).

Wings level with the ailerons, yaw damper and sideslip suppression with the rudder. Sign
conventions of :mod:`windshear.symbolic.states`: positive aileron rolls right-wing-down,
positive rudder yaws nose-left (Cn_dr < 0).
"""


def aileron_command(phi_rad, p_rad_s, settings):
    """Aileron (rad) that levels the wings.

    Parameters
    ----------
    phi_rad : casadi.SX
        Bank angle, rad.
    p_rad_s : casadi.SX
        Roll rate, rad/s.
    settings : GuidanceSettings
        Holds the roll gains.
    """
    return -settings.roll_gain * phi_rad - settings.roll_rate_gain_s * p_rad_s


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
    """
    return settings.yaw_rate_gain_s * r_rad_s - settings.sideslip_gain * beta_rad
