"""The abort-landing benchmark (Boeing 727, point mass; Miele, Wang & Melvin 1987; Bulirsch,
Montrone & Pesch 1991), in the sources' US customary units.

States x (ft), h (ft), V (ft/s, airspeed), gamma (rad, air-relative), alpha (rad); control
u = d(alpha)/dt (rad/s). Wind rates by the exact chain rule along the path (the ICLOCS2 version
differences them instead). Maximise the minimum altitude over [0, 40] s with
:class:`windshear.optimal.problem.MaxMinAltitudeProblem`. Data: docs/optimal.md and
the benchmark sheet it cites.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import casadi as ca
import numpy as np

from windshear.base.ranges import check_number
from windshear.optimal.homotopy import solve_with_homotopy
from windshear.optimal.problem import MaxMinAltitudeProblem, OptimalSolution

__all__ = [
    "G_FT_S2",
    "MASS_SLUG",
    "RHO_SLUG_FT3",
    "AREA_FT2",
    "ALPHA_STAR",
    "ALPHA_MAX",
    "DELTA",
    "H_STAR",
    "WC",
    "X0",
    "GAMMA_FINAL",
    "T_FINAL_S",
    "wind_a",
    "wind_b",
    "dynamics",
    "dynamics_function",
    "STATE_SCALE",
    "RATE_LIMIT_RAD_S",
    "AbortLandingSolution",
    "abort_landing_problem",
    "solve_fixed_k",
    "check_arguments",
    "solve_abort_landing",
]

# Units as in the sources: ft, s, slug, lbf, rad.
G_FT_S2 = 32.172
MASS_SLUG = 4662.0
RHO_SLUG_FT3 = 0.2203e-2
AREA_FT2 = 1560.0
A0, A1, A2 = 44564.0, -23.98, 0.01442
"""Thrust at full power ``A0 + A1 V + A2 V^2``: lbf, lbf s/ft, lbf s^2/ft^2."""
B0, B1, B2 = 0.1552333, 0.12369148, 2.4202651
"""Drag coefficient ``B0 + B1 alpha + B2 alpha^2``: dimensionless, 1/rad, 1/rad^2."""
C0, C1, C2 = 0.7125, 6.0876766, -9.0277175
"""Lift coefficient ``C0 + C1 alpha`` (+ ``C2 (alpha - alpha*)^2`` past alpha*): 1, 1/rad, 1/rad^2."""
ALPHA_STAR = math.radians(12.0)
"""alpha* of the lift break, rad."""
ALPHA_MAX = math.radians(17.2)
"""Largest angle of attack, rad."""
DELTA = math.radians(2.0)
"""Thrust inclination to the body axis, rad."""
BETA0, BETA0_DOT = 0.3825, 0.2
"""Power setting at t = 0 (fraction of full) and its rate until full power, 1/s."""
H_STAR = 1000.0
"""Height scale of the downdraft, ft."""
WA, WB = 6e-8, -4e-11
"""Shape of the horizontal wind A(x) in its transition zones: ft/s per ft^3, per ft^4."""
WC = -math.log(25.0 / 30.6) * 1e-12
"""Shape of the downdraft's core, 1/ft^4."""
WD, WE = -8.028808625e-8, 6.280834899e-11
"""Shape of the vertical wind B(x) in its transition zones: ft/s per ft^3, per ft^4."""
X0 = (0.0, 600.0, 239.7, math.radians(-2.249), math.radians(7.353))
"""Initial state: x (ft), h (ft), V (ft/s), gamma (rad), alpha (rad)."""
GAMMA_FINAL = math.radians(7.431)
"""Flight-path angle at the end, rad."""
T_FINAL_S = 40.0


def wind_a(x):
    """Horizontal wind shape A(x), ft/s.

    Parameters
    ----------
    x : casadi.SX
        Horizontal distance, ft.

    Returns
    -------
    casadi.SX or float
        A(x), ft/s.
    """
    return ca.if_else(x <= 500.0, -50.0 + WA * x**3 + WB * x**4,
           ca.if_else(x <= 4100.0, (x - 2300.0) / 40.0,
           ca.if_else(x <= 4600.0, 50.0 - WA * (4600.0 - x) ** 3 - WB * (4600.0 - x) ** 4,
                      50.0)))


def wind_b(x):
    """Vertical wind shape B(x), ft/s.

    Parameters
    ----------
    x : casadi.SX
        Horizontal distance, ft.

    Returns
    -------
    casadi.SX or float
        B(x), ft/s.
    """
    return ca.if_else(x <= 500.0, WD * x**3 + WE * x**4,
           ca.if_else(x <= 4100.0, -51.0 * ca.exp(-WC * (x - 2300.0) ** 4),
           ca.if_else(x <= 4600.0, WD * (4600.0 - x) ** 3 + WE * (4600.0 - x) ** 4, 0.0)))


