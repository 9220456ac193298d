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


class SolverFailure(RuntimeError):
    """IPOPT did not converge: never a solution. Carries the status and the last iterate.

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
    """``x_next = step(x, u, t)`` over one interval, built from ``f(x, u, t) -> x_dot``.

    ``substeps`` RK4 steps per interval; :meth:`refined` gives the same step cut ``n`` times finer
    (for the between-node check).
    """

    dynamics: ca.Function
    interval_s: float
    substeps: int

    def function(self) -> ca.Function:
        nx = self.dynamics.size1_in(0)
        nu = self.dynamics.size1_in(1)
        x, u, t = ca.SX.sym("x", nx), ca.SX.sym("u", nu), ca.SX.sym("t")
        h = self.interval_s / self.substeps
        state = x
        for j in range(self.substeps):
            state = rk4_step_timed(lambda z, tt: self.dynamics(z, u, tt), state, t + j * h, h)
        return ca.Function("shooting_step", [x, u, t], [state], ["x", "u", "t"], ["x_next"])

    def refined(self, n: int) -> ca.Function:
        """The step over ``1/n`` of the interval (same substeps): ``n`` of them span one interval."""
        return ShootingStep(self.dynamics, self.interval_s / n, self.substeps).function()


@dataclass
class OptimalSolution:
    """A converged (or, inside SolverFailure, the last) iterate of a :class:`MaxMinAltitudeProblem`.

    ``states`` is (n_states, intervals + 1) at the nodes ``time_s``; ``controls`` is
    (n_controls, intervals), held over each interval. ``min_altitude`` is the epigraph bound in
    the problem's altitude unit.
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

    def between_nodes(self, refine: int = 10, altitude_row: int = 1) -> dict:
        """Re-integrate the optimal controls from the initial state with ``refine`` times more steps.

        Returns the largest node mismatch of the fine trajectory (per state, in the states'
        units) and its minimum altitude over all fine steps, which is what the aircraft really
        reaches between the nodes (the epigraph constrains only the nodes).
        """
        n = self.controls.shape[1] * refine
        times = np.repeat(self.time_s[:-1], refine) + np.tile(np.arange(refine), n // refine) * (
            np.repeat(np.diff(self.time_s), refine) / refine)
        fine = np.array(self.step.refined(refine).mapaccum(n)(
            self.states[:, 0], np.repeat(self.controls, refine, axis=1), times[None, :]))
        fine = np.hstack([self.states[:, :1], fine])
        node_error = np.max(np.abs(fine[:, refine::refine] - self.states[:, 1:]), axis=1)
        return {"node_error": node_error, "min_altitude": float(fine[altitude_row].min()),
                "fine_states": fine}


