"""Stall-prevention mode, Sec. II.C.4.

Triggered when the airspeed is below the stall speed AND the angle of attack is above alpha_max;
the pilot then commands 70 % of the current pitch and holds it until both airspeed and angle of
attack have left their stall regions. The raw latch below is what the instruments say; the pilot
acts on it after the pure reaction delay (:mod:`windshear.guidance.discrete_delay`).
"""

import casadi as ca

__all__ = ["stall_latch"]


def stall_latch(previous_latch, airspeed_m_s, alpha_rad, stall_speed_m_s, alpha_max_rad):
    """New latch value: set when both conditions hold, cleared when neither holds.

    Parameters
    ----------
    previous_latch : casadi.SX
        The latch (0/1) before this step.
    airspeed_m_s : casadi.SX
        Observed airspeed, m/s.
    alpha_rad : casadi.SX
        Observed angle of attack, rad.
    stall_speed_m_s : float
        Trigger speed, m/s.
    alpha_max_rad : float
        Trigger angle of attack, rad.

    Returns
    -------
    casadi.SX
        The latch, 0 or 1.
    """
    both = ca.logic_and(airspeed_m_s < stall_speed_m_s, alpha_rad > alpha_max_rad)
    neither = ca.logic_and(airspeed_m_s >= stall_speed_m_s, alpha_rad <= alpha_max_rad)
    return ca.if_else(both, 1.0, ca.if_else(neither, 0.0, previous_latch))
