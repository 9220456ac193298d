"""Engines: thrust limits versus Mach number and the first-order thrust lag.

Maximum and idle thrust are the sea-level static thrust times the tabulated lapse fractions
(linear interpolation in Mach, held constant outside the table), scaled by the density ratio
rho / rho_0 for altitude (a standard simplification; the study flies below 300 m).
The throttle maps linearly between idle (0) and maximum (1) thrust. The thrust state follows
its command with the time constant ``engine_time_constant_s`` (an assumption, see the data file).
"""

import casadi as ca

from windshear.symbolic.atmosphere import SEA_LEVEL_DENSITY_KG_M3
from windshear.symbolic.tables import piecewise_linear

__all__ = ["thrust_limits_n", "thrust_command_n"]


def thrust_limits_n(airframe, mach, density_kg_m3):
    """(idle, maximum) total thrust in N at the given Mach number and density.

    Parameters
    ----------
    airframe : Airframe
        Engine data.
    mach : casadi.SX or float
        Mach number.
    density_kg_m3 : casadi.SX or float
        Air density, kg/m^3.

    Returns
    -------
    tuple
        (idle, maximum), N.
    """
    a = airframe
    scale = a.static_thrust_n * density_kg_m3 / SEA_LEVEL_DENSITY_KG_M3
    idle = scale * piecewise_linear(mach, a.idle_thrust_mach, a.idle_thrust_fraction)
    maximum = scale * piecewise_linear(mach, a.max_thrust_mach, a.max_thrust_fraction)
    return idle, maximum


def thrust_command_n(airframe, throttle, mach, density_kg_m3):
    """Commanded thrust (N) for a throttle setting in [0, 1] (clipped).

    Parameters
    ----------
    airframe : Airframe
        Engine data.
    throttle : casadi.SX or float
        Throttle, 0 (idle) to 1 (maximum).
    mach : casadi.SX or float
        Mach number.
    density_kg_m3 : casadi.SX or float
        Air density, kg/m^3 (thrust lapses with density).

    Returns
    -------
    casadi.SX
        Thrust, N.
    """
    idle, maximum = thrust_limits_n(airframe, mach, density_kg_m3)
    return idle + ca.fmin(ca.fmax(throttle, 0.0), 1.0) * (maximum - idle)
