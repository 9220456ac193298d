"""Unit conversions used at the edges of the package (data files, CLI, plots).

Everything inside windshear is SI (m, s, kg, N, rad). These factors convert the customary units
of the data sources into SI; each is exact by definition unless noted.
"""

import math

__all__ = [
    "FOOT_M",
    "INCH_M",
    "POUND_MASS_KG",
    "STANDARD_GRAVITY_M_S2",
    "POUND_FORCE_N",
    "SLUG_KG",
    "SLUG_FT2_KG_M2",
    "KNOT_M_S",
    "deg2rad",
    "rad2deg",
]

FOOT_M = 0.3048
"""One international foot in metres."""
INCH_M = 0.0254
"""One inch in metres."""
POUND_MASS_KG = 0.45359237
"""One avoirdupois pound in kilograms."""
STANDARD_GRAVITY_M_S2 = 9.80665
"""Standard acceleration of gravity, m/s^2 (also the g of the equations of motion)."""
POUND_FORCE_N = POUND_MASS_KG * STANDARD_GRAVITY_M_S2
"""One pound-force in newtons."""
SLUG_KG = POUND_FORCE_N / FOOT_M
"""One slug (lbf s^2/ft) in kilograms."""
SLUG_FT2_KG_M2 = SLUG_KG * FOOT_M**2
"""One slug ft^2 (moment of inertia) in kg m^2."""
KNOT_M_S = 1852.0 / 3600.0
"""One knot in m/s."""


def deg2rad(angle_deg):
    """Convert degrees to radians (works on floats, numpy arrays and CasADi expressions).

    Parameters
    ----------
    angle_deg : float, numpy.ndarray or casadi.SX
        Angle, deg.

    Returns
    -------
    float, numpy.ndarray or casadi.SX
        The angle, rad.
    """
    return angle_deg * (math.pi / 180.0)


def rad2deg(angle_rad):
    """Convert radians to degrees (works on floats, numpy arrays and CasADi expressions).

    Parameters
    ----------
    angle_rad : float, numpy.ndarray or casadi.SX
        Angle, rad.

    Returns
    -------
    float, numpy.ndarray or casadi.SX
        The angle, deg.
    """
    return angle_rad * (180.0 / math.pi)