def dynamics(state, u, t, k):
    """State derivative of the benchmark (ft, ft/s, rad, rad/s) at time t (s), intensity k.

    Parameters
    ----------
    state : casadi.SX (5,)
        x (ft), h (ft), V (ft/s), gamma (rad), alpha (rad).
    u : casadi.SX
        d alpha / dt, rad/s.
    t : casadi.SX
        Time, s.
    k : casadi.SX or float
        Wind intensity.

    Returns
    -------
    casadi.SX
        The state derivative.
    """
    x, h, v, gamma, alpha = (state[i] for i in range(5))
    xs = ca.SX.sym("xs")
    da = ca.Function("da", [xs], [ca.jacobian(wind_a(xs), xs)])
    db = ca.Function("db", [xs], [ca.jacobian(wind_b(xs), xs)])
    w_x = k * wind_a(x)
    w_h = k * h / H_STAR * wind_b(x)
    x_dot = v * ca.cos(gamma) + w_x
    h_dot = v * ca.sin(gamma) + w_h
    w_x_dot = k * da(x) * x_dot
    w_h_dot = k * (h_dot / H_STAR * wind_b(x) + h / H_STAR * db(x) * x_dot)
    beta = ca.fmin(BETA0 + BETA0_DOT * t, 1.0)
    thrust = beta * (A0 + A1 * v + A2 * v**2)
    drag = 0.5 * RHO_SLUG_FT3 * AREA_FT2 * v**2 * (B0 + B1 * alpha + B2 * alpha**2)
    c_lift = C0 + C1 * alpha + ca.if_else(alpha > ALPHA_STAR, C2 * (alpha - ALPHA_STAR) ** 2, 0.0)
    lift = 0.5 * RHO_SLUG_FT3 * AREA_FT2 * v**2 * c_lift
    v_dot = (thrust / MASS_SLUG * ca.cos(alpha + DELTA) - drag / MASS_SLUG
             - G_FT_S2 * ca.sin(gamma) - (w_x_dot * ca.cos(gamma) + w_h_dot * ca.sin(gamma)))
    gamma_dot = (thrust / (MASS_SLUG * v) * ca.sin(alpha + DELTA) + lift / (MASS_SLUG * v)
                 - G_FT_S2 / v * ca.cos(gamma)
                 + (w_x_dot * ca.sin(gamma) - w_h_dot * ca.cos(gamma)) / v)
    return ca.vertcat(x_dot, h_dot, v_dot, gamma_dot, u)


def dynamics_function() -> ca.Function:
    """``f(x[5], u[1], t, k[1]) -> x_dot``: the benchmark's dynamics with the wind intensity k
    as a parameter (so one NLP serves every k of a homotopy or a table).

    Returns
    -------
    casadi.Function
        The dynamics.
    """
    s, u, t, k = ca.SX.sym("x", 5), ca.SX.sym("u"), ca.SX.sym("t"), ca.SX.sym("k")
    return ca.Function("abort_landing", [s, u, t, k], [dynamics(s, u, t, k)],
                       ["x", "u", "t", "k"], ["x_dot"])


STATE_SCALE = (1e4, 1e3, 1e2, 0.1, 0.1)
"""Typical magnitudes of x (ft), h (ft), V (ft/s), gamma, alpha (rad)."""
RATE_LIMIT_RAD_S = math.radians(3.0)
"""Bound of the control u = d(alpha)/dt, rad/s."""


@dataclass
class AbortLandingSolution:
    """Optimal abort landing at intensity k; ``h_min_ft`` is the epigraph bound at the nodes and
    ``h_min_between_nodes_ft`` what a 10x finer re-integration of the same controls reaches.

    Attributes
    ----------
    k : float
        Wind intensity.
    h_min_ft : float
        Optimal minimum altitude at the nodes, ft.
    status : str
        IPOPT's status.
    iterations : int
        IPOPT iterations over the homotopy.
    solve_time_s : float
        Solve time, s.
    intervals, substeps : int
        Mesh.
    h_min_between_nodes_ft : float
        As above, ft.
    node_error_ft : float
        Largest altitude mismatch of the fine re-integration at the nodes, ft.
    homotopy_steps : list of dict
        One record per solve.
    optimal : OptimalSolution
        The solution itself.
    """

    k: float
    h_min_ft: float
    status: str
    iterations: int
    solve_time_s: float
    intervals: int
    substeps: int
    h_min_between_nodes_ft: float
    node_error_ft: float
    homotopy_steps: list = field(default_factory=list)
    optimal: OptimalSolution | None = field(default=None, repr=False)

    @property
    def time_s(self) -> np.ndarray:
        """Node times, s."""
        return self.optimal.time_s

    @property
    def states(self) -> np.ndarray:
        """States at the nodes (5 x N; ft, ft/s, rad)."""
        return self.optimal.states

    @property
    def control_rad_s(self) -> np.ndarray:
        """The optimal d alpha / dt on each interval, rad/s."""
        return self.optimal.controls[0]

    def as_dict(self) -> dict:
        """JSON-ready summary.

        Returns
        -------
        dict
            The solution's summary (ft, deg).
        """
        return {"k": self.k, "h_min_ft": self.h_min_ft, "status": self.status,
                "iterations": self.iterations, "solve_time_s": self.solve_time_s,
                "intervals": self.intervals,
                "scheme": f"direct multiple shooting, RK4 x{self.substeps} per interval",
                "h_min_between_nodes_ft": self.h_min_between_nodes_ft,
                "node_error_ft": self.node_error_ft, "homotopy_steps": self.homotopy_steps}


