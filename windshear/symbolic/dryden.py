"""Dryden turbulence at low altitude (MIL-F-8785C, sec. 3.7.2; MIL-HDBK-1797 appendix), as
shaping filters driven by white noise.

Below 1000 ft, with h in ft (clipped to 10-1000 ft, the specification's range):

- scales: ``L_w = h``, ``L_u = L_v = h / (0.177 + 0.000823 h)^1.2`` (ft);
- intensities: ``sigma_w = 0.1 W20``, ``sigma_u = sigma_v = sigma_w / (0.177 + 0.000823 h)^0.4``,
  with W20 the wind speed 20 ft above ground (light 15 kt, moderate 30 kt, severe 45 kt);
- spectra (one-sided in the spatial frequency Omega, rad/m; ``sigma^2`` is their integral over
  Omega from 0 to infinity):
  ``Phi_u = sigma_u^2 (2 L_u / pi) / (1 + (L_u Omega)^2)``,
  ``Phi_v = sigma_v^2 (L_v / pi) (1 + 3 (L_v Omega)^2) / (1 + (L_v Omega)^2)^2``, and Phi_w as
  Phi_v with L_w, sigma_w.

Taylor's frozen field turns them into temporal spectra at the airspeed V (``omega = V Omega``),
which shaping filters with ``T = L / V`` reproduce from unit white noise eta
(``E[eta(t) eta(t')] = delta(t - t')``):

- u: ``H_u(s) = sigma_u sqrt(2 T_u) / (1 + T_u s)``; one state, ``xi' = (-xi + sqrt(2 T) eta) / T``,
  ``u_g = sigma_u xi``;
- v, w: ``H(s) = sigma sqrt(T) (1 + sqrt(3) T s) / (1 + T s)^2``; two states in cascade,
  ``xi_1' = (-xi_1 + sqrt(T) eta) / T``, ``xi_2' = (xi_1 - xi_2) / T``, output
  ``sigma (sqrt(3) xi_1 + (1 - sqrt(3)) xi_2)``.

The five states are dimensionless, with stationary covariances that do not depend on T
(variance 1 for xi_u; [[1/2, 1/4], [1/4, 1/4]] for each pair), so a change of altitude or speed
changes the filters' bandwidth without rescaling their states, and a run can start from the
stationary distribution (:func:`stationary_start`). tests/test_dryden.py checks the filters'
frequency responses against the spectra above and the stationary variance against sigma^2.

Axes: u_g along the aircraft's heading in the horizontal plane, v_g to its right, w_g down
(positive down, NED). The rotary components (p_g, q_g, r_g) are left out: the wing span of a
747 is small against the scales at the heights of an escape, where they matter least.
"""

from __future__ import annotations

import math

import casadi as ca
import numpy as np

from windshear.base.units import FOOT_M, KNOT_M_S

__all__ = [
    "N_TURBULENCE_STATES",
    "LOW_ALTITUDE_RANGE_FT",
    "INTENSITY_W20_KT",
    "intensity_w20_m_s",
    "scales_m",
    "intensities_m_s",
    "filter_derivative",
    "gust_components_m_s",
    "gust_ned_m_s",
    "stationary_start",
    "spatial_spectrum",
]

N_TURBULENCE_STATES = 5
"""xi_u, xi_v1, xi_v2, xi_w1, xi_w2."""
LOW_ALTITUDE_RANGE_FT = (10.0, 1000.0)
"""Heights where the low-altitude model holds; outside them the nearest end's values are used."""
INTENSITY_W20_KT = {"light": 15.0, "moderate": 30.0, "severe": 45.0}
"""W20 of MIL-F-8785C's three intensity levels, kt."""
_SQRT3 = math.sqrt(3.0)


def intensity_w20_m_s(level: str) -> float:
    """W20 (m/s) of a named intensity level.

    Parameters
    ----------
    level : {"light", "moderate", "severe"}
        MIL-F-8785C's level.

    Returns
    -------
    float
        W20, m/s.
    """
    if level not in INTENSITY_W20_KT:
        raise ValueError(f"turbulence intensity = {level!r}; allowed: "
                         f"{', '.join(INTENSITY_W20_KT)}")
    return INTENSITY_W20_KT[level] * KNOT_M_S


def _height_ft(altitude_m):
    low, high = LOW_ALTITUDE_RANGE_FT
    return ca.fmin(ca.fmax(altitude_m / FOOT_M, low), high)


def scales_m(altitude_m):
    """(L_u, L_v, L_w) in m at altitude h (m).

    Parameters
    ----------
    altitude_m : casadi.SX or float
        Height above ground, m.

    Returns
    -------
    tuple
        (L_u, L_v, L_w), m.
    """
    h = _height_ft(altitude_m)
    l_u = h / (0.177 + 0.000823 * h) ** 1.2 * FOOT_M
    return l_u, l_u, h * FOOT_M


