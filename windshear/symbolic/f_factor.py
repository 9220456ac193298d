"""The F-factor of Bowles: the wind's loss of specific excess thrust along the flight path.

``F = (dW_x/dt) / g - W_h / V`` (docs/paper-errata.md; Bowles, NASA TM-102640, 1990), with W_x the
tailwind component along the ground track, W_h the vertical wind (up positive) and V the
airspeed. The rate dW_x/dt is the rate the aircraft experiences in the stationary field, the
spatial Jacobian times the ground velocity: ``dW/dt = J_ned v_ned``. Positive F means lost
performance (increasing tailwind, downdraft).
"""

import casadi as ca

from windshear.base.units import STANDARD_GRAVITY_M_S2

__all__ = ["f_factor_expression"]


def f_factor_expression(velocity_ned_m_s, wind_ned_m_s, wind_jacobian_ned_1_s, airspeed_m_s):
    """F-factor (dimensionless) as a CasADi expression.

    Parameters
    ----------
    velocity_ned_m_s : casadi.SX (3,)
        Ground-relative velocity, NED, m/s.
    wind_ned_m_s : casadi.SX (3,)
        Wind at the aircraft, NED, m/s.
    wind_jacobian_ned_1_s : casadi.SX (3, 3)
        Spatial wind gradient, NED, 1/s (the wind's rate along the path is ``J v``).
    airspeed_m_s : casadi.SX
        Airspeed, m/s.

    Returns
    -------
    casadi.SX
        F.
    """
    ground_track = velocity_ned_m_s[0:2]
    track_unit = ground_track / ca.sqrt(ca.sumsqr(ground_track))
    wind_rate_ned = ca.mtimes(wind_jacobian_ned_1_s, velocity_ned_m_s)
    tailwind_rate = ca.dot(track_unit, wind_rate_ned[0:2])
    wind_up = -wind_ned_m_s[2]
    return tailwind_rate / STANDARD_GRAVITY_M_S2 - wind_up / airspeed_m_s
