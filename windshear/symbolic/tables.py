"""Tabulated data as CasADi algebra: what the data sheets give as tables."""

import casadi as ca

__all__ = ["piecewise_linear"]


def piecewise_linear(x, xs, ys):
    """Linear interpolation of the table (xs, ys) at x, constant outside; pure CasADi algebra
    (continuous, differentiable everywhere but at the breakpoints).

    Parameters
    ----------
    x : casadi.SX or float
        Where to interpolate.
    xs : sequence of float
        Breakpoints, increasing.
    ys : sequence of float
        Values at the breakpoints.

    Returns
    -------
    casadi.SX or float
        The interpolated value.
    """
    value = ys[0]
    for x0, x1, y0, y1 in zip(xs, xs[1:], ys, ys[1:]):
        value = value + (y1 - y0) / (x1 - x0) * ca.fmin(ca.fmax(x - x0, 0.0), x1 - x0)
    return value
