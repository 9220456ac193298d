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

__all__ = [
    "ALTITUDE_ROW",
    "N_ESCAPE_STATES",
    "STATE_SCALE",
    "CONTROL_SCALE",
    "EscapeStart",
    "OptimalEscape",
    "N_ESCAPE_PARAMETERS",
    "escape_dynamics",
    "alpha_function",
    "held_lateral_law",
    "scaled_microburst",
    "EscapeProblem",
    "solve_optimal_escape",
]

ALTITUDE_ROW = STATE_INDEX["h_m"]
N_ESCAPE_STATES = N_STATES + 1
STATE_SCALE = (100.0, 10.0, 10.0, 0.1, 0.1, 0.1, 0.1, 0.1, 0.1, 1000.0, 100.0, 100.0, 5e5, 0.1)
"""Typical magnitudes: u, v, w (m/s), p, q, r (rad/s), phi, theta, psi (rad), x, y, h (m),
thrust (N), elevator (rad)."""
CONTROL_SCALE = (0.1,)


@dataclass(frozen=True)
class EscapeStart:
    """Where the optimal escape begins: time (s), 13 aircraft states (SI), actuator positions
    (elevator, aileron, rudder; rad).

    Parameters
    ----------
    time_s : float
        Escape start, s.
    aircraft_state : tuple of 13 float
        The aircraft's state then (SI).
    actuators_rad : tuple of 3 float
        Elevator, aileron, rudder then, rad.
    """

    time_s: float
    aircraft_state: tuple
    actuators_rad: tuple

    def state(self) -> np.ndarray:
        """The 14 escape states: aircraft, then elevator.

        Returns
        -------
        numpy.ndarray (14,)
            The states.
        """
        return np.concatenate([np.asarray(self.aircraft_state, float),
                               [float(self.actuators_rad[0])]])


@dataclass
class OptimalEscape:
    """Result of :func:`solve_optimal_escape` (SI; angles in degrees only in ``as_dict``).

    Attributes
    ----------
    h_min_m : float
        Optimal minimum altitude at the nodes, m.
    h_min_between_nodes_m : float
        Minimum of the 10x finer re-integration, m.
    node_error_m : float
        Its largest altitude mismatch at the nodes, m.
    alpha_max_rad, alpha_limit_rad : float
        Largest angle of attack reached and its bound, rad.
    status : str
        IPOPT's status.
    iterations : int
        IPOPT iterations over the homotopy.
    solve_time_s : float
        Solve time, s.
    intervals, substeps : int
        Mesh.
    homotopy_steps : list of dict
        One record per solve.
    optimal : OptimalSolution
        The solution itself.
    """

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
        """JSON-ready summary (angles in degrees).

        Returns
        -------
        dict
            The summary.
        """
        return {"h_min_opt_m": self.h_min_m, "h_min_between_nodes_m": self.h_min_between_nodes_m,
                "node_error_m": self.node_error_m,
                "alpha_max_deg": math.degrees(self.alpha_max_rad),
                "alpha_limit_deg": math.degrees(self.alpha_limit_rad), "status": self.status,
                "iterations": self.iterations, "solve_time_s": self.solve_time_s,
                "intervals": self.intervals,
                "scheme": f"direct multiple shooting, RK4 x{self.substeps} per interval",
                "homotopy_steps": self.homotopy_steps}

    def history(self) -> dict:
        """Node time histories: time_s and the 14 states by name (SI).

        Returns
        -------
        dict
            Series name to a 1-D array over the nodes.
        """
        names = list(STATE_NAMES) + ["elevator_rad"]
        table = {"time_s": self.optimal.time_s}
        table.update({name: self.optimal.states[i] for i, name in enumerate(names)})
        return table


N_ESCAPE_PARAMETERS = 7
"""Parameters of the escape NLP: the microburst [f_r, f_h, D_m, x_c_m, y_c_m] (eq. 26), then the
aileron and rudder positions at the escape start (rad), which the held lateral law keeps."""