def intensities_m_s(altitude_m, w20_m_s):
    """(sigma_u, sigma_v, sigma_w) in m/s at altitude h (m) for the 20-ft wind speed W20 (m/s).

    Parameters
    ----------
    altitude_m : casadi.SX or float
        Height above ground, m.
    w20_m_s : float
        W20, m/s.

    Returns
    -------
    tuple
        (sigma_u, sigma_v, sigma_w), m/s.
    """
    h = _height_ft(altitude_m)
    sigma_w = 0.1 * w20_m_s
    sigma_u = sigma_w / (0.177 + 0.000823 * h) ** 0.4
    return sigma_u, sigma_u, sigma_w


def filter_derivative(states, white_noise, airspeed_m_s, altitude_m):
    """d/dt of the five filter states (1/s) driven by unit white noise ``[eta_u, eta_v, eta_w]``
    (1/sqrt(s)).

    Parameters
    ----------
    states : casadi.SX (5,)
        xi_u, xi_v1, xi_v2, xi_w1, xi_w2.
    white_noise : casadi.SX (3,)
        Unit-intensity white noise.
    airspeed_m_s : casadi.SX
        V, m/s (the frozen field's transport speed).
    altitude_m : casadi.SX
        Height above ground, m.

    Returns
    -------
    casadi.SX (5,)
        d/dt of the filter states.
    """
    l_u, l_v, l_w = scales_m(altitude_m)
    t_u, t_v, t_w = l_u / airspeed_m_s, l_v / airspeed_m_s, l_w / airspeed_m_s
    xi = [states[i] for i in range(N_TURBULENCE_STATES)]
    return ca.vertcat(
        (-xi[0] + ca.sqrt(2.0 * t_u) * white_noise[0]) / t_u,
        (-xi[1] + ca.sqrt(t_v) * white_noise[1]) / t_v,
        (xi[1] - xi[2]) / t_v,
        (-xi[3] + ca.sqrt(t_w) * white_noise[2]) / t_w,
        (xi[3] - xi[4]) / t_w,
    )


def gust_components_m_s(states, altitude_m, w20_m_s):
    """(u_g, v_g, w_g) in m/s: along the heading, to its right, down.

    Parameters
    ----------
    states : casadi.SX (5,)
        The filter states.
    altitude_m : casadi.SX
        Height above ground, m.
    w20_m_s : float
        W20, m/s.

    Returns
    -------
    tuple
        (u_g, v_g, w_g), m/s.
    """
    sigma_u, sigma_v, sigma_w = intensities_m_s(altitude_m, w20_m_s)
    return (sigma_u * states[0],
            sigma_v * (_SQRT3 * states[1] + (1.0 - _SQRT3) * states[2]),
            sigma_w * (_SQRT3 * states[3] + (1.0 - _SQRT3) * states[4]))


def gust_ned_m_s(states, heading_rad, altitude_m, w20_m_s):
    """The turbulence wind in NED (m/s) for an aircraft heading ``heading_rad``.

    Parameters
    ----------
    states : casadi.SX (5,)
        The filter states.
    heading_rad : casadi.SX
        Yaw angle psi, rad.
    altitude_m : casadi.SX
        Height above ground, m.
    w20_m_s : float
        W20, m/s.

    Returns
    -------
    casadi.SX (3,)
        Turbulence wind, NED, m/s.
    """
    u_g, v_g, w_g = gust_components_m_s(states, altitude_m, w20_m_s)
    c, s = ca.cos(heading_rad), ca.sin(heading_rad)
    return ca.vertcat(c * u_g - s * v_g, s * u_g + c * v_g, w_g)


def stationary_start(standard_normal) -> np.ndarray:
    """Filter states (5,) drawn from their stationary distribution, from 5 standard normals.

    Parameters
    ----------
    standard_normal : sequence of 5 float
        Independent N(0, 1) numbers.

    Returns
    -------
    numpy.ndarray (5,)
        The filter states.
    """
    n = np.asarray(standard_normal, dtype=float)
    pair = lambda a, b: (a / math.sqrt(2.0), a / (2.0 * math.sqrt(2.0)) + b / (2.0 * math.sqrt(2.0)))  # noqa: E731
    v1, v2 = pair(n[1], n[2])
    w1, w2 = pair(n[3], n[4])
    return np.array([n[0], v1, v2, w1, w2])


def spatial_spectrum(component: str, omega_rad_m, scale_m: float, sigma_m_s: float):
    """The Dryden spectrum Phi(Omega) of MIL-F-8785C, (m/s)^2 / (rad/m), one-sided.

    Parameters
    ----------
    component : {"u", "v", "w"}
        Which spectrum form.
    omega_rad_m : float or numpy.ndarray
        Spatial frequency Omega, rad/m.
    scale_m, sigma_m_s : float
        L (m) and sigma (m/s).

    Returns
    -------
    numpy.ndarray or float
        Phi(Omega), (m/s)^2 / (rad/m).
    """
    x = (scale_m * np.asarray(omega_rad_m)) ** 2
    if component == "u":
        return sigma_m_s**2 * 2.0 * scale_m / math.pi / (1.0 + x)
    return sigma_m_s**2 * scale_m / math.pi * (1.0 + 3.0 * x) / (1.0 + x) ** 2
