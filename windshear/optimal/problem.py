"""A max-min-altitude optimal control problem by direct multiple shooting (CasADi Opti + IPOPT).

Why multiple shooting rather than collocation: the step between nodes is the same verified
fixed-step RK4 the simulator uses, so the optimum is a trajectory of the simulator's own model;
the piecewise wind definitions (``if_else`` joins) stay inside the step instead of becoming
collocation equations; and the node defects are the only equality constraints, which keeps the
NLP small (a few thousand variables for a 6-DOF escape). Accuracy between the nodes is checked
afterwards by :meth:`OptimalSolution.between_nodes`, which re-integrates the optimal controls
with a finer step.

The objective ``max min_i h(t_i)`` is a Chebyshev problem; it is stated with an epigraph
variable ``h_low``: ``h(t_i) >= h_low`` at every node, maximise ``h_low``.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import casadi as ca
import numpy as np

from windshear.symbolic.integrators import rk4_step_timed

__all__ = ["SolverFailure", "ShootingStep", "OptimalSolution", "MaxMinAltitudeProblem"]


class SolverFailure(RuntimeError):
    """IPOPT did not converge: never a solution. Carries the status and the last iterate.

    Parameters
    ----------
    status : str
        IPOPT's ``return_status``.
    iterations : int
        Iterations done.
    solve_time_s : float
        Time spent, s.
    last_iterate : OptimalSolution or None
        Where IPOPT stopped.

    Attributes
    ----------
    status : str
        IPOPT's ``return_status``.
    iterations : int
    solve_time_s : float
    last_iterate : OptimalSolution
        The point IPOPT stopped at, for diagnosis only (``success`` is False).
    """

    def __init__(self, status: str, iterations: int, solve_time_s: float, last_iterate):
        super().__init__(f"IPOPT failed: {status} after {iterations} iterations "
                         f"({solve_time_s:.1f} s)")
        self.status = status
        self.iterations = iterations
        self.solve_time_s = solve_time_s
        self.last_iterate = last_iterate


@dataclass(frozen=True)
class ShootingStep:
    """``x_next = step(x, u, t, dt, p)``: ``substeps`` RK4 steps over one interval of ``dt`` seconds.

    Built from ``dynamics(x, u, t, p) -> x_dot``. The interval length, the start time and the
    parameters are inputs, not constants, so one compiled step serves every horizon and every
    encounter, and the between-node check calls the same step with ``dt / n``.

    Parameters
    ----------
    dynamics : casadi.Function
        ``f(x[nx], u[nu], t, p[np]) -> x_dot`` (t in s; ``p`` may be empty, 0 x 1).
    substeps : int
        RK4 steps per interval.
    """

    dynamics: ca.Function
    substeps: int

    def function(self) -> ca.Function:
        """The step as a CasADi Function ``shooting_step(x, u, t, dt, p) -> x_next``.

        Returns
        -------
        casadi.Function
            The step.
        """
        nx, nu, n_p = (self.dynamics.size1_in(i) for i in (0, 1, 3))
        x, u, t, dt = ca.SX.sym("x", nx), ca.SX.sym("u", nu), ca.SX.sym("t"), ca.SX.sym("dt")
        p = ca.SX.sym("p", n_p)
        h = dt / self.substeps
        state = x
        for j in range(self.substeps):
            state = rk4_step_timed(lambda z, tt: self.dynamics(z, u, tt, p), state, t + j * h, h)
        # cse: the RK4 stages and substeps repeat the same air data and wind terms; merged, the
        # step's derivatives (most of an IPOPT iteration) cost less: the escape's solve 1.4x,
        # the abort landing's 1.6x faster, to the same optimum (docs/optimal.md)
        return ca.Function("shooting_step", [x, u, t, dt, p], [state],
                           ["x", "u", "t", "dt", "p"], ["x_next"], {"cse": True})


@dataclass
class OptimalSolution:
    """A converged (or, inside SolverFailure, the last) iterate of a :class:`MaxMinAltitudeProblem`.

    Attributes
    ----------
    time_s : numpy.ndarray (intervals + 1,)
        Node times, s.
    states : numpy.ndarray (n_states, intervals + 1)
        States at the nodes.
    controls : numpy.ndarray (n_controls, intervals)
        Controls, held over each interval.
    min_altitude : float
        The epigraph bound, in the problem's altitude unit.
    status : str
        IPOPT's ``return_status``.
    success : bool
        True if IPOPT reports success (only such a solution is ever returned by ``solve``).
    iterations : int
        IPOPT iterations.
    solve_time_s : float
        Wall time of the solve, s.
    step : ShootingStep
        The step the nodes are joined by.
    parameters : numpy.ndarray (np,)
        Values of the problem's parameters in this solve.
    """

    time_s: np.ndarray
    states: np.ndarray
    controls: np.ndarray
    min_altitude: float
    status: str
    success: bool
    iterations: int
    solve_time_s: float
    step: ShootingStep = field(repr=False)
    parameters: np.ndarray = field(repr=False, default_factory=lambda: np.zeros(0))

    def between_nodes(self, refine: int = 10, altitude_row: int = 1) -> dict:
        """Re-integrate the optimal controls from the initial state with ``refine`` times more steps.

        Parameters
        ----------
        refine : int
            Fine steps per shooting interval.
        altitude_row : int
            Index of the altitude in the state.

        Returns
        -------
        dict
            ``node_error``: the largest mismatch between the fine trajectory and the nodes, per
            state, in the states' units; ``min_altitude``: the minimum altitude over all fine
            steps, which is what the aircraft really reaches between the nodes (the epigraph
            constrains only the nodes); ``fine_states``: the fine trajectory.
        """
        n = self.controls.shape[1] * refine
        times = np.repeat(self.time_s[:-1], refine) + np.tile(np.arange(refine), n // refine) * (
            np.repeat(np.diff(self.time_s), refine) / refine)
        fine_dt = np.repeat(np.diff(self.time_s), refine) / refine
        fine = np.array(self.step.function().mapaccum(n)(
            self.states[:, 0], np.repeat(self.controls, refine, axis=1), times[None, :],
            fine_dt[None, :], self.parameters))
        fine = np.hstack([self.states[:, :1], fine])
        node_error = np.max(np.abs(fine[:, refine::refine] - self.states[:, 1:]), axis=1)
        return {"node_error": node_error, "min_altitude": float(fine[altitude_row].min()),
                "fine_states": fine}


class MaxMinAltitudeProblem:
    """Maximise the minimum altitude over a horizon by direct multiple shooting.

    The problem is built once. What changes from one solve to the next (the start time, the
    horizon, the initial state and the parameters of the dynamics, e.g. a microburst or a wind
    intensity) are ``Opti`` parameters, set by :meth:`set_start` and :meth:`set_parameters`, so a
    study of many encounters or a homotopy builds one NLP and one solver (rockit's repeated-solve
    pattern), and only IPOPT runs again.

    Parameters
    ----------
    dynamics : casadi.Function
        ``f(x[nx], u[nu], t, p[np]) -> x_dot``; t in s, ``p`` the problem's parameters (may be
        empty, 0 x 1).
    intervals : int
        Shooting intervals (nodes are ``intervals + 1``), equal in length.
    altitude_row : int
        Index of the altitude in the state.
    state_scale, control_scale : sequence of float
        Typical magnitudes; the decision variables are the states divided by these (IPOPT
        converges badly when 1e5 N of thrust sits next to 0.1 rad of pitch).
    substeps : int
        RK4 steps per interval.
    threads : int
        Threads of the mapped shooting step, and so of its derivatives: IPOPT's Hessian and
        Jacobian are most of a solve (5.2 s and 2.2 s of the benchmark escape's 7.9 s), and two
        threads halve them to the same optimum, bit for bit (the intervals' derivatives are
        independent and summed in the same order).

    Notes
    -----
    Use: :meth:`set_start` (and :meth:`set_parameters`), bounds, :meth:`set_initial_guess`, then
    :meth:`solve`; then set new values and solve again.
    """

    def __init__(self, dynamics: ca.Function, intervals: int, altitude_row: int,
                 state_scale, control_scale, substeps: int = 2, threads: int = 2):
        if intervals < 2:
            raise ValueError(f"intervals = {intervals}; allowed >= 2")
        self.nx = dynamics.size1_in(0)
        self.nu = dynamics.size1_in(1)
        self.n_parameters = dynamics.size1_in(3)
        self.intervals = intervals
        self.altitude_row = altitude_row
        self.shooting_step = ShootingStep(dynamics, substeps)
        self._state_scale = np.asarray(state_scale, dtype=float)
        self._control_scale = np.asarray(control_scale, dtype=float)
        self.opti = ca.Opti()
        self._start_time = self.opti.parameter()
        self._horizon = self.opti.parameter()
        self._initial_state = self.opti.parameter(self.nx)
        self._parameters = self.opti.parameter(self.n_parameters) if self.n_parameters else ca.DM(0, 1)
        self._scaled_states = self.opti.variable(self.nx, intervals + 1)
        self._scaled_controls = self.opti.variable(self.nu, intervals)
        self.states = ca.diag(ca.DM(self._state_scale)) @ self._scaled_states
        self.controls = ca.diag(ca.DM(self._control_scale)) @ self._scaled_controls
        altitude_scale = self._state_scale[altitude_row]
        self._scaled_low = self.opti.variable()
        self.min_altitude = altitude_scale * self._scaled_low
        dt = self._horizon / intervals
        times = self._start_time + dt * ca.DM(np.arange(intervals)).T
        step = self.shooting_step.function().map(intervals, "thread", max(1, int(threads)))
        next_states = step(self.states[:, :-1], self.controls, times, dt, self._parameters)
        self.opti.subject_to(self._scaled_states[:, 1:]
                             == ca.diag(ca.DM(1.0 / self._state_scale)) @ next_states)
        self.opti.subject_to(self._scaled_states[:, 0]
                             == ca.diag(ca.DM(1.0 / self._state_scale)) @ self._initial_state)
        self.opti.subject_to(self._scaled_states[altitude_row, :] >= self._scaled_low)
        self.opti.minimize(-self._scaled_low)
        self._solver_options = None

    # -- the encounter (parameters: no rebuild) ------------------------------------------------
    def set_start(self, x0, horizon_s: float, t0_s: float = 0.0) -> None:
        """Start the escape from state ``x0`` at time ``t0_s`` (s) and fly ``horizon_s`` seconds.

        Parameters
        ----------
        x0 : sequence of float (nx,)
            Initial state, in the state's units.
        horizon_s : float
            Final time minus initial time, s (positive).
        t0_s : float
            Initial time, s (the dynamics may depend on time).
        """
        if not horizon_s > 0.0:
            raise ValueError(f"horizon_s = {horizon_s:g}; must be positive")
        self.opti.set_value(self._initial_state, np.asarray(x0, dtype=float))
        self.opti.set_value(self._horizon, float(horizon_s))
        self.opti.set_value(self._start_time, float(t0_s))

    def set_parameters(self, values) -> None:
        """Set the parameters ``p`` of the dynamics (and of the outputs) for the next solve.

        Parameters
        ----------
        values : sequence of float (np,)
            One value per parameter, in the dynamics' units.
        """
        values = np.asarray(values, dtype=float).ravel()
        if values.size != self.n_parameters:
            raise ValueError(f"{values.size} parameter values given; the dynamics take "
                             f"{self.n_parameters}")
        if self.n_parameters:
            self.opti.set_value(self._parameters, values)

    def node_times_s(self) -> np.ndarray:
        """Node times of the current start and horizon, s (intervals + 1,).

        Returns
        -------
        numpy.ndarray
            Node times, s.
        """
        try:
            t0, horizon = self.opti.value(self._start_time), self.opti.value(self._horizon)
        except RuntimeError:
            raise ValueError("no start set: call set_start first") from None
        return t0 + np.linspace(0.0, horizon, self.intervals + 1)

    def _parameter_values(self) -> np.ndarray:
        if not self.n_parameters:
            return np.zeros(0)
        try:
            return np.atleast_1d(np.array(self.opti.value(self._parameters), dtype=float)).ravel()
        except RuntimeError:
            raise ValueError("parameters not set: call set_parameters first") from None

    # -- bounds ----------------------------------------------------------------------------
    def bound_state(self, row: int, low=-np.inf, high=np.inf, nodes=slice(None)) -> None:
        """``low <= x[row] <= high`` at the chosen nodes (all by default).

        Parameters
        ----------
        row : int
            Index of the state.
        low, high : float
            Bounds in the state's unit (an infinite bound adds no constraint).
        nodes : int or slice
            The nodes the bound holds at.
        """
        scaled = self._scaled_states[row, nodes]
        s = self._state_scale[row]
        if np.isfinite(low):
            self.opti.subject_to(scaled >= low / s)
        if np.isfinite(high):
            self.opti.subject_to(scaled <= high / s)

    def bound_control(self, row: int, low: float, high: float) -> None:
        """``low <= u[row] <= high`` on every interval (a rate bound when u is a rate).

        Parameters
        ----------
        row : int
            Index of the control.
        low, high : float
            Bounds in the control's unit.
        """
        s = self._control_scale[row]
        self.opti.subject_to(self.opti.bounded(low / s, self._scaled_controls[row, :], high / s))

    def bound_output(self, output: ca.Function, low=-np.inf, high=np.inf, scale: float = 1.0) -> None:
        """``low <= output(x, p) <= high`` at every node, for a scalar Function of the state.

        Parameters
        ----------
        output : casadi.Function
            ``output(x[nx]) -> scalar`` or ``output(x[nx], p[np]) -> scalar``.
        low, high : float
            Bounds in the output's unit.
        scale : float
            Typical magnitude of the output (the constraint is stated divided by it).
        """
        mapped = output.map(self.intervals + 1)
        values = (mapped(self.states) if output.n_in() == 1
                  else mapped(self.states, self._parameters)) / scale
        if np.isfinite(low):
            self.opti.subject_to(values >= low / scale)
        if np.isfinite(high):
            self.opti.subject_to(values <= high / scale)

    def set_initial_guess(self, states, controls, min_altitude: float | None = None) -> None:
        """Initial guess of the next solve.

        Parameters
        ----------
        states : array_like (nx, intervals + 1)
            States at the nodes.
        controls : array_like (nu, intervals)
            Controls on the intervals.
        min_altitude : float, optional
            Guess of the epigraph bound (default: the lowest altitude of ``states``).
        """
        states = np.asarray(states, dtype=float)
        controls = np.asarray(controls, dtype=float)
        self.opti.set_initial(self._scaled_states, states / self._state_scale[:, None])
        self.opti.set_initial(self._scaled_controls, controls / self._control_scale[:, None])
        low = states[self.altitude_row].min() if min_altitude is None else min_altitude
        self.opti.set_initial(self._scaled_low, low / self._state_scale[self.altitude_row])

    # -- solution ------------------------------------------------------------------------------
    def solve(self, max_iter: int = 3000, tol: float = 1e-8, print_level: int = 0,
              expand: bool = True) -> OptimalSolution:
        """Solve with IPOPT; raise :class:`SolverFailure` unless it reports success.

        The solver is created at the first call and kept while the options stay the same.

        Parameters
        ----------
        max_iter : int
            IPOPT's iteration limit.
        tol : float
            IPOPT's convergence tolerance.
        print_level : int
            IPOPT's output level (0: silent).
        expand : bool
            Expand the MX graph to SX before solving (faster for small steps, slower to build
            for a mapped 6-DOF step).

        Returns
        -------
        OptimalSolution

        Raises
        ------
        SolverFailure
            If IPOPT does not report success; it carries the last iterate.
        """
        times, parameters = self.node_times_s(), self._parameter_values()
        options = (max_iter, tol, print_level, expand)
        if options != self._solver_options:
            self.opti.solver("ipopt", {"expand": expand, "print_time": False},
                             {"print_level": print_level, "max_iter": max_iter, "tol": tol,
                              "sb": "yes"})
            self._solver_options = options
        start = time.perf_counter()
        try:
            result = self.opti.solve()
            stats, value = result.stats(), result.value
        except RuntimeError:
            stats, value = self.opti.stats(), self.opti.debug.value
        elapsed = time.perf_counter() - start
        status = str(stats.get("return_status", "unknown"))
        success = bool(stats.get("success", False)) and status in (
            "Solve_Succeeded", "Solved_To_Acceptable_Level")
        solution = OptimalSolution(
            time_s=times, states=np.array(value(self.states)).reshape(self.nx, -1),
            controls=np.array(value(self.controls)).reshape(self.nu, -1),
            min_altitude=float(value(self.min_altitude)), status=status, success=success,
            iterations=int(stats.get("iter_count", -1)), solve_time_s=elapsed,
            step=self.shooting_step, parameters=parameters)
        if not success:
            raise SolverFailure(status, solution.iterations, elapsed, solution)
        return solution