def _cold_guess(intervals: int) -> tuple[np.ndarray, np.ndarray]:
    times = np.linspace(0.0, T_FINAL_S, intervals + 1)
    states = np.vstack([239.7 * times, 600.0 + 0.0 * times, 239.7 + 0.0 * times,
                        np.linspace(X0[3], GAMMA_FINAL, intervals + 1), X0[4] + 0.0 * times])
    return states, np.zeros((1, intervals))


def abort_landing_problem(intervals: int = 100, substeps: int = 2) -> MaxMinAltitudeProblem:
    """The benchmark's NLP, built once: start, final flight-path angle, alpha and rate bounds.

    Parameters
    ----------
    intervals : int
        Shooting intervals over the 40 s.
    substeps : int
        RK4 steps per interval.

    Returns
    -------
    MaxMinAltitudeProblem
        With the start set; the wind intensity is its one parameter (:func:`solve_fixed_k`).
    """
    problem = MaxMinAltitudeProblem(dynamics_function(), intervals, altitude_row=1,
                                    state_scale=STATE_SCALE, control_scale=(0.01,),
                                    substeps=substeps)
    problem.set_start(X0, T_FINAL_S)
    problem.bound_state(3, GAMMA_FINAL, GAMMA_FINAL, nodes=intervals)
    problem.bound_state(4, high=ALPHA_MAX)
    problem.bound_control(0, -RATE_LIMIT_RAD_S, RATE_LIMIT_RAD_S)
    return problem


def solve_fixed_k(k: float, intervals: int = 100, substeps: int = 2, guess=None,
                  print_level: int = 0, problem: MaxMinAltitudeProblem | None = None) -> OptimalSolution:
    """One IPOPT solve at intensity k from ``guess`` or a cold start.

    Parameters
    ----------
    k : float
        Wind intensity (1 is the benchmark's microburst).
    intervals, substeps : int
        Shooting intervals and RK4 steps per interval (ignored when ``problem`` is given).
    guess : (states[5 x intervals+1], controls[1 x intervals]), optional
        Warm start; a cold start (level flight at the initial speed) if None.
    print_level : int
        IPOPT's output level.
    problem : MaxMinAltitudeProblem, optional
        A problem from :func:`abort_landing_problem` to reuse (built if None).

    Returns
    -------
    OptimalSolution

    Raises
    ------
    windshear.optimal.problem.SolverFailure
        If IPOPT fails.
    """
    problem = problem if problem is not None else abort_landing_problem(intervals, substeps)
    problem.set_parameters([k])
    states, controls = guess if guess is not None else _cold_guess(problem.intervals)
    problem.set_initial_guess(states, controls, min_altitude=400.0 if guess is None else None)
    # MX, not expanded: expanding the 100-interval NLP to SX took 5-7 s of a 8-10 s solve, for
    # the same optimum to 3e-10 ft (docs/optimal.md)
    return problem.solve(print_level=print_level, expand=False)


def check_arguments(k: float, intervals: int) -> None:
    """Raise ValueError naming k or intervals when out of range.

    Parameters
    ----------
    k : float
        Wind intensity, [0, 2].
    intervals : int
        Shooting intervals, [10, 2000].
    """
    check_number("k", k, 0.0, 2.0)
    check_number("intervals", intervals, 10, 2000, integer=True)


def solve_abort_landing(k: float = 1.0, intervals: int = 100, substeps: int = 2,
                        homotopy_start: float = 0.5, print_level: int = 0) -> AbortLandingSolution:
    """Solve the max-min-altitude abort landing for wind intensity k.

    A cold start is tried first; if IPOPT fails, the problem is solved at ``homotopy_start`` and
    warm-started upward in k (:func:`windshear.optimal.homotopy.solve_with_homotopy`). Raises
    :class:`windshear.optimal.problem.SolverFailure` if that fails too.

    Parameters
    ----------
    k : float
        Wind intensity.
    intervals, substeps : int
        Shooting intervals and RK4 steps per interval.
    homotopy_start : float
        Intensity the continuation starts at.
    print_level : int
        IPOPT's output level.

    Returns
    -------
    AbortLandingSolution
        The optimum and its trajectory.
    """
    check_arguments(k, intervals)
    problem = abort_landing_problem(intervals, substeps)
    solution, path = solve_with_homotopy(
        lambda kk, guess: solve_fixed_k(kk, guess=guess, print_level=print_level, problem=problem),
        k, homotopy_start)
    check = solution.between_nodes(refine=10, altitude_row=1)
    return AbortLandingSolution(
        k=k, h_min_ft=solution.min_altitude, status=solution.status,
        iterations=sum(step["iterations"] for step in path),
        solve_time_s=sum(step["solve_time_s"] for step in path), intervals=intervals,
        substeps=substeps, h_min_between_nodes_ft=check["min_altitude"],
        node_error_ft=float(check["node_error"][1]), homotopy_steps=path, optimal=solution)