def _controls(aircraft: Aircraft, x, parameters, lateral_law):
    """Control vector [elevator, aileron, rudder, throttle = 1] of the 14-state x."""
    wind, jacobian = aircraft.microburst_wind(x[:N_STATES], parameters[:5])
    velocity_air, _ = aircraft.air_relative_motion(x[:N_STATES], wind, jacobian)
    _, _, beta = air_data(velocity_air)
    aileron, rudder = lateral_law(x[:N_STATES], beta, parameters[5:7])
    return ca.vertcat(x[N_STATES], aileron, rudder, 1.0)


def escape_dynamics(aircraft: Aircraft, lateral_law) -> ca.Function:
    """``f(x[14], elevator_rate[1], t, p[7]) -> x_dot`` at full throttle.

    Parameters
    ----------
    aircraft : windshear.symbolic.aircraft.Aircraft
        The symbolic 6-DOF aircraft.
    lateral_law : callable
        ``lateral_law(x[13], beta_rad, held_rad[2]) -> (aileron_rad, rudder_rad)`` as CasADi
        expressions; ``held_rad`` are the escape-start aileron and rudder positions.

    Returns
    -------
    casadi.Function
        The escape dynamics; ``p`` is laid out as :data:`N_ESCAPE_PARAMETERS` says.
    """
    x, rate, t = ca.SX.sym("x", N_ESCAPE_STATES), ca.SX.sym("elevator_rate"), ca.SX.sym("t")
    parameters = ca.SX.sym("p", N_ESCAPE_PARAMETERS)
    controls = _controls(aircraft, x, parameters, lateral_law)
    x_dot = aircraft.dynamics_function()(x[:N_STATES], controls, parameters[:5])
    return ca.Function("escape_dynamics", [x, rate, t, parameters], [ca.vertcat(x_dot, rate)],
                       ["x", "elevator_rate", "t", "p"], ["x_dot"])


def alpha_function(aircraft: Aircraft) -> ca.Function:
    """``alpha(x[14], microburst[5]) -> rad``, the air-relative angle of attack in the microburst.

    Parameters
    ----------
    aircraft : windshear.symbolic.aircraft.Aircraft
        The symbolic 6-DOF aircraft.

    Returns
    -------
    casadi.Function
        Angle of attack of the escape state (the elevator is the 14th state; throttle 1).
    """
    x, microburst = ca.SX.sym("x", N_ESCAPE_STATES), ca.SX.sym("microburst", 5)
    y = aircraft.output_function()(x[:N_STATES], ca.vertcat(x[N_STATES], 0.0, 0.0, 1.0),
                                   microburst)
    return ca.Function("alpha", [x, microburst], [y[1]], ["x", "microburst"], ["alpha_rad"])


def held_lateral_law(x, beta_rad, held_rad):
    """Aileron and rudder held at their escape-start positions.

    Parameters
    ----------
    x : casadi.SX (13,)
        Aircraft state (unused).
    beta_rad : casadi.SX
        Sideslip, rad (unused).
    held_rad : casadi.SX (2,)
        Aileron and rudder at the escape start, rad.

    Returns
    -------
    tuple
        (aileron_rad, rudder_rad).
    """
    return held_rad[0], held_rad[1]


def scaled_microburst(microburst, intensity: float) -> np.ndarray:
    """The microburst with both intensities f_r, f_h multiplied by ``intensity``.

    Parameters
    ----------
    microburst : sequence of 5 float
        [f_r, f_h, D_m, x_c_m, y_c_m], eq. (26).
    intensity : float
        Factor on f_r and f_h (the winds of eqs. 17-18 scale linearly with them).

    Returns
    -------
    numpy.ndarray (5,)
    """
    scaled = np.array(microburst, dtype=float)
    scaled[0:2] *= intensity
    return scaled


