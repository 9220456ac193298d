"""Vicroy's analytical axisymmetric microburst (NASA TM-104053, 1991).

Vicroy, D. D., "A simple, analytical, axisymmetric microburst model for downdraft estimation",
NASA TM-104053, 1991 (also J. Aircraft 29(6), 1992). Cylindrical coordinates, r (m) from the
axis, z (m) above ground, s = r/R, t = z/z_m:

- radial outflow ``u = (lambda r / 2) [exp(c1 t) - exp(c2 t)] exp((2 - s^(2 alpha)) / (2 alpha))``;
- vertical wind ``w = -lambda [(z_m/c1)(exp(c1 t) - 1) - (z_m/c2)(exp(c2 t) - 1)]
  [1 - s^(2 alpha) / 2] exp((2 - s^(2 alpha)) / (2 alpha))`` (positive up).

The four model variables are the report's: R (m) the radius and z_m (m) the height of the peak
outflow, the shaping variable alpha and the scale factor lambda (1/s). The shape constants
c1, c2 put the maximum of the height profile at t = 1 (the root of c1 e^{c1 t} = c2 e^{c2 t} is
at t = 0.99942 for the constants used here). Two sets circulate: c1 = -0.15, c2 = -3.2175 with
alpha = 2 (the set used here, :data:`C1`, :data:`C2`, :data:`ALPHA`), and c1 = -0.22,
c2 = -2.75 (whose maximum is at t = 0.99831). docs/robustness.md says why this set, and that
the other moves the field's shape only slightly.

Both lines conserve mass exactly (tests/test_microburst_models.py). With alpha = 2 the field is
a function of r^2, so it is smooth on the axis; the outflow peaks at r = R, and outside
r = 2^(1/(2 alpha)) R the vertical wind turns upward (the return flow).
"""

from __future__ import annotations

import math

import casadi as ca

__all__ = [
    "C1",
    "C2",
    "ALPHA",
    "PEAK_HEIGHT_RATIO",
    "PEAK_HEIGHT_PROFILE",
    "vertical_profile",
    "wind_cylindrical",
    "parameters_from_paper",
]

C1 = -0.15
"""Shape constant c1 of the height profile."""
C2 = -3.2175
"""Shape constant c2 of the height profile."""
ALPHA = 2.0
"""Shaping variable alpha of the radial profile."""
PEAK_HEIGHT_RATIO = math.log(C2 / C1) / (C1 - C2)
"""t = z / z_m of the largest outflow, derived (0.99942)."""
PEAK_HEIGHT_PROFILE = math.exp(C1 * PEAK_HEIGHT_RATIO) - math.exp(C2 * PEAK_HEIGHT_RATIO)
"""The height profile exp(c1 t) - exp(c2 t) at its maximum."""


def vertical_profile(z, peak_height_m):
    """``(z_m/c1)(exp(c1 t) - 1) - (z_m/c2)(exp(c2 t) - 1)`` (m), the integral of the height
    profile from the ground to z.

    Parameters
    ----------
    z : casadi.SX or float
        Height above ground, m.
    peak_height_m : float
        z_m, m.

    Returns
    -------
    casadi.SX or float
        The profile, m.
    """
    t = z / peak_height_m
    return peak_height_m * (ca.expm1(C1 * t) / C1 - ca.expm1(C2 * t) / C2)


def wind_cylindrical(r2, z, intensity_1_s, radius_m, peak_height_m):
    """(u / r in 1/s, w in m/s) at squared radius r2 (m^2) and height z (m).

    Parameters
    ----------
    r2 : casadi.SX
        Squared distance from the axis, m^2.
    z : casadi.SX
        Height above ground, m.
    intensity_1_s, radius_m, peak_height_m : casadi.SX or float
        lambda, R and z_m.

    Returns
    -------
    tuple
        (u / r, 1/s; w, m/s).
    """
    s_2alpha = (r2 / radius_m**2) ** ALPHA
    radial_shape = ca.exp((2.0 - s_2alpha) / (2.0 * ALPHA))
    t = z / peak_height_m
    radial_over_r = 0.5 * intensity_1_s * (ca.exp(C1 * t) - ca.exp(C2 * t)) * radial_shape
    vertical = (-intensity_1_s * vertical_profile(z, peak_height_m) * (1.0 - s_2alpha / 2.0)
                * radial_shape)
    return radial_over_r, vertical


def parameters_from_paper(peak_outflow_m_s, ring_radius_m, peak_height_m, match: str,
                          downdraft_m_s=None, reference_height_m=None):
    """(lambda 1/s, R m, z_m m) of the microburst that matches the paper's encounter.

    Parameters
    ----------
    peak_outflow_m_s : casadi.SX
        The paper's outflow on its peak ring (m/s), matched by ``match="outflow"``.
    ring_radius_m : casadi.SX
        D/2, the paper's peak-outflow radius: R of this model (its outflow peaks at r = R).
    peak_height_m : float
        z_m, m.
    match : {"outflow", "downdraft"}
        Match the peak outflow, or the downdraft on the axis at ``reference_height_m``.
    downdraft_m_s, reference_height_m : casadi.SX, float
        Used by ``match="downdraft"`` (downdraft positive down).

    Returns
    -------
    tuple
        (lambda_1_s, R_m, z_m_m).
    """
    radius = ring_radius_m
    if match == "outflow":
        intensity = (2.0 * peak_outflow_m_s
                     / (radius * PEAK_HEIGHT_PROFILE * math.exp(1.0 / (2.0 * ALPHA))))
    else:
        intensity = downdraft_m_s / (vertical_profile(reference_height_m, peak_height_m)
                                     * math.exp(1.0 / ALPHA))
    return intensity, radius, peak_height_m
