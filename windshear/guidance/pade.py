"""Reaction-time delay as a Pade approximation, eq. (1) and its higher orders.

The order-n Pade approximant of ``exp(-tau s)`` is ``P_n(-tau s) / P_n(tau s)`` with
``P_n(x) = sum_k c_k x^k``, ``c_k = (2n - k)! n! / ((2n)! k! (n - k)!)``; n = 1 gives the paper's
eq. (1), ``(1 - tau s / 2) / (1 + tau s / 2)``.

Realisation (controllable canonical form, states x_1..x_n): with the monic denominator
``s^n + d_{n-1} s^{n-1} + ... + d_0`` and numerator ``s^n + e_{n-1} s^{n-1} + ... + e_0``
(both divided by their leading coefficients), the transfer function is
``(-1)^n [1 + sum_i (e_i - d_i) s^i / den(s)]``:

- ``x_i' = x_{i+1}`` (i < n), ``x_n' = u - sum_i d_i x_{i+1}``;
- ``y = (-1)^n [u + sum_i (e_i - d_i) x_{i+1}]``.

tau may be a CasADi symbol (it is a random pilot parameter).
"""

from __future__ import annotations

from math import factorial

import casadi as ca

__all__ = ["pade_coefficients", "pade_derivative", "pade_output", "pade_steady_state"]


def pade_coefficients(order: int) -> list[float]:
    """Coefficients c_0..c_n of P_n (c_0 = 1).

    Parameters
    ----------
    order : int
        Order n of the Pade approximant.

    Returns
    -------
    list of float
        c_0 .. c_n.
    """
    if order < 1:
        raise ValueError(f"Pade order must be at least 1, got {order}")
    n = order
    return [factorial(2 * n - k) * factorial(n) / (factorial(2 * n) * factorial(k) * factorial(n - k))
            for k in range(n + 1)]


def _monic(order, tau_s):
    c = pade_coefficients(order)
    n = order
    d = [c[i] * tau_s**i / (c[n] * tau_s**n) for i in range(n)]
    e = [c[i] * (-tau_s) ** i / (c[n] * (-tau_s) ** n) for i in range(n)]
    return d, e


def pade_derivative(state, u, tau_s, order: int):
    """Time derivative of the delay's states (order,) for input u.

    Parameters
    ----------
    state : casadi.SX (order,)
        The delay's states.
    u : casadi.SX
        Input signal.
    tau_s : casadi.SX
        Delay, s.
    order : int
        Pade order.

    Returns
    -------
    casadi.SX or numpy.ndarray
        d/dt of the states, (order,).
    """
    d, _ = _monic(order, tau_s)
    derivatives = [state[i + 1] for i in range(order - 1)]
    derivatives.append(u - sum(d[i] * state[i] for i in range(order)))
    return ca.vertcat(*derivatives)


def pade_output(state, u, tau_s, order: int):
    """Delayed signal y for states and input u.

    Parameters
    ----------
    state : casadi.SX (order,)
        The delay's states.
    u : casadi.SX
        Input signal.
    tau_s : casadi.SX
        Delay, s.
    order : int
        Pade order.

    Returns
    -------
    casadi.SX or float
        The delayed signal.
    """
    d, e = _monic(order, tau_s)
    return (-1) ** order * (u + sum((e[i] - d[i]) * state[i] for i in range(order)))


def pade_steady_state(u, tau_s, order: int):
    """States at rest with constant input u (then y = u): x_1 = u / d_0, others 0.

    Parameters
    ----------
    u : casadi.SX or float
        Constant input.
    tau_s : casadi.SX or float
        Delay, s.
    order : int
        Pade order.

    Returns
    -------
    casadi.DM or casadi.SX
        The states at rest, (order,).
    """
    d, _ = _monic(order, tau_s)
    return ca.vertcat(u / d[0], *([0.0] * (order - 1)))