class EscapeProblem:
    """The optimal escape's NLP, built once and solved for any encounter.

    The encounter (start time, start state, horizon, microburst, start aileron and rudder) is a
    set of ``Opti`` parameters, so the regret study and the homotopy only run IPOPT again; the
    NLP and its derivatives are built once per mesh and limits.

    Parameters
    ----------
    intervals : int
        Shooting intervals over the horizon.
    substeps : int
        RK4 steps in each interval.
    alpha_max_rad : float, optional
        Angle-of-attack limit at every node, rad (default: the airframe's alpha_stall).
    airframe : windshear.symbolic.airframe.Airframe, optional
        Default: the Boeing 747-100 data.
    lateral_law : callable, optional
        ``lateral_law(x[13], beta_rad, held_rad[2]) -> (aileron_rad, rudder_rad)`` (default:
        :func:`held_lateral_law`).
    microburst_model : windshear.symbolic.microburst_models.MicroburstModel, optional
        The wind field (default: the paper's, eqs. 17-20).
    """

    def __init__(self, intervals: int = 100, substeps: int = 2, alpha_max_rad: float | None = None,
                 airframe: Airframe | None = None, lateral_law=None, microburst_model=None):
        self.airframe = airframe if airframe is not None else load_airframe()
        self.aircraft = Aircraft(self.airframe, microburst_model=microburst_model)
        stall = self.airframe.alpha_stall_rad
        self.alpha_limit_rad = stall if alpha_max_rad is None else float(alpha_max_rad)
        if not 0.0 < self.alpha_limit_rad <= stall + 1e-12:
            raise ValueError(f"alpha_max = {math.degrees(self.alpha_limit_rad):g} deg is out of "
                             f"range; allowed (0, {math.degrees(stall):g}] deg")
        self.intervals, self.substeps = intervals, substeps
        law = lateral_law if lateral_law is not None else held_lateral_law
        self.problem = MaxMinAltitudeProblem(escape_dynamics(self.aircraft, law), intervals,
                                             ALTITUDE_ROW, STATE_SCALE, CONTROL_SCALE, substeps)
        self.problem.bound_state(N_STATES, self.airframe.elevator_min_rad,
                                 self.airframe.elevator_max_rad)
        self.rate_limit_rad_s = self.airframe.elevator_rate_rad_s
        self.problem.bound_control(0, -self.rate_limit_rad_s, self.rate_limit_rad_s)
        alpha = alpha_function(self.aircraft)
        x, p = ca.SX.sym("x", N_ESCAPE_STATES), ca.SX.sym("p", N_ESCAPE_PARAMETERS)
        self.problem.bound_output(ca.Function("alpha_p", [x, p], [alpha(x, p[:5])]),
                                  high=self.alpha_limit_rad, scale=0.1)
        self.alpha = alpha.map(intervals + 1)

    def solve(self, start: EscapeStart, microburst, horizon_s: float, guess,
              homotopy_start: float = 0.5, print_level: int = 0) -> OptimalEscape:
        """Maximise the minimum altitude of the escape from ``start`` over ``horizon_s`` seconds.

        Parameters
        ----------
        start : EscapeStart
            Escape start time, state and actuator positions.
        microburst : sequence of 5 float
            [f_r, f_h, D_m, x_c_m, y_c_m], eq. (26).
        horizon_s : float
            Length of the escape, s.
        guess : (states[14 x intervals+1], elevator_rates[1 x intervals])
            Initial guess at the nodes.
        homotopy_start : float
            If the full-intensity solve fails, the continuation starts at this fraction of
            f_r, f_h.
        print_level : int
            IPOPT's output level.

        Returns
        -------
        OptimalEscape

        Raises
        ------
        windshear.optimal.problem.SolverFailure
            If IPOPT fails, also after the homotopy.
        """
        n = self.intervals
        guess_states, guess_rates = (np.asarray(g, dtype=float) for g in guess)
        if guess_states.shape != (N_ESCAPE_STATES, n + 1) or guess_rates.shape != (1, n):
            raise ValueError(f"guess must be states ({N_ESCAPE_STATES}, {n + 1}) and elevator "
                             f"rates (1, {n}); got {guess_states.shape} and {guess_rates.shape}")
        problem = self.problem
        problem.set_start(start.state(), horizon_s, start.time_s)
        held = [float(start.actuators_rad[1]), float(start.actuators_rad[2])]

        def solve(intensity, warm):
            problem.set_parameters(np.concatenate([scaled_microburst(microburst, intensity), held]))
            states, rates = warm if warm is not None else (guess_states, guess_rates)
            problem.set_initial_guess(states, np.clip(rates, -self.rate_limit_rad_s,
                                                      self.rate_limit_rad_s))
            # MX with a mapped step: expanding to SX costs more in building the Hessian than it
            # saves; converged escapes take 30-70 iterations, a failing one should fail in minutes
            return problem.solve(print_level=print_level, expand=False, max_iter=500)

        solution, path = solve_with_homotopy(solve, 1.0, homotopy_start)
        check = solution.between_nodes(refine=10, altitude_row=ALTITUDE_ROW)
        alpha = np.array(self.alpha(solution.states, np.asarray(microburst, float)))
        return OptimalEscape(
            h_min_m=solution.min_altitude, h_min_between_nodes_m=check["min_altitude"],
            node_error_m=float(check["node_error"][ALTITUDE_ROW]),
            alpha_max_rad=float(np.max(alpha)), alpha_limit_rad=self.alpha_limit_rad,
            status=solution.status, iterations=sum(p["iterations"] for p in path),
            solve_time_s=sum(p["solve_time_s"] for p in path), intervals=n,
            substeps=self.substeps, homotopy_steps=path, optimal=solution)


