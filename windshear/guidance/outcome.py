"""How a run ended: its numerical status, its outcome and its summary columns (one home).

Status (is the run's number evidence at all?):

- ``"ok"``: the numerics stayed finite;
- ``"nan"``: the run produced non-finite numbers (reported, excluded, never counted as anything);
- ``"no_trim"``: the approach could not be trimmed at the start point (set by the batch runner).

Outcome of an ``"ok"`` run:

- ``"crashed_without_alarm"``: the F-factor alarm never fired and the aircraft reached the ground
  anywhere but on the runway within the touchdown limits (:mod:`windshear.guidance.touchdown`):
  a crash, counted, never a landing;
- ``"no_alarm"``: the F-factor alarm never fired and the aircraft landed on the runway within
  the limits (not an escape);
- ``"off_runway"``: the alarm never fired and the aircraft touched down beyond the runway's
  half-width from the centreline (without the localizer loop; with it, that is a crash):
  neither landed nor lost, counted on its own;
- ``"hard_landing"``: the alarm never fired and the aircraft reached the runway upright but
  descending faster than the touchdown limit (the model has no flare): neither landed nor lost,
  counted on its own;
- ``"crashed"``: ground contact after the alarm;
- ``"loss_of_control"``: the state left the envelope where the model means something
  (:mod:`windshear.symbolic.envelope`: tumbling, inverted, alpha past 90 deg); the aircraft is
  lost, and the run is frozen there;
- ``"undecided"``: at the end of the (extended) horizon an escape is still below the approach's
  start height and descending, or an approach whose alarm never fired is still in the air; see
  :data:`windshear.guidance.settings.GuidanceSettings.max_extensions` (``escaped`` tells which);
- ``"survived"``: every other escape.

The probability of losing the aircraft counts ``crashed`` and ``loss_of_control`` over all
escapes (``escaped``); neither is ever dropped from a denominator. The aircraft lost without
the alarm (``crashed_without_alarm``, or ``loss_of_control`` with ``escaped`` false) are counted
over every flown run (:func:`lost_without_alarm`, :mod:`windshear.montecarlo.report`).
"""

from __future__ import annotations

import math

import numpy as np

from windshear.guidance.layout import Layout
from windshear.guidance.touchdown import hard_landing_mask, off_runway_mask

__all__ = [
    "SUMMARY_COLUMNS",
    "BOOLEAN_COLUMNS",
    "TEXT_COLUMNS",
    "INTEGER_COLUMNS",
    "OUTCOMES",
    "climb_rate_m_s",
    "undecided_mask",
    "summaries_from_states",
    "without_outcome",
    "lost",
    "lost_without_alarm",
    "escapes",
    "escape_h_min",
    "failed_columns",
    "fly_until_decided",
]

SUMMARY_COLUMNS = ("h_min_m", "t_escape_s", "escaped", "stall_triggered", "crashed",
                   "loss_of_control", "landed", "outcome", "v_min_m_s", "alpha_max_deg", "t_h_min_s",
                   "t_end_s", "status", "delay_clipped", "extensions")
"""Per-run summary columns (the outcome part of a study's ``samples.csv``)."""

BOOLEAN_COLUMNS = ("escaped", "stall_triggered", "crashed", "loss_of_control", "landed",
                   "delay_clipped")
TEXT_COLUMNS = ("outcome", "status")
INTEGER_COLUMNS = ("extensions",)

OUTCOMES = ("survived", "crashed", "loss_of_control", "undecided", "no_alarm",
            "crashed_without_alarm", "hard_landing", "off_runway")


def climb_rate_m_s(aircraft_states) -> np.ndarray:
    """dh/dt (m/s, up positive) of aircraft states (13 x n or 13,), from the body velocity and
    the Euler angles (third row of the body-to-NED rotation, sign flipped).

    Parameters
    ----------
    aircraft_states : numpy.ndarray (13,) or (13, n)
        Aircraft states (:mod:`windshear.symbolic.states`).

    Returns
    -------
    numpy.ndarray (n,) or float
        dh/dt, m/s, up positive.
    """
    x = np.asarray(aircraft_states, dtype=float)
    u, v, w, phi, theta = x[0], x[1], x[2], x[6], x[7]
    return u * np.sin(theta) - v * np.sin(phi) * np.cos(theta) - w * np.cos(phi) * np.cos(theta)


