"""The optimal microburst escape on the full 6-DOF model: the best any pilot could do.

From the escape start of an encounter (the state when the F-factor alarm fired), maximise the
minimum altitude until the end of the run with the simulator's own symbolic aircraft and
microburst (:class:`windshear.symbolic.aircraft.Aircraft`, eqs. 17-20), so the optimum and the
strategies fly the same physics.

Decision variables, all SI:

- states (14): the 13 aircraft states of :mod:`windshear.symbolic.states`, then the elevator
  position (rad), a state so that its rate limit holds exactly;
- control (1): the elevator rate (rad/s), bounded by the airframe's actuator rate limit and
  piecewise constant over the shooting intervals. The elevator is the only control, as in the
  paper's strategies;
- throttle fixed at 1: maximum thrust is the escape rule of the paper (Sec. II.C), and the engine
  lag (``engine_time_constant_s``) still applies;
- aileron and rudder: a lateral law of the state, ``lateral_law(x, beta) -> (aileron, rudder)``.
  The strategy benchmark passes the strategies' own wings-level and yaw-damper loops, so the
  optimum and the strategies differ only in the elevator. (With free ailerons the optimum banks
  40-70 deg and turns up to 100 deg away from the core: a different manoeuvre, not a better
  longitudinal escape.) Without a law they stay at their escape-start positions.

Constraints: the elevator's position limits at every node, and angle of attack at or below
``alpha_max_rad`` at every node (default: the airframe's ``alpha_stall``; the strategy benchmark
passes the strategies' stall-prevention threshold so both obey the same limit).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import casadi as ca
import numpy as np

from windshear.optimal.homotopy import solve_with_homotopy
from windshear.optimal.problem import MaxMinAltitudeProblem, OptimalSolution
from windshear.symbolic.aerodynamics import air_data
from windshear.symbolic.aircraft import Aircraft
from windshear.symbolic.airframe import Airframe, load_airframe
from windshear.symbolic.states import N_STATES, STATE_INDEX, STATE_NAMES

ALTITUDE_ROW = STATE_INDEX["h_m"]
N_ESCAPE_STATES = N_STATES + 1
STATE_SCALE = (100.0, 10.0, 10.0, 0.1, 0.1, 0.1, 0.1, 0.1, 0.1, 1000.0, 100.0, 100.0, 5e5, 0.1)
"""Typical magnitudes: u, v, w (m/s), p, q, r (rad/s), phi, theta, psi (rad), x, y, h (m),
thrust (N), elevator (rad)."""
CONTROL_SCALE = (0.1,)


@dataclass(frozen=True)
class EscapeStart:
    """Where the optimal escape begins: time (s), 13 aircraft states (SI), actuator positions
    (elevator, aileron, rudder; rad)."""

    time_s: float
    aircraft_state: tuple
    actuators_rad: tuple

    def state(self) -> np.ndarray:
        """The 14 escape states: aircraft, then elevator."""
        return np.concatenate([np.asarray(self.aircraft_state, float),
                               [float(self.actuators_rad[0])]])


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
        """Node time histories: time_s and the 14 states by name (SI)."""
        names = list(STATE_NAMES) + ["elevator_rad"]
        table = {"time_s": self.optimal.time_s}
        table.update({name: self.optimal.states[i] for i, name in enumerate(names)})
        return table


def _controls(aircraft: Aircraft, x, theta, lateral_law):
    """Control vector [elevator, aileron, rudder, throttle = 1] of the 14-state x."""
    wind, jacobian = aircraft.microburst_wind(x[:N_STATES], ca.DM(theta))
    velocity_air, _ = aircraft.air_relative_motion(x[:N_STATES], wind, jacobian)
    _, _, beta = air_data(velocity_air)
    aileron, rudder = lateral_law(x[:N_STATES], beta)
    return ca.vertcat(x[N_STATES], aileron, rudder, 1.0)


def escape_dynamics(aircraft: Aircraft, theta, lateral_law) -> ca.Function:
    """``f(x[14], elevator_rate[1], t) -> x_dot`` at full throttle, lateral controls by the law."""
    x, rate, t = ca.SX.sym("x", N_ESCAPE_STATES), ca.SX.sym("elevator_rate"), ca.SX.sym("t")
    controls = _controls(aircraft, x, theta, lateral_law)
    x_dot = aircraft.dynamics_function()(x[:N_STATES], controls, ca.DM(theta))
    return ca.Function("escape_dynamics", [x, rate, t], [ca.vertcat(x_dot, rate)],
                       ["x", "elevator_rate", "t"], ["x_dot"])


def alpha_function(aircraft: Aircraft, theta) -> ca.Function:
    """``alpha(x[14]) -> rad``, the air-relative angle of attack in the microburst."""
    x = ca.SX.sym("x", N_ESCAPE_STATES)
    y = aircraft.output_function()(x[:N_STATES], ca.vertcat(x[N_STATES], 0.0, 0.0, 1.0),
                                   ca.DM(theta))
    return ca.Function("alpha", [x], [y[1]])


def held_lateral_law(start: EscapeStart):
    """Aileron and rudder held at their escape-start positions."""
    aileron, rudder = start.actuators_rad[1], start.actuators_rad[2]
    return lambda x, beta: (aileron, rudder)


def scaled_microburst(theta, intensity: float) -> np.ndarray:
    """theta with both intensities f_r, f_h multiplied by ``intensity`` (the winds scale linearly)."""
    theta = np.array(theta, dtype=float)
    theta[0:2] *= intensity
    return theta


def solve_optimal_escape(start: EscapeStart, microburst, horizon_s: float, guess,
                         intervals: int = 100, substeps: int = 2,
                         alpha_max_rad: float | None = None, airframe: Airframe | None = None,
                         lateral_law=None, homotopy_start: float = 0.5,
                         print_level: int = 0) -> OptimalEscape:
    """Maximise the minimum altitude of the escape from ``start`` over ``horizon_s`` seconds.

    Parameters
    ----------
    start : EscapeStart
    microburst : sequence of 5 floats
        theta = [f_r, f_h, D_m, x_c_m, y_c_m], eq. (26).
    horizon_s : float
        Length of the escape, s (the strategies run to the simulator's final time).
    guess : (states[14 x intervals+1], elevator_rates[1 x intervals])
        Initial guess at the nodes, normally a simulated strategy's trajectory (the module
        depends on nothing but :mod:`windshear.symbolic`; the caller simulates).
    intervals, substeps : int
        Shooting intervals over the horizon and RK4 steps in each.
    alpha_max_rad : float, optional
        Angle-of-attack limit (default: the airframe's alpha_stall).
    lateral_law : callable, optional
        ``lateral_law(x[13], beta_rad) -> (aileron_rad, rudder_rad)`` as CasADi expressions
        (default: both held at their escape-start positions).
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
    if guess_states.shape != (N_ESCAPE_STATES, intervals + 1) or guess_rates.shape != (1, intervals):
        raise ValueError(f"guess must be states ({N_ESCAPE_STATES}, {intervals + 1}) and elevator "
                         f"rates (1, {intervals}); got {guess_states.shape} and {guess_rates.shape}")
    lateral_law = lateral_law if lateral_law is not None else held_lateral_law(start)
    rate_limit = airframe.elevator_rate_rad_s

    def solve(intensity, warm):
        theta = scaled_microburst(microburst, intensity)
        problem = MaxMinAltitudeProblem(escape_dynamics(aircraft, theta, lateral_law), horizon_s,
                                        intervals, ALTITUDE_ROW, STATE_SCALE, CONTROL_SCALE,
                                        substeps, t0=start.time_s)
        problem.fix_initial_state(start.state())
        problem.bound_state(N_STATES, airframe.elevator_min_rad, airframe.elevator_max_rad)
        problem.bound_control(0, -rate_limit, rate_limit)
        problem.bound_output(alpha_function(aircraft, theta), high=alpha_limit, scale=0.1)
        states, rates = warm if warm is not None else (guess_states, guess_rates)
        problem.set_initial_guess(states, np.clip(rates, -rate_limit, rate_limit))
        # MX with a mapped step: expanding to SX costs more in building the Hessian than it saves
        # converged escapes take 30-70 iterations; a failing one should fail in minutes, not ten
        return problem.solve(print_level=print_level, expand=False, max_iter=500)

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
