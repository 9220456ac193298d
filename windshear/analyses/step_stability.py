"""The fastest modes RK4 integrates, times the step, against RK4's stability region.

RK4 advances ``x' = lambda x`` by ``R(z) x`` with ``z = lambda dt`` and
``R(z) = 1 + z + z^2/2 + z^3/6 + z^4/24``; it is stable where ``|R(z)| <= 1`` (on the real axis
down to z = -2.785) and accurate where ``R(z)`` is close to ``exp(z)``. The continuous states of the
closed loop (:data:`windshear.guidance.closed_loop.CONTINUOUS_BLOCKS`) are the aircraft, the
pilot's Pade delays and neuromuscular lag, and the altitude hold's filter and integrator. Their
fastest linear modes: the aircraft's open-loop modes at the trimmed approach (a symbolic
Jacobian; the thrust lag is among them), the Pade poles and the lag's pole at the *shortest*
delay and lag of Table 1 (its shifts: every sampled pilot is slower), and the hold filter's pole
``-K_uc``. The actuators are rate-limited steps, not integrated, so they have no mode here.
"""

from __future__ import annotations

import casadi as ca
import numpy as np

from windshear.guidance.pilot import TABLE_1
from windshear.guidance.settings import GuidanceSettings
from windshear.symbolic.aircraft import Aircraft
from windshear.symbolic.trim import trim_glide_path

__all__ = ["rk4_amplification", "fast_modes", "fastest_modes_table", "RK4_REAL_AXIS_LIMIT"]


def rk4_amplification(z):
    """RK4's amplification factor R(z) for ``x' = lambda x``, z = lambda dt (complex allowed).

    Parameters
    ----------
    z : complex or numpy.ndarray
        lambda times the step.

    Returns
    -------
    complex or numpy.ndarray
        R(z).
    """
    z = np.asarray(z, dtype=complex)
    return 1.0 + z + z**2 / 2.0 + z**3 / 6.0 + z**4 / 24.0


def _pade_poles(order: int, tau_s: float) -> np.ndarray:
    from windshear.guidance.pade import pade_coefficients

    c = pade_coefficients(order)
    # the denominator P_n(tau s) = sum_k c_k (tau s)^k
    return np.roots([c[k] * tau_s**k for k in range(order, -1, -1)])


def fast_modes(settings: GuidanceSettings | None = None, aircraft: Aircraft | None = None) -> list:
    """Every mode of :mod:`this module's <windshear.analyses.step_stability>` list with its z,
    ``|R(z)|`` and RK4's relative error per step ``|R(z) - exp(z)| / |exp(z)|``.

    Parameters
    ----------
    settings : GuidanceSettings, optional
        The step, the Pade order and the hold filter's gain.
    aircraft : Aircraft, optional
        Default: the 747-100.

    Returns
    -------
    list of dict
        One row per mode.
    """
    settings = settings if settings is not None else GuidanceSettings()
    aircraft = aircraft if aircraft is not None else Aircraft()
    trim = trim_glide_path(aircraft, settings.approach_airspeed_m_s,
                           -settings.glide_slope_rad, altitude_m=settings.start_altitude_m)
    x = ca.SX.sym("x", 13)
    dynamics = aircraft.wind_dynamics_function()
    jacobian = ca.Function("A", [x], [ca.jacobian(dynamics(x, trim.controls, ca.DM.zeros(3),
                                                           ca.DM.zeros(3, 3)), x)])
    modes = [("aircraft at the trimmed approach", value)
             for value in np.linalg.eigvals(np.array(jacobian(trim.state)))]
    tau, tau_n = TABLE_1["reaction_delay_s"][0], TABLE_1["neuromuscular_lag_s"][0]
    modes += [(f"Pade delay, tau = {tau:g} s", value)
              for value in _pade_poles(settings.pade_order, tau)]
    modes += [(f"neuromuscular lag, tau_N = {tau_n:g} s", -1.0 / tau_n),
              ("altitude-hold filter, K_uc", -settings.hold_filter_gain_1_s)]
    rows = []
    for name, value in modes:
        z = complex(value) * settings.time_step_s
        amplification = complex(rk4_amplification(z))
        rows.append({"mode": name, "eigenvalue_1_s": complex(value), "z": z,
                     "abs_R": abs(amplification),
                     "relative_error": abs(amplification - np.exp(z)) / abs(np.exp(z))})
    return rows


def fastest_modes_table(settings: GuidanceSettings | None = None) -> str:
    """A Markdown table of :func:`fast_modes`, fastest first, each mode once (conjugates merged,
    modes slower than 0.5 1/s left out: RK4 is exact for them to 1e-10 per step).

    Parameters
    ----------
    settings : GuidanceSettings, optional
        As in :func:`fast_modes`.

    Returns
    -------
    str
        A Markdown table.
    """
    rows = [r for r in fast_modes(settings) if r["eigenvalue_1_s"].imag >= 0.0
            and abs(r["eigenvalue_1_s"]) >= 0.5]
    rows.sort(key=lambda r: -abs(r["z"]))
    lines = ["| mode | eigenvalue (1/s) | z = lambda dt | abs R(z) | RK4 relative error per step |",
             "|---|---|---|---|---|"]
    for r in rows:
        value, z = r["eigenvalue_1_s"], r["z"]
        shown = (f"{value.real:.3f}" if abs(value.imag) < 1e-12
                 else f"{value.real:.3f} +- {value.imag:.3f}j")
        z_text = f"{z.real:.4f}" if abs(z.imag) < 1e-12 else f"{z.real:.4f} +- {z.imag:.4f}j"
        lines.append(f"| {r['mode']} | {shown} | {z_text} | {r['abs_R']:.6f} | "
                     f"{r['relative_error']:.1e} |")
    return "\n".join(lines)


RK4_REAL_AXIS_LIMIT = -2.785293563405282
"""Where RK4's stability region meets the negative real axis (R(z) = +1 there)."""
