"""A filter's output averaged over one step of held input: how the loop samples the pilot.

The loop computes its commands once per step and holds them (zero-order hold). The pilot's
continuous filters (the Pade delay of the pitch command, eq. 1, and the neuromuscular lag, eq.
15) respond within a step: after a jump of their input, the first-order Pade starts at minus the
jump and recovers with the time constant tau / 2 (25 to 110 ms for Table 1's delays, about one
step). Holding their value at the step's start over the whole step weights that transient wrongly,
always in the same direction, so the outcome changes with the step (docs/validation.md, "The
time step with the pilot"). The mean of the output over the step, under the same held input, is
the constant that acts on the aircraft as the continuous signal does, to the integrator's order.
"""

from __future__ import annotations

import casadi as ca

from windshear.symbolic.integrators import rk4_step

__all__ = ["step_mean_output"]


def step_mean_output(derivative, output, state, dt_s):
    """Mean over ``[t, t + dt]`` of a filter's output with its input held.

    The filter's state and the integral of its output are integrated together by one RK4 step
    (the same step the loop integrates the filter with), and the integral divided by dt.

    Parameters
    ----------
    derivative : callable
        ``derivative(x) -> x_dot`` of the filter with its (held) input bound.
    output : callable
        ``output(x) -> y`` with the same input bound.
    state : casadi.SX (n,)
        The filter's state at the step's start.
    dt_s : float
        The step, s.

    Returns
    -------
    casadi.SX
        The output's mean over the step.
    """
    n = state.shape[0]

    def augmented(v):
        return ca.vertcat(derivative(v[0:n]), output(v[0:n]))

    return rk4_step(augmented, ca.vertcat(state, 0.0), dt_s)[n] / dt_s
