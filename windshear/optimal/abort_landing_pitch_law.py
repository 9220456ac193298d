"""The simple guidance law the abort-landing optimum is compared with: constant pitch attitude.

The law commands ``alpha_c = min(theta_c - gamma, alpha_max)`` with ``theta_c`` = 15 deg (pitch
attitude = alpha + gamma for the point mass) and follows it as fast as the rate limit allows:
``d(alpha)/dt = sat(K (alpha_c - alpha), 3 deg/s)``. K = 10 1/s makes the tracking a pure rate
limit for errors above 0.3 deg, so the result does not depend on a tuned gain (a test checks
that doubling K changes h_min by less than a foot).
"""

from __future__ import annotations

import math

import casadi as ca
import numpy as np

from windshear.optimal.abort_landing import (
    ALPHA_MAX,
    RATE_LIMIT_RAD_S,
    T_FINAL_S,
    X0,
    check_arguments,
    dynamics,
)
from windshear.symbolic.integrators import rk4_step_timed

__all__ = ["simulate_pitch_attitude_law"]


def simulate_pitch_attitude_law(k: float = 1.0, pitch_deg: float = 15.0, gain_1_s: float = 10.0,
                                time_step_s: float = 0.01) -> dict:
    """Fly the constant-pitch law through the benchmark's windshear at intensity k.

    Returns ``{"k", "pitch_deg", "h_min_ft", "t_h_min_s", "time_s", "states"}`` (states 5 x N in
    the benchmark's units).

    Parameters
    ----------
    k : float
        Wind intensity.
    pitch_deg : float
        Commanded pitch, deg.
    gain_1_s : float
        d alpha / dt per rad of pitch error, 1/s.
    time_step_s : float
        RK4 step, s.

    Returns
    -------
    dict
        ``k``, ``pitch_deg``, ``h_min_ft``, ``t_h_min_s`` and the trajectory (``time_s``,
        ``states``).
    """
    check_arguments(k, 10)
    x, t = ca.SX.sym("x", 5), ca.SX.sym("t")
    alpha_c = ca.fmin(math.radians(pitch_deg) - x[3], ALPHA_MAX)
    u = ca.fmin(ca.fmax(gain_1_s * (alpha_c - x[4]), -RATE_LIMIT_RAD_S), RATE_LIMIT_RAD_S)
    f = ca.Function("f", [x, t], [dynamics(x, u, t, k)])
    h = time_step_s
    step = ca.Function("step", [x, t], [rk4_step_timed(f, x, t, h)])
    n = int(round(T_FINAL_S / h))
    times = np.arange(n + 1) * h
    states = np.array(step.mapaccum(n)(ca.DM(X0), ca.DM(times[:-1]).T))
    states = np.hstack([np.array(X0)[:, None], states])
    i = int(np.argmin(states[1]))
    return {"k": k, "pitch_deg": pitch_deg, "h_min_ft": float(states[1, i]),
            "t_h_min_s": float(times[i]), "time_s": times, "states": states}
