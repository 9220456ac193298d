"""Fixed-step explicit Runge-Kutta integration as CasADi Functions."""

from __future__ import annotations

import casadi as ca

__all__ = ["rk4_step", "rk4_step_timed", "rk4_step_function", "simulate_fixed_step"]


def rk4_step(f, x, dt_s, *args):
    """One classical Runge-Kutta (RK4) step of ``x_dot = f(x, *args)`` with inputs held (ZOH).

    Parameters
    ----------
    f : callable
        ``f(x, *args) -> x_dot``.
    x : casadi.SX or numpy.ndarray
        State at the start of the step.
    dt_s : float or casadi.SX
        Step length, s.
    *args
        Inputs held over the step.

    Returns
    -------
    casadi.SX or numpy.ndarray
        The state at the end of the step.
    """
    k1 = f(x, *args)
    k2 = f(x + 0.5 * dt_s * k1, *args)
    k3 = f(x + 0.5 * dt_s * k2, *args)
    k4 = f(x + dt_s * k3, *args)
    return x + dt_s / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4)


def rk4_step_timed(f, x, t_s, dt_s):
    """One RK4 step of a time-varying ``x_dot = f(x, t)`` from time ``t_s`` (s).

    Parameters
    ----------
    f : callable
        ``f(x, t) -> x_dot``.
    x : casadi.SX or numpy.ndarray
        State at the start of the step.
    t_s : float or casadi.SX
        Time at the start of the step, s.
    dt_s : float or casadi.SX
        Step length, s.

    Returns
    -------
    casadi.SX or numpy.ndarray
        The state at the end of the step.
    """
    k1 = f(x, t_s)
    k2 = f(x + 0.5 * dt_s * k1, t_s + 0.5 * dt_s)
    k3 = f(x + 0.5 * dt_s * k2, t_s + 0.5 * dt_s)
    k4 = f(x + dt_s * k3, t_s + dt_s)
    return x + dt_s / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4)


def rk4_step_function(dynamics: ca.Function, dt_s: float, substeps: int = 1) -> ca.Function:
    """``step(x, *other_inputs) -> x_next``: ``substeps`` RK4 steps of length ``dt_s/substeps``.

    ``dynamics`` is any Function whose first input is the state and first output its derivative;
    the other inputs are held constant over the step.

    Parameters
    ----------
    dynamics : casadi.Function
        ``f(x, *inputs) -> x_dot``.
    dt_s : float
        Step length, s.
    substeps : int
        RK4 steps within ``dt_s``.

    Returns
    -------
    casadi.Function
        The step.
    """
    if dt_s <= 0.0 or substeps < 1:
        raise ValueError("dt_s must be positive and substeps at least 1")
    inputs = [ca.SX.sym(dynamics.name_in(i), dynamics.sparsity_in(i))
              for i in range(dynamics.n_in())]
    h = dt_s / substeps
    x = inputs[0]
    for _ in range(substeps):
        x = rk4_step(lambda state, *a: dynamics(state, *a), x, h, *inputs[1:])
    return ca.Function(f"{dynamics.name()}_rk4", inputs, [x],
                       [dynamics.name_in(i) for i in range(dynamics.n_in())], ["x_next"])


def simulate_fixed_step(step: ca.Function, x0, n_steps: int, *held_inputs):
    """Run ``step`` n_steps times from x0 with constant other inputs; returns (n_steps+1, nx).

    Parameters
    ----------
    step : casadi.Function
        ``step(x, *held_inputs) -> x_next``.
    x0 : array_like (nx,)
        Initial state.
    n_steps : int
        Number of steps.
    *held_inputs
        Inputs held over the whole run.

    Returns
    -------
    numpy.ndarray (n_steps + 1, nx)
        The states, x0 first.
    """
    import numpy as np

    trajectory = step.mapaccum(n_steps)(x0, *held_inputs)
    return np.hstack([np.asarray(x0, dtype=float).reshape(-1, 1), np.array(trajectory)]).T
