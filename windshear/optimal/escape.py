"""The optimal microburst escape on the full 6-DOF model: the best any pilot could do.

From the escape start of an encounter (the state when the F-factor alarm fired), maximise the
minimum altitude until the end of the run with the simulator's own symbolic aircraft and
microburst (:class:`windshear.symbolic.aircraft.Aircraft`, eqs. 17-20), so the optimum and the
strategies fly the same physics.

Decision variables, all SI:

- states (16): the 13 aircraft states of :mod:`windshear.symbolic.states`, then the elevator,
  aileron and rudder positions (rad), which become states so that their rate limits hold exactly;
- controls (3): elevator, aileron and rudder rates (rad/s), bounded by the airframe's actuator
  rate limits, piecewise constant over the shooting intervals;
- throttle fixed at 1: maximum thrust is the escape rule of the paper (Sec. II.C), and the engine
  lag (``engine_time_constant_s``) still applies.

Constraints: actuator position limits of the airframe at every node, angle of attack at or below
``alpha_max_rad`` at every node (default: the airframe's ``alpha_stall``; the strategy benchmark
passes the strategies' stall-prevention threshold so both obey the same limit).

The lateral rates carry a small quadratic penalty: the max-min altitude does not determine them
(a wings-level escape and a slightly rolled one reach the same altitude), and without it IPOPT
wanders on a flat ridge. Its weight is 1e-4 of the objective's scale per (0.1 rad/s)^2, worth
centimetres of altitude; the elevator rate is not penalised.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import casadi as ca
import numpy as np

from windshear.optimal.homotopy import solve_with_homotopy
from windshear.optimal.problem import MaxMinAltitudeProblem, OptimalSolution
from windshear.symbolic.aircraft import Aircraft
from windshear.symbolic.airframe import Airframe, load_airframe
from windshear.symbolic.states import N_STATES

ALTITUDE_ROW = 11
N_ESCAPE_STATES = N_STATES + 3
STATE_SCALE = (100.0, 10.0, 10.0, 0.1, 0.1, 0.1, 0.1, 0.1, 0.1, 1000.0, 100.0, 100.0, 5e5,
               0.1, 0.1, 0.1)
"""Typical magnitudes: u, v, w (m/s), p, q, r (rad/s), phi, theta, psi (rad), x, y, h (m),
thrust (N), elevator, aileron, rudder (rad)."""
CONTROL_SCALE = (0.1, 0.1, 0.1)
LATERAL_RATE_WEIGHT = 1e-4


@dataclass(frozen=True)
class EscapeStart:
    """Where the optimal escape begins: time (s), 13 aircraft states (SI), actuator positions
    (elevator, aileron, rudder; rad)."""

    time_s: float
    aircraft_state: tuple
    actuators_rad: tuple

    def state(self) -> np.ndarray:
        return np.concatenate([np.asarray(self.aircraft_state, float),
                               np.asarray(self.actuators_rad, float)])


@dataclass
class OptimalEscape:
    """Result of :func:`solve_optimal_escape` (SI; angles in degrees only in ``as_dict``)."""

    h_min_m: float
    h_min_between_nodes_m: float
    node_error_m: float
    alpha_max_rad: float
    alpha_limit_rad: float
    status: str
    iterations: int
    solve_time_s: float
    intervals: int
    substeps: int
    homotopy_steps: list = field(default_factory=list)
    optimal: OptimalSolution | None = field(default=None, repr=False)

    def as_dict(self) -> dict:
        return {"h_min_opt_m": self.h_min_m, "h_min_between_nodes_m": self.h_min_between_nodes_m,
                "node_error_m": self.node_error_m,
                "alpha_max_deg": math.degrees(self.alpha_max_rad),
                "alpha_limit_deg": math.degrees(self.alpha_limit_rad), "status": self.status,
                "iterations": self.iterations, "solve_time_s": self.solve_time_s,
                "intervals": self.intervals,
                "scheme": f"direct multiple shooting, RK4 x{self.substeps} per interval",
                "homotopy_steps": self.homotopy_steps}

    def history(self) -> dict:
        """Node time histories: time_s, the 16 states by name, and the three rates."""
        from windshear.symbolic.states import STATE_NAMES

        names = list(STATE_NAMES) + ["elevator_rad", "aileron_rad", "rudder_rad"]
        table = {"time_s": self.optimal.time_s}
        table.update({name: self.optimal.states[i] for i, name in enumerate(names)})
        return table


def escape_dynamics(aircraft: Aircraft, theta) -> ca.Function:
    """``f(x[16], rates[3], t) -> x_dot``: the aircraft at full throttle with rate-driven actuators."""
    x, rates, t = ca.SX.sym("x", N_ESCAPE_STATES), ca.SX.sym("rates", 3), ca.SX.sym("t")
    controls = ca.vertcat(x[N_STATES:], 1.0)
    x_dot = aircraft.dynamics_function()(x[:N_STATES], controls, ca.DM(theta))
    return ca.Function("escape_dynamics", [x, rates, t], [ca.vertcat(x_dot, rates)],
                       ["x", "rates", "t"], ["x_dot"])


def alpha_function(aircraft: Aircraft, theta) -> ca.Function:
    """``alpha(x[16]) -> rad``, the air-relative angle of attack in the microburst."""
    x = ca.SX.sym("x", N_ESCAPE_STATES)
    controls = ca.vertcat(x[N_STATES:], 1.0)
    y = aircraft.output_function()(x[:N_STATES], controls, ca.DM(theta))
    return ca.Function("alpha", [x], [y[1]])


def scaled_microburst(theta, intensity: float) -> np.ndarray:
    """theta with both intensities f_r, f_h multiplied by ``intensity`` (the winds scale linearly)."""
    theta = np.array(theta, dtype=float)
    theta[0:2] *= intensity
    return theta


def solve_optimal_escape(start: EscapeStart, microburst, horizon_s: float, guess,
                         intervals: int = 100, substeps: int = 2,
                         alpha_max_rad: float | None = None, airframe: Airframe | None = None,
                         homotopy_start: float = 0.5, print_level: int = 0) -> OptimalEscape:
    """Maximise the minimum altitude of the escape from ``start`` over ``horizon_s`` seconds.

    Parameters
    ----------
    start : EscapeStart
    microburst : sequence of 5 floats
        theta = [f_r, f_h, D_m, x_c_m, y_c_m], eq. (26).
    horizon_s : float
        Length of the escape, s (the strategies run to the simulator's final time).
    guess : (states[16 x intervals+1], rates[3 x intervals])
        Initial guess at the nodes, normally a simulated strategy's trajectory (the module
        depends on nothing but :mod:`windshear.symbolic`; the caller simulates).
    intervals, substeps : int
        Shooting intervals over the horizon and RK4 steps in each.
    alpha_max_rad : float, optional
        Angle-of-attack limit (default: the airframe's alpha_stall).
    homotopy_start : float
        If the full-intensity solve fails, the continuation starts at this fraction of f_r, f_h.

    Raises
    ------
    windshear.optimal.problem.SolverFailure
        If IPOPT fails, also after the homotopy.
    """
    airframe = airframe if airframe is not None else load_airframe()
    aircraft = Aircraft(airframe)
    alpha_limit = airframe.alpha_stall_rad if alpha_max_rad is None else float(alpha_max_rad)
    if not 0.0 < alpha_limit <= airframe.alpha_stall_rad + 1e-12:
        raise ValueError(f"alpha_max = {math.degrees(alpha_limit):g} deg is out of range; allowed "
                         f"(0, {math.degrees(airframe.alpha_stall_rad):g}] deg")
    guess_states, guess_rates = (np.asarray(g, dtype=float) for g in guess)
    if guess_states.shape != (N_ESCAPE_STATES, intervals + 1) or guess_rates.shape != (3, intervals):
        raise ValueError(f"guess must be states ({N_ESCAPE_STATES}, {intervals + 1}) and rates "
                         f"(3, {intervals}); got {guess_states.shape} and {guess_rates.shape}")
    rate_limits = (airframe.elevator_rate_rad_s, airframe.aileron_rate_rad_s,
                   airframe.rudder_rate_rad_s)
    position_limits = ((airframe.elevator_min_rad, airframe.elevator_max_rad),
                       (-airframe.aileron_max_rad, airframe.aileron_max_rad),
                       (-airframe.rudder_max_rad, airframe.rudder_max_rad))

    def solve(intensity, warm):
        theta = scaled_microburst(microburst, intensity)
        problem = MaxMinAltitudeProblem(escape_dynamics(aircraft, theta), horizon_s, intervals,
                                        ALTITUDE_ROW, STATE_SCALE, CONTROL_SCALE, substeps,
                                        t0=start.time_s)
        problem.fix_initial_state(start.state())
        for i, (low, high) in enumerate(position_limits):
            problem.bound_state(N_STATES + i, low, high)
            problem.bound_control(i, -rate_limits[i], rate_limits[i])
        problem.bound_output(alpha_function(aircraft, theta), high=alpha_limit, scale=0.1)
        problem.penalize_controls([0.0, LATERAL_RATE_WEIGHT, LATERAL_RATE_WEIGHT])
        states, rates = warm if warm is not None else (guess_states, guess_rates)
        problem.set_initial_guess(states, np.clip(rates, -np.array(rate_limits)[:, None],
                                                  np.array(rate_limits)[:, None]))
        # MX with a mapped step: expanding to SX costs more in building the Hessian than it saves
        return problem.solve(print_level=print_level, expand=False)

    solution, path = solve_with_homotopy(solve, 1.0, homotopy_start)
    check = solution.between_nodes(refine=10, altitude_row=ALTITUDE_ROW)
    alpha = alpha_function(aircraft, np.asarray(microburst, float)).map(intervals + 1)
    return OptimalEscape(
        h_min_m=solution.min_altitude, h_min_between_nodes_m=check["min_altitude"],
        node_error_m=float(check["node_error"][ALTITUDE_ROW]),
        alpha_max_rad=float(np.max(np.array(alpha(solution.states)))), alpha_limit_rad=alpha_limit,
        status=solution.status, iterations=sum(p["iterations"] for p in path),
        solve_time_s=sum(p["solve_time_s"] for p in path), intervals=intervals, substeps=substeps,
        homotopy_steps=path, optimal=solution)
