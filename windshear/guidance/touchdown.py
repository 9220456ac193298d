"""When reaching the ground is a landing: on the runway, upright, at a stabilised descent rate.

A run whose aircraft reaches the ground (h <= 0) with the escape not started has *landed* only
if, at that moment, every one of these holds (limits in
:class:`windshear.guidance.settings.GuidanceSettings`):

- on the runway: ``0 <= x <= runway_length_m`` past the threshold (x = 0, the paper's
  coordinates) and, when the approach holds the centreline (``localizer_frequency_rad_s`` > 0,
  :func:`windshear.guidance.lateral.localizer_bank_command`), ``|y| <= runway_half_width_m``.
  The paper's approach keeps the wings level and nothing corrects the outflow's sideways drift
  (up to 35 m at touchdown in the paper's study, where a pilot would have flown the localizer),
  so by default the lateral position is not a crash criterion;
- moving forward along it: ground velocity along +x positive;
- upright: ``|phi| <= touchdown_bank_max_rad``.

Anything else is a crash, alarm or not (:mod:`windshear.guidance.outcome`). After an escape has
started every ground contact is a crash, as before.

A landing descending faster than ``touchdown_sink_rate_max_m_s`` (1000 ft/min, the
stabilised-approach limit of the Flight Safety Foundation's ALAR Briefing Note 7.1) is a *hard
landing*: on the runway and upright, but outside the limits, so not "landed", and not a crash
either. The model has no flare, and whether a flare would have saved it is beyond it; it is
counted and reported on its own (:func:`hard_landing_mask`).

Without the localizer loop, a landing farther than ``runway_half_width_m`` (22.5 m, a 45 m
runway) from the centreline is a touchdown *off the runway*: the wheels are on the grass beside
the pavement. The drift is the model's (nothing flies the centreline), so it is not called a
crash, but neither is it a landing: it is an outcome of its own, counted and reported beside the
landings and the crashes (:func:`off_runway_mask`), so that no denominator hides it.
"""

from __future__ import annotations

import casadi as ca
import numpy as np

from windshear.symbolic.kinematics import body_to_ned

__all__ = [
    "ground_velocity_ned_m_s",
    "climb_rate_expression",
    "touchdown_checks",
    "within_touchdown_limits",
    "ground_contact",
    "off_runway_mask",
    "hard_landing_mask",
]


def ground_velocity_ned_m_s(aircraft_states):
    """Ground velocity, NED (m/s): the body velocity rotated by the Euler angles
    (:func:`windshear.symbolic.kinematics.body_to_ned`).

    Parameters
    ----------
    aircraft_states : casadi.SX (13,)
        Aircraft states (:mod:`windshear.symbolic.states`).

    Returns
    -------
    casadi.SX (3,)
        Ground velocity, NED, m/s.
    """
    x = aircraft_states
    return ca.mtimes(body_to_ned(x[6], x[7], x[8]), x[0:3])


def climb_rate_expression(aircraft_states):
    """dh/dt (m/s, up positive) of the aircraft states (13,), as a CasADi expression.

    Parameters
    ----------
    aircraft_states : casadi.SX (13,)
        Aircraft states.

    Returns
    -------
    casadi.SX
        dh/dt, m/s.
    """
    return -ground_velocity_ned_m_s(aircraft_states)[2]


def touchdown_checks(aircraft_states, settings) -> dict:
    """Each touchdown limit as a CasADi expression, 1 where it holds, by name.

    Parameters
    ----------
    aircraft_states : casadi.SX (13,)
        Aircraft states at ground contact.
    settings : windshear.guidance.settings.GuidanceSettings
        The runway and the touchdown limits.

    Returns
    -------
    dict
        Limit name to its 0/1 CasADi expression.
    """
    x = aircraft_states
    # without the localizer loop nothing flies the aircraft back to the centreline, so where it
    # lands across the runway is the model's, not a pilot's: the width is checked only with it
    width = ({"within the runway's width": ca.fabs(x[10]) <= settings.runway_half_width_m}
             if settings.localizer_frequency_rad_s > 0.0 else {})
    return {
        "past the threshold": x[9] >= 0.0,
        "before the runway's end": x[9] <= settings.runway_length_m,
        **width,
        "moving forward": ground_velocity_ned_m_s(x)[0] > 0.0,
        "upright": ca.fabs(x[6]) <= settings.touchdown_bank_max_rad,
    }


