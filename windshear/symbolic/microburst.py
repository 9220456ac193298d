"""Axisymmetric stationary microburst of the paper, eqs. (17)-(20).

Coordinates (paper): X along the approach from the runway threshold (the aircraft flies toward
+X, the threshold at X = 0), Y lateral, h altitude above ground. windshear's inertial frame is
north-east-down (NED) with north = X, east = Y and down = -h.

Sign conventions:

- the radial outflow ``W_r`` (17) is positive away from the centre, so an aircraft flying toward
  +X meets a headwind before the centre (``W_x < 0``) and a tailwind after it (``W_x > 0``);
- the vertical wind ``W_h`` (18) is positive up: ``W_h < 0`` is a downdraft, and ``W_h = 0``
  at the ground;
- the wind vector returned in NED is ``[W_x, W_y, -W_h]`` (m/s).

The microburst parameter vector ``[f_r, f_h, D, x_c, y_c]`` (26): radial intensity f_r (1/s in the paper's
nomenclature, used as a dimensionless multiplier of (17)), downdraft intensity f_h, diameter D
of the peak-outflow contour (m), centre x_c, y_c (m).

Eq. (20) writes ``W_x = cos(psi_w) W_r``, undefined at the centre. Using
``1/a - 1/b = (b - a)/(a b)`` with ``a = ((r - D/2)/200)^2 + 10`` and
``b = ((r + D/2)/200)^2 + 10``, ``b - a = r D / 20000``, so ``W_r / r = f_r D / (200 a b)``
exactly, and ``a b`` depends on r only through r^2. The implementation uses this form: it is
identical to (17)-(20) everywhere and smooth at the centre, so the symbolic Jacobian exists there.
"""

import functools

import casadi as ca

__all__ = [
    "PARAMETER_NAMES",
    "wind_ned_expression",
    "ring_outflow_m_s",
    "axis_downdraft_m_s",
    "microburst_function",
]

PARAMETER_NAMES = ("f_r", "f_h", "D_m", "x_c_m", "y_c_m")
"""Names of the entries of the microburst parameter vector (eq. 26), in order."""


def wind_ned_expression(position_ned_m, microburst):
    """Wind vector in NED (m/s) as a CasADi expression of position and parameters.

    Parameters
    ----------
    position_ned_m : casadi.SX (3,)
        ``[x_north_m, y_east_m, z_down_m]``; altitude is ``h = -z_down``.
    microburst : casadi.SX (5,)
        ``[f_r, f_h, D_m, x_c_m, y_c_m]``.

    Returns
    -------
    casadi.SX (3,)
        [W_x, W_y, -W_h] in NED, m/s.
    """
    x, y, z_down = position_ned_m[0], position_ned_m[1], position_ned_m[2]
    f_r, f_h, diameter, x_c, y_c = (microburst[i] for i in range(5))
    altitude = -z_down
    dx = x - x_c
    dy = y - y_c
    r2 = dx**2 + dy**2
    # a*b written through r^2 only: a b = ((r^2 + D^2/4 + 4e5)^2 - r^2 D^2) / 200^4
    s = r2 + diameter**2 / 4.0 + 400000.0
    a_times_b = (s**2 - r2 * diameter**2) / 200.0**4
    radial_over_r = f_r * diameter / (200.0 * a_times_b)
    w_h = -f_h * (0.4 * altitude / ((r2 / 400.0**2) ** 2 + 10.0))
    return ca.vertcat(dx * radial_over_r, dy * radial_over_r, -w_h)


def ring_outflow_m_s(f_r, diameter_m):
    """The outflow (17) on the ring r = D/2, m/s: ``f_r (10 - 100 / ((D/200)^2 + 10))``.

    The paper calls D the diameter of the peak-outflow contour; other microburst models are
    matched to this value (:mod:`windshear.symbolic.microburst_models`).

    Parameters
    ----------
    f_r : casadi.SX or float
        Radial intensity.
    diameter_m : casadi.SX or float
        D, m.

    Returns
    -------
    casadi.SX or float
        Outflow on the ring, m/s.
    """
    return f_r * (10.0 - 100.0 / ((diameter_m / 200.0) ** 2 + 10.0))


def axis_downdraft_m_s(f_h, altitude_m):
    """The downdraft (18) on the axis, m/s positive down: ``0.04 f_h h``.

    Parameters
    ----------
    f_h : casadi.SX or float
        Downdraft intensity.
    altitude_m : casadi.SX or float
        h, m.

    Returns
    -------
    casadi.SX or float
        Downdraft on the axis, m/s (positive down).
    """
    return 0.04 * f_h * altitude_m


@functools.lru_cache(maxsize=1)
def microburst_function():
    """CasADi Function ``microburst(position_ned_m[3], microburst[5]) -> (wind_ned_m_s[3], jacobian[3x3])``.

    ``jacobian[i, j] = d wind_i / d position_j`` in NED (1/s), computed symbolically.
    """
    position = ca.SX.sym("position_ned_m", 3)
    microburst = ca.SX.sym("microburst", 5)
    wind = wind_ned_expression(position, microburst)
    jacobian = ca.jacobian(wind, position)
    return ca.Function(
        "microburst",
        [position, microburst],
        [wind, jacobian],
        ["position_ned_m", "microburst"],
        ["wind_ned_m_s", "wind_jacobian_ned_1_s"],
    )
