"""The abort-landing benchmark (Boeing 727, point mass; Miele, Wang & Melvin 1987; Bulirsch,
Montrone & Pesch 1991), in the sources' US customary units.

States x (ft), h (ft), V (ft/s, airspeed), gamma (rad, air-relative), alpha (rad); control
u = d(alpha)/dt. Wind rates by the exact chain rule along the path. Maximise the minimum
altitude over [0, 40] s by an epigraph variable h_low with h(t_i) >= h_low at every node;
direct multiple shooting, RK4 with two substeps per interval, CasADi Opti + IPOPT.
Data: ../shared/reference/abort-landing-benchmark.md.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass

import casadi as ca
import numpy as np

from windshear.symbolic.integrators import rk4_step

G_FT_S2 = 32.172
MASS_SLUG = 4662.0
RHO_SLUG_FT3 = 0.2203e-2
AREA_FT2 = 1560.0
A0, A1, A2 = 44564.0, -23.98, 0.01442
B0, B1, B2 = 0.1552333, 0.12369148, 2.4202651
C0, C1, C2 = 0.7125, 6.0876766, -9.0277175
ALPHA_STAR = math.radians(12.0)
ALPHA_MAX = math.radians(17.2)
DELTA = math.radians(2.0)
BETA0, BETA0_DOT = 0.3825, 0.2
H_STAR = 1000.0
WA, WB = 6e-8, -4e-11
WC = -math.log(25.0 / 30.6) * 1e-12
WD, WE = -8.028808625e-8, 6.280834899e-11
X0 = (0.0, 600.0, 239.7, math.radians(-2.249), math.radians(7.353))
GAMMA_FINAL = math.radians(7.431)
T_FINAL_S = 40.0


def wind_a(x):
    """Horizontal wind shape A(x), ft/s."""
    return ca.if_else(x <= 500.0, -50.0 + WA * x**3 + WB * x**4,
           ca.if_else(x <= 4100.0, (x - 2300.0) / 40.0,
           ca.if_else(x <= 4600.0, 50.0 - WA * (4600.0 - x) ** 3 - WB * (4600.0 - x) ** 4,
                      50.0)))


def wind_b(x):
    """Vertical wind shape B(x), ft/s."""
    return ca.if_else(x <= 500.0, WD * x**3 + WE * x**4,
           ca.if_else(x <= 4100.0, -51.0 * ca.exp(-WC * (x - 2300.0) ** 4),
           ca.if_else(x <= 4600.0, WD * (4600.0 - x) ** 3 + WE * (4600.0 - x) ** 4, 0.0)))


def dynamics(state, u, t, k):
    """State derivative of the benchmark."""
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


@dataclass
class AbortLandingSolution:
    k: float
    h_min_ft: float
    status: str
    success: bool
    iterations: int
    solve_time_s: float
    intervals: int
    time_s: np.ndarray
    states: np.ndarray
    control_rad_s: np.ndarray

    def as_dict(self) -> dict:
        return {"k": self.k, "h_min_ft": self.h_min_ft, "status": self.status,
                "success": self.success, "iterations": self.iterations,
                "solve_time_s": self.solve_time_s, "intervals": self.intervals,
                "scheme": "multiple shooting, RK4 x2 per interval"}


def solve_abort_landing(k: float = 1.0, intervals: int = 100, substeps: int = 2,
                        initial_guess=None, print_level: int = 0) -> AbortLandingSolution:
    """Solve the max-min-altitude abort landing for wind intensity k (IPOPT via Opti)."""
    if not 0.0 <= k <= 2.0:
        raise ValueError(f"k = {k} is out of range; allowed [0, 2]")
    if not 10 <= intervals <= 2000:
        raise ValueError(f"intervals = {intervals} is out of range; allowed [10, 2000]")
    s = ca.SX.sym("s", 5)
    u = ca.SX.sym("u")
    t = ca.SX.sym("t")
    f = ca.Function("f", [s, u, t], [dynamics(s, u, t, k)])
    dt = T_FINAL_S / intervals
    h_sub = dt / substeps
    state = s
    for j in range(substeps):
        state = rk4_step(lambda z, tt=t + j * h_sub: f(z, u, tt), state, h_sub)
    step = ca.Function("step", [s, u, t], [state])

    opti = ca.Opti()
    scale = np.array([1e4, 1e3, 1e2, 0.1, 0.1])
    xs = opti.variable(5, intervals + 1)
    states = ca.diag(ca.DM(scale)) @ xs
    us = opti.variable(1, intervals)
    h_low = opti.variable()
    opti.minimize(-h_low / 100.0)
    opti.subject_to(states[:, 0] == ca.DM(X0))
    for i in range(intervals):
        opti.subject_to(states[:, i + 1] == step(states[:, i], us[i], i * dt))
    opti.subject_to(states[3, intervals] == GAMMA_FINAL)
    opti.subject_to(states[4, :] <= ALPHA_MAX)
    opti.subject_to(opti.bounded(-math.radians(3.0), us, math.radians(3.0)))
    opti.subject_to(states[1, :] >= h_low)
    times = np.linspace(0.0, T_FINAL_S, intervals + 1)
    guess = initial_guess if initial_guess is not None else np.vstack([
        239.7 * times, 600.0 + 0.0 * times, 239.7 + 0.0 * times,
        np.linspace(X0[3], GAMMA_FINAL, intervals + 1), X0[4] + 0.0 * times])
    opti.set_initial(xs, guess / scale[:, None])
    opti.set_initial(h_low, 400.0)
    opti.solver("ipopt", {"expand": True, "print_time": False},
                {"print_level": print_level, "max_iter": 3000, "tol": 1e-8})
    start = time.perf_counter()
    try:
        solution = opti.solve()
        stats = solution.stats()
        success = True
        getter = solution.value
    except RuntimeError:
        stats = opti.stats()
        success = False
        getter = opti.debug.value
    elapsed = time.perf_counter() - start
    status = stats.get("return_status", "unknown")
    x_value = np.array(getter(states))
    return AbortLandingSolution(
        k=k, h_min_ft=float(getter(h_low)) if success else math.nan, status=status,
        success=success and status == "Solve_Succeeded", iterations=int(stats.get("iter_count", -1)),
        solve_time_s=elapsed, intervals=intervals, time_s=times, states=x_value,
        control_rad_s=np.array(getter(us)).ravel())