def within_touchdown_limits(aircraft_states, settings):
    """1 where reaching the ground with these states is a landing (hard or not), else 0: a crash
    (CasADi expression).

    Parameters
    ----------
    aircraft_states : casadi.SX (13,)
        Aircraft states at ground contact.
    settings : windshear.guidance.settings.GuidanceSettings
        The runway and the touchdown limits.

    Returns
    -------
    casadi.SX
        1 for a landing, 0 for a crash.
    """
    checks = list(touchdown_checks(aircraft_states, settings).values())
    result = checks[0]
    for check in checks[1:]:
        result = ca.logic_and(result, check)
    return result


def ground_contact(aircraft_states, settings) -> dict:
    """Where and how the aircraft reached the ground, and which touchdown limits it broke.

    Parameters
    ----------
    aircraft_states : array_like (13,)
        Aircraft states at ground contact (SI).
    settings : windshear.guidance.settings.GuidanceSettings
        The runway and the touchdown limits.

    Returns
    -------
    dict
        ``x_m``, ``y_m``, ``sink_rate_m_s``, ``bank_deg``, ``limits_broken`` (names of
        :func:`touchdown_checks` that fail: a crash) and ``hard`` (descending faster than the
        limit).
    """
    x_sym = ca.SX.sym("x", 13)
    checks = touchdown_checks(x_sym, settings)
    values = ca.Function("touchdown", [x_sym], [ca.vertcat(*checks.values()),
                                                -climb_rate_expression(x_sym)])
    held, sink = values(np.asarray(aircraft_states, dtype=float))
    held = np.asarray(held).ravel()
    state = np.asarray(aircraft_states, dtype=float)
    return {"x_m": float(state[9]), "y_m": float(state[10]), "sink_rate_m_s": float(sink),
            "bank_deg": float(np.degrees(state[6])),
            "limits_broken": [name for name, ok in zip(checks, held) if ok < 0.5],
            "hard": bool(float(sink) > settings.touchdown_sink_rate_max_m_s)}


def off_runway_mask(landed, y_m, runway_half_width_m: float) -> np.ndarray:
    """Landings whose touchdown lies beside the runway: ``|y| > runway_half_width_m``.

    Parameters
    ----------
    landed : array_like of bool (n,)
        Runs frozen by a landing (past the threshold, before the end, upright).
    y_m : array_like (n,)
        Their distance from the centreline at contact, m (NED y).
    runway_half_width_m : float
        Half the runway's width, m.

    Returns
    -------
    numpy.ndarray of bool
        True for a touchdown off the runway.
    """
    with np.errstate(invalid="ignore"):
        return np.asarray(landed, dtype=bool) & (np.abs(np.asarray(y_m)) > runway_half_width_m)


def hard_landing_mask(landed, sink_rate_m_s, sink_rate_max_m_s: float) -> np.ndarray:
    """Landings (on the runway, upright) whose descent rate at contact exceeds the limit.

    Parameters
    ----------
    landed : array_like of bool (n,)
        Runs frozen by a landing.
    sink_rate_m_s : array_like (n,)
        Their descent rates at contact, m/s (down positive).
    sink_rate_max_m_s : float
        The limit, m/s.

    Returns
    -------
    numpy.ndarray of bool
        True for a hard landing.
    """
    with np.errstate(invalid="ignore"):
        return np.asarray(landed, dtype=bool) & (np.asarray(sink_rate_m_s) > sink_rate_max_m_s)