def undecided_mask(layout: Layout, z_end, start_altitude_m: float) -> np.ndarray:
    """Runs with no outcome yet: escapes, neither crashed nor lost, still below the start height
    and descending; and approaches whose alarm never fired that are still in the air (they have
    neither landed nor crashed: a crash without alarm may be yet to come).

    Parameters
    ----------
    layout : Layout
        The closed-loop state layout.
    z_end : numpy.ndarray (nz, n)
        Final closed-loop states.
    start_altitude_m : float
        Start height of the approach, m.

    Returns
    -------
    numpy.ndarray of bool
        True where a run has no outcome yet.
    """
    z = layout.split(np.asarray(z_end, dtype=float).reshape(layout.size, -1))
    x = z["aircraft"]
    with np.errstate(invalid="ignore"):
        going_on = ((z["crashed"] < 0.5) & (z["left_envelope"] < 0.5)
                    & np.all(np.isfinite(z_end.reshape(layout.size, -1)), axis=0))
        escaping = (z["escaped"] > 0.5) & (x[11] < start_altitude_m) & (climb_rate_m_s(x) < 0.0)
        approaching = (z["escaped"] < 0.5) & (z["landed"] < 0.5)
        return going_on & (escaping | approaching)


def summaries_from_states(layout: Layout, z_end, start_altitude_m: float, clipped,
                          extensions, sink_rate_max_m_s: float = math.inf,
                          runway_half_width_m: float = math.inf) -> dict:
    """Summary columns (numpy arrays over runs) from final closed-loop states (nz x n).

    Parameters
    ----------
    layout : Layout
        The closed-loop state layout.
    z_end : numpy.ndarray (nz, n)
        Final closed-loop states.
    start_altitude_m : float
        Start height of the approach, m.
    clipped : array_like of bool (n,)
        Whether each run's reaction delay was clipped to the register span.
    extensions : array_like of int (n,)
        Horizons each run was flown on (:func:`fly_until_decided`).
    sink_rate_max_m_s : float
        Descent rate above which a landing is a hard landing, m/s
        (:func:`windshear.guidance.touchdown.hard_landing_mask`; the settings'
        ``touchdown_sink_rate_max_m_s``).
    runway_half_width_m : float
        Distance from the centreline beyond which a landing is a touchdown off the runway, m
        (:func:`windshear.guidance.touchdown.off_runway_mask`; the settings'
        ``runway_half_width_m``).

    Returns
    -------
    dict
        Column name to numpy array over runs (:data:`SUMMARY_COLUMNS`).
    """
    z_end = np.asarray(z_end, dtype=float).reshape(layout.size, -1)
    z = layout.split(z_end)
    finite = np.all(np.isfinite(z_end), axis=0)
    escaped = z["escaped"] > 0.5
    crashed = (z["crashed"] > 0.5) & finite
    lost = (z["left_envelope"] > 0.5) & finite & ~crashed
    undecided = undecided_mask(layout, z_end, start_altitude_m)
    landed = (z["landed"] > 0.5) & finite
    off = off_runway_mask(landed, z["aircraft"][10], runway_half_width_m)
    hard = hard_landing_mask(landed, -climb_rate_m_s(z["aircraft"]), sink_rate_max_m_s) & ~off
    outcome = np.select(
        [~finite, lost, ~escaped & crashed, undecided, off, hard, ~escaped, crashed],
        ["", "loss_of_control", "crashed_without_alarm", "undecided", "off_runway",
         "hard_landing", "no_alarm", "crashed"], "survived").astype(object)

    def over_escape(values):
        return np.where(escaped, values, np.nan)

    return {
        "h_min_m": over_escape(z["h_min_m"]),
        "t_escape_s": over_escape(z["t_escape_s"]),
        "escaped": escaped,
        "stall_triggered": z["stall_triggered"] > 0.5,
        "crashed": crashed,
        "loss_of_control": lost,
        "landed": landed & ~hard & ~off,
        "outcome": outcome,
        "v_min_m_s": over_escape(z["v_min_m_s"]),
        "alpha_max_deg": over_escape(np.degrees(z["alpha_max_rad"])),
        "t_h_min_s": over_escape(z["t_h_min_s"]),
        "t_end_s": z["time_s"],
        "status": np.where(finite, "ok", "nan").astype(object),
        "delay_clipped": np.asarray(clipped, dtype=bool).reshape(-1),
        "extensions": np.asarray(extensions, dtype=int).reshape(-1),
    }


def without_outcome(columns: dict, rows=slice(None)) -> np.ndarray:
    """Runs that have no outcome: their numerics failed (status "nan") or their start could not
    be trimmed ("no_trim"). Every statistic leaves them out of its denominator and reports how
    many there were; none counts them as safe or as lost.

    Parameters
    ----------
    columns : dict
        Summary columns (:data:`SUMMARY_COLUMNS`).
    rows : slice or index array
        The runs to look at.

    Returns
    -------
    numpy.ndarray of bool
        True where a run has no outcome.
    """
    return np.asarray(columns["status"])[rows] != "ok"