class MaxMinAltitudeProblem:
    """Maximise the minimum altitude over a fixed horizon by direct multiple shooting.

    Parameters
    ----------
    dynamics : casadi.Function
        ``f(x[nx], u[nu], t) -> x_dot``.
    horizon_s : float
        Fixed final time minus initial time.
    intervals : int
        Shooting intervals (nodes are ``intervals + 1``).
    altitude_row : int
        Index of the altitude in the state.
    state_scale, control_scale : sequence of float
        Typical magnitudes; the decision variables are the states divided by these (IPOPT
        converges badly when 1e5 N of thrust sits next to 0.1 rad of pitch).
    substeps : int
        RK4 steps per interval.
    t0 : float
        Initial time (the dynamics may depend on time).

    Use: :meth:`fix_initial_state`, bounds, :meth:`set_initial_guess`, then :meth:`solve`.
    """

    def __init__(self, dynamics: ca.Function, horizon_s: float, intervals: int, altitude_row: int,
                 state_scale, control_scale, substeps: int = 2, t0: float = 0.0):
        if intervals < 2:
            raise ValueError(f"intervals = {intervals}; allowed >= 2")
        if horizon_s <= 0.0:
            raise ValueError(f"horizon_s = {horizon_s:g}; must be positive")
        self.nx = dynamics.size1_in(0)
        self.nu = dynamics.size1_in(1)
        self.intervals = intervals
        self.altitude_row = altitude_row
        self.time_s = t0 + np.linspace(0.0, horizon_s, intervals + 1)
        self.shooting_step = ShootingStep(dynamics, horizon_s / intervals, substeps)
        self._state_scale = np.asarray(state_scale, dtype=float)
        self._control_scale = np.asarray(control_scale, dtype=float)
        self.opti = ca.Opti()
        self._scaled_states = self.opti.variable(self.nx, intervals + 1)
        self._scaled_controls = self.opti.variable(self.nu, intervals)
        self.states = ca.diag(ca.DM(self._state_scale)) @ self._scaled_states
        self.controls = ca.diag(ca.DM(self._control_scale)) @ self._scaled_controls
        altitude_scale = self._state_scale[altitude_row]
        self._scaled_low = self.opti.variable()
        self.min_altitude = altitude_scale * self._scaled_low
        step = self.shooting_step.function().map(intervals)
        next_states = step(self.states[:, :-1], self.controls, ca.DM(self.time_s[:-1]).T)
        self.opti.subject_to(self._scaled_states[:, 1:]
                             == ca.diag(ca.DM(1.0 / self._state_scale)) @ next_states)
        self.opti.subject_to(self._scaled_states[altitude_row, :] >= self._scaled_low)

    # -- problem statement -------------------------------------------------------------------
    def fix_initial_state(self, x0) -> None:
        self.opti.subject_to(self._scaled_states[:, 0] == np.asarray(x0, float) / self._state_scale)

    def bound_state(self, row: int, low=-np.inf, high=np.inf, nodes=slice(None)) -> None:
        """``low <= x[row] <= high`` at the chosen nodes (all by default)."""
        scaled = self._scaled_states[row, nodes]
        s = self._state_scale[row]
        if np.isfinite(low):
            self.opti.subject_to(scaled >= low / s)
        if np.isfinite(high):
            self.opti.subject_to(scaled <= high / s)

    def bound_control(self, row: int, low: float, high: float) -> None:
        """``low <= u[row] <= high`` on every interval (a rate bound when u is a rate)."""
        s = self._control_scale[row]
        self.opti.subject_to(self.opti.bounded(low / s, self._scaled_controls[row, :], high / s))

    def bound_output(self, output: ca.Function, low=-np.inf, high=np.inf, scale: float = 1.0) -> None:
        """``low <= output(x) <= high`` at every node, for a scalar Function of the state."""
        values = output.map(self.intervals + 1)(self.states) / scale
        if np.isfinite(low):
            self.opti.subject_to(values >= low / scale)
        if np.isfinite(high):
            self.opti.subject_to(values <= high / scale)

    def set_initial_guess(self, states, controls, min_altitude: float | None = None) -> None:
        states = np.asarray(states, dtype=float)
        controls = np.asarray(controls, dtype=float)
        self.opti.set_initial(self._scaled_states, states / self._state_scale[:, None])
        self.opti.set_initial(self._scaled_controls, controls / self._control_scale[:, None])
        low = states[self.altitude_row].min() if min_altitude is None else min_altitude
        self.opti.set_initial(self._scaled_low, low / self._state_scale[self.altitude_row])

    # -- solution ------------------------------------------------------------------------------
    def solve(self, max_iter: int = 3000, tol: float = 1e-8, print_level: int = 0,
              expand: bool = True) -> OptimalSolution:
        """Solve with IPOPT; raise :class:`SolverFailure` unless it reports success."""
        self.opti.minimize(-self._scaled_low)
        self.opti.solver("ipopt", {"expand": expand, "print_time": False},
                         {"print_level": print_level, "max_iter": max_iter, "tol": tol,
                          "sb": "yes"})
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
            time_s=self.time_s, states=np.array(value(self.states)).reshape(self.nx, -1),
            controls=np.array(value(self.controls)).reshape(self.nu, -1),
            min_altitude=float(value(self.min_altitude)), status=status, success=success,
            iterations=int(stats.get("iter_count", -1)), solve_time_s=elapsed,
            step=self.shooting_step)
        if not success:
            raise SolverFailure(status, solution.iterations, elapsed, solution)
        return solution