def solve_optimal_escape(start: EscapeStart, microburst, horizon_s: float, guess,
                         intervals: int = 100, substeps: int = 2,
                         alpha_max_rad: float | None = None, airframe: Airframe | None = None,
                         lateral_law=None, homotopy_start: float = 0.5,
                         print_level: int = 0) -> OptimalEscape:
    """Maximise the minimum altitude of one escape (builds an :class:`EscapeProblem` and solves).

    For many encounters build one :class:`EscapeProblem` and call its ``solve``.

    Parameters
    ----------
    start : EscapeStart
        Escape start time, state and actuator positions.
    microburst : sequence of 5 float
        [f_r, f_h, D_m, x_c_m, y_c_m], eq. (26).
    horizon_s : float
        Length of the escape, s (the strategies run to the simulator's final time).
    guess : (states[14 x intervals+1], elevator_rates[1 x intervals])
        Initial guess at the nodes, normally a simulated strategy's trajectory (the module
        depends on nothing but :mod:`windshear.symbolic`; the caller simulates).
    intervals, substeps : int
        Shooting intervals over the horizon and RK4 steps in each.
    alpha_max_rad : float, optional
        Angle-of-attack limit, rad (default: the airframe's alpha_stall).
    airframe : windshear.symbolic.airframe.Airframe, optional
        Default: the Boeing 747-100 data.
    lateral_law : callable, optional
        ``lateral_law(x[13], beta_rad, held_rad[2]) -> (aileron_rad, rudder_rad)`` as CasADi
        expressions (default: both held at their escape-start positions).
    homotopy_start : float
        If the full-intensity solve fails, the continuation starts at this fraction of f_r, f_h.
    print_level : int
        IPOPT's output level.

    Returns
    -------
    OptimalEscape

    Raises
    ------
    windshear.optimal.problem.SolverFailure
        If IPOPT fails, also after the homotopy.
    """
    problem = EscapeProblem(intervals, substeps, alpha_max_rad, airframe, lateral_law)
    return problem.solve(start, microburst, horizon_s, guess, homotopy_start, print_level)