def lost(columns: dict, rows=slice(None)) -> np.ndarray:
    """Ground contact or loss of control: the aircraft is lost (rows of summary columns).

    Parameters
    ----------
    columns : dict
        Summary columns (:data:`SUMMARY_COLUMNS`).
    rows : slice or index array
        The runs to look at.

    Returns
    -------
    numpy.ndarray of bool
        True where the aircraft is lost.
    """
    return np.asarray(columns["crashed"])[rows] | np.asarray(columns["loss_of_control"])[rows]


def lost_without_alarm(columns: dict, rows=slice(None)) -> np.ndarray:
    """Aircraft lost (ground contact off the runway or loss of control) before any alarm, among
    finite runs (rows of summary columns).

    Parameters
    ----------
    columns : dict
        Summary columns (:data:`SUMMARY_COLUMNS`).
    rows : slice or index array
        The runs to look at.

    Returns
    -------
    numpy.ndarray of bool
        True where the aircraft was lost before any alarm.
    """
    return (lost(columns, rows) & ~np.asarray(columns["escaped"])[rows]
            & ~without_outcome(columns, rows))


def escapes(columns: dict, rows=slice(None)) -> np.ndarray:
    """Indices, among ``rows``, of the runs that escaped with finite numerics: the runs every
    escape statistic is over.

    Parameters
    ----------
    columns : dict
        Summary columns.
    rows : slice or index array
        The runs to look at.

    Returns
    -------
    numpy.ndarray of int
        Row indices of the escapes.
    """
    index = np.arange(len(columns["escaped"]))[rows]
    keep = np.asarray(columns["escaped"])[index] & ~without_outcome(columns, index)
    return index[keep]


def escape_h_min(columns: dict, rows=slice(None)) -> np.ndarray:
    """h_min of the escapes among ``rows``, with -inf for a lost aircraft out of control (it
    reaches any altitude below it), so that the CDF at 0 equals P(crash).

    Parameters
    ----------
    columns : dict
        Summary columns.
    rows : slice or index array
        The runs to look at.

    Returns
    -------
    numpy.ndarray
        h_min of each escape, m (-inf for a loss of control).
    """
    index = escapes(columns, rows)
    return np.where(np.asarray(columns["loss_of_control"])[index], -np.inf,
                    np.asarray(columns["h_min_m"])[index])


def failed_columns(n: int, status: str) -> dict:
    """Summary columns of n runs that never flew (e.g. status "no_trim").

    Parameters
    ----------
    n : int
        Number of runs.
    status : str
        Their status.

    Returns
    -------
    dict
        Summary columns: NaN numbers, false flags, no outcome, no extension, the given
        status.
    """
    columns = {name: np.full(n, np.nan) for name in SUMMARY_COLUMNS}
    for name in BOOLEAN_COLUMNS:
        columns[name] = np.zeros(n, dtype=bool)
    columns["outcome"] = np.full(n, "", dtype=object)
    columns["status"] = np.full(n, status, dtype=object)
    columns["extensions"] = np.zeros(n, dtype=int)
    return columns


def fly_until_decided(run, z_end, parameters, extension_noise, layout: Layout,
                      start_altitude_m: float, max_extensions: int):
    """Fly undecided runs on, one horizon at a time, until decided or ``max_extensions``.

    ``run(z0, noise, p)`` is the (mapped) summary-only run of n columns; ``extension_noise(k,
    columns)`` gives the standard noise of extension k for those run columns (2 x M*len). Returns
    (z_end, extensions per run). Runs that are decided are never integrated again, so their
    numbers are those of the plain horizon.

    Parameters
    ----------
    run : casadi.Function
        ``run(z0, noise, p) -> z_end`` over columns of runs.
    z_end : numpy.ndarray (nz, n)
        Final states of the plain horizon.
    parameters : numpy.ndarray (np, n)
        The runs' parameter vectors.
    extension_noise : callable
        ``extension_noise(k, columns) -> (2, M * len(columns))`` standard noise of extension k.
    layout : Layout
        The closed-loop state layout.
    start_altitude_m : float
        Start height of the approach, m.
    max_extensions : int
        Largest number of further horizons.

    Returns
    -------
    tuple
        (z_end (nz, n), extensions per run (n,)).
    """
    z_end = np.array(z_end, dtype=float).reshape(layout.size, -1)
    extensions = np.zeros(z_end.shape[1], dtype=int)
    for k in range(max_extensions):
        columns = np.flatnonzero(undecided_mask(layout, z_end, start_altitude_m))
        if columns.size == 0:
            break
        z_end[:, columns] = run(z_end[:, columns], extension_noise(k, columns),
                                parameters[:, columns])
        extensions[columns] += 1
    return z_end, extensions
