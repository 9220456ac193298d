"""The Oseguera-Bowles downburst (NASA TM-100632, 1988): boundary-layer stagnation flow.

Oseguera, R. M. and Bowles, R. L., "A simple, analytic 3-dimensional downburst model based on
boundary layer stagnation flow", NASA TM-100632, 1988. Cylindrical coordinates about the
downburst's axis, r (m) from the axis, z (m) above ground, velocities in m/s:

- radial outflow ``u = (lambda R^2 / (2 r)) [1 - exp(-(r/R)^2)] [exp(-z/z*) - exp(-z/eps)]``;
- vertical wind ``w = -lambda exp(-(r/R)^2) [eps (exp(-z/eps) - 1) - z* (exp(-z/z*) - 1)]``
  (positive up, so ``w < 0`` is the downdraft, and ``w = 0`` on the ground).

Model parameters: lambda (1/s) the intensity, R (m) the radius of the downdraft shaft, z* (m)
the characteristic height of the outflow and eps (m) the depth of the boundary layer. Mass is
conserved exactly: ``(1/r) d(r u)/dr + dw/dz = 0`` (tests/test_microburst_models.py checks it on
the symbolic field). Its shape constants follow from these two lines, and are derived here
rather than typed in:

- the outflow peaks at ``r/R = x*``, the root of ``2 x^2 exp(-x^2) = 1 - exp(-x^2)``:
  1.12091 (the report rounds it to 1.1212);
- with ``z*/eps = k = 12.5`` (the report's), it peaks at ``z_m = z* ln k / (k - 1)``,
  ``z_m / z* = 0.2196`` (0.22);
- the peak outflow is ``u_max = c_u lambda R`` with ``c_u = 0.23567`` (0.2357).

``u / r`` carries ``(1 - exp(-s)) / s`` with ``s = (r/R)^2``, which is 0/0 on the axis; it is
evaluated through ``expm1`` away from the axis and its Taylor series near it, so the field and
its Jacobian are finite everywhere, the axis included.
"""

from __future__ import annotations

import math

import casadi as ca

__all__ = [
    "BOUNDARY_LAYER_RATIO",
    "PEAK_RADIUS_RATIO",
    "PEAK_HEIGHT_RATIO",
    "PEAK_OUTFLOW_COEFFICIENT",
    "radial_shape",
    "vertical_profile",
    "wind_cylindrical",
    "parameters_from_paper",
]

BOUNDARY_LAYER_RATIO = 12.5
"""z*/eps of the report."""


def _peak_radius_ratio() -> float:
    # Newton on 2 x^2 e^{-x^2} - (1 - e^{-x^2}) = 0 from x = 1.1 (quadratic convergence; the root
    # is simple)
    x = 1.1
    for _ in range(50):
        e = math.exp(-x * x)
        f = 2.0 * x * x * e + e - 1.0
        df = 4.0 * x * e - 4.0 * x**3 * e - 2.0 * x * e
        step = f / df
        x -= step
        if abs(step) < 1e-15:
            break
    return x


PEAK_RADIUS_RATIO = _peak_radius_ratio()
"""r/R of the peak outflow, derived (1.12091; the report's 1.1212)."""
PEAK_HEIGHT_RATIO = math.log(BOUNDARY_LAYER_RATIO) / (BOUNDARY_LAYER_RATIO - 1.0)
"""z_m/z* of the peak outflow, derived (0.2196; the report's 0.22)."""
PEAK_OUTFLOW_COEFFICIENT = (
    0.5 * -math.expm1(-PEAK_RADIUS_RATIO**2) / PEAK_RADIUS_RATIO
    * (math.exp(-PEAK_HEIGHT_RATIO) - math.exp(-BOUNDARY_LAYER_RATIO * PEAK_HEIGHT_RATIO)))
"""c_u of ``u_max = c_u lambda R``, derived (0.23567; the report's 0.2357)."""

_AXIS_SERIES_LIMIT = 1e-4
"""Below this s = (r/R)^2 the radial shape uses its Taylor series (truncation < 1e-21)."""


def radial_shape(s):
    """``(1 - exp(-s)) / s``, finite at s = 0 (value 1), for ``s = (r/R)^2 >= 0``.

    Parameters
    ----------
    s : casadi.SX
        Squared radius over R^2.

    Returns
    -------
    casadi.SX or float
        The shape.
    """
    safe = ca.if_else(s < _AXIS_SERIES_LIMIT, 1.0, s)
    series = 1.0 - s / 2.0 + s**2 / 6.0 - s**3 / 24.0
    return ca.if_else(s < _AXIS_SERIES_LIMIT, series, -ca.expm1(-safe) / safe)


def vertical_profile(z, z_star, eps):
    """``eps (exp(-z/eps) - 1) - z* (exp(-z/z*) - 1)`` (m), the integral of the outflow's height
    profile from the ground to z; ``w = -lambda exp(-(r/R)^2)`` times it.

    Parameters
    ----------
    z : casadi.SX
        Height above ground, m.
    z_star, eps : casadi.SX or float
        Outflow height scale and boundary-layer depth, m.

    Returns
    -------
    casadi.SX or float
        The profile, m.
    """
    return eps * ca.expm1(-z / eps) - z_star * ca.expm1(-z / z_star)


def wind_cylindrical(r2, z, intensity_1_s, radius_m, z_star_m):
    """(u / r in 1/s, w in m/s) at squared radius r2 (m^2) and height z (m).

    Parameters
    ----------
    r2 : casadi.SX
        Squared distance from the axis, m^2.
    z : casadi.SX
        Height above ground, m.
    intensity_1_s, radius_m, z_star_m : casadi.SX or float
        lambda, R and z* (eps = z* / 12.5).

    Returns
    -------
    tuple
        (u / r, 1/s; w, m/s).
    """
    eps = z_star_m / BOUNDARY_LAYER_RATIO
    s = r2 / radius_m**2
    height = ca.exp(-z / z_star_m) - ca.exp(-z / eps)
    radial_over_r = 0.5 * intensity_1_s * radial_shape(s) * height
    vertical = -intensity_1_s * ca.exp(-s) * vertical_profile(z, z_star_m, eps)
    return radial_over_r, vertical


def parameters_from_paper(peak_outflow_m_s, ring_radius_m, peak_height_m, match: str,
                          downdraft_m_s=None, reference_height_m=None):
    """(lambda 1/s, R m, z* m) of the downburst that matches the paper's encounter.

    Parameters
    ----------
    peak_outflow_m_s : casadi.SX
        The paper's outflow on its peak ring (m/s), matched by ``match="outflow"``.
    ring_radius_m : casadi.SX
        D/2, the paper's peak-outflow radius (m): the peak ring of this model too.
    peak_height_m : float
        Height of the peak outflow z_m (m); sets z*.
    match : {"outflow", "downdraft"}
        Which intensity is matched: the peak outflow, or the downdraft on the axis at
        ``reference_height_m`` (then ``downdraft_m_s``, positive down).
    downdraft_m_s, reference_height_m : casadi.SX, float
        Used by ``match="downdraft"``.

    Returns
    -------
    tuple
        (lambda_1_s, R_m, z_star_m).
    """
    radius = ring_radius_m / PEAK_RADIUS_RATIO
    z_star = peak_height_m / PEAK_HEIGHT_RATIO
    if match == "outflow":
        intensity = peak_outflow_m_s / (PEAK_OUTFLOW_COEFFICIENT * radius)
    else:
        profile = vertical_profile(reference_height_m, z_star, z_star / BOUNDARY_LAYER_RATIO)
        intensity = downdraft_m_s / profile
    return intensity, radius, z_star
