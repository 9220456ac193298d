"""The optimal escape next to the three strategies for one encounter, and the altitude regret.

This is the one place where :mod:`windshear.optimal` uses the simulator: to find the escape
start, to take an initial guess from pitch guidance, and to fly the strategies for comparison.

The optimum flies the strategies' lateral loops and optimises the elevator alone, so the two
differ only in the longitudinal control. It starts from the escape start of the run without the
pilot (the alarm fires on the
aircraft's state, which the pilot changes only slightly before the escape). The strategies'
``h_min_m`` is the simulator's minimum altitude from the escape start to the end of the run,
the same window as the optimum's. Regret = optimal h_min minus the strategy's h_min, metres.
"""

from __future__ import annotations

import numpy as np

from windshear.base.encounter import (
    DEFAULT_COMMANDED_ALTITUDE_M,
    DEFAULT_MICROBURST,
    check_commanded_altitude,
)
from windshear.guidance.lateral import aileron_command, rudder_command
from windshear.guidance.run_setup import validate_microburst
from windshear.guidance.settings import GuidanceSettings
from windshear.guidance.simulate import simulate
from windshear.guidance.strategies import PAPER_STRATEGIES, parse_strategy
from windshear.optimal.escape import EscapeProblem, EscapeStart
from windshear.symbolic.airframe import Airframe, load_airframe
from windshear.symbolic.states import STATE_NAMES

__all__ = [
    "STRATEGY_NAMES",
    "NoEscape",
    "escape_start_and_guess",
    "strategies_lateral_law",
    "benchmark_escape_problem",
    "strategy_runs",
    "escape_benchmark",
]

STRATEGY_NAMES = tuple(strategy.label for strategy in PAPER_STRATEGIES)


class NoEscape(ValueError):
    """The F-factor alarm never fired in this encounter: there is no escape to optimise."""


def escape_start_and_guess(microburst, intervals: int, settings: GuidanceSettings,
                           airframe: Airframe):
    """Escape start, horizon (s) and node guess from pitch guidance without the pilot.

    Parameters
    ----------
    microburst : sequence of 5 float
        [f_r, f_h, D_m, x_c_m, y_c_m].
    intervals : int
        Shooting intervals.
    settings : GuidanceSettings
        Settings of the pitch-guidance run.
    airframe : Airframe
        The airframe.

    Raises
    ------
    NoEscape
        If the alarm never fires.

    Returns
    -------
    tuple
        (EscapeStart, horizon_s, (node states, elevator rates) guess, the pitch-guidance
        run).
    """
    run = simulate("pitch", microburst=microburst, pilot=None, settings=settings,
                   airframe=airframe, history=True)
    h = run.history
    escaped = np.flatnonzero(np.asarray(h["escaped"]) > 0.5)
    if escaped.size == 0:
        raise NoEscape(f"the F-factor alarm never fires in microburst {tuple(microburst)}")
    i0 = int(escaped[0])
    t = np.asarray(h["time_s"])
    names = list(STATE_NAMES) + ["elevator_rad"]
    table = np.vstack([np.asarray(h[n], dtype=float) for n in names])
    actuators = tuple(float(h[n][i0]) for n in ("elevator_rad", "aileron_rad", "rudder_rad"))
    start = EscapeStart(float(t[i0]), tuple(table[:-1, i0]), actuators)
    horizon = float(t[-1] - t[i0])
    nodes = start.time_s + np.linspace(0.0, horizon, intervals + 1)
    states = np.vstack([np.interp(nodes, t, row) for row in table])
    states[:, 0] = start.state()
    rates = np.diff(states[-1:], axis=1) / (horizon / intervals)
    return start, horizon, (states, rates), run


def strategies_lateral_law(settings: GuidanceSettings):
    """The strategies' own lateral loops (wings level, yaw damper), for the optimum to fly too.

    Parameters
    ----------
    settings : GuidanceSettings
        The lateral gains.

    Returns
    -------
    callable
        ``law(x, beta, held) -> (aileron, rudder)``, rad.
    """
    return lambda x, beta, held: (aileron_command(x[6], x[3], settings),
                                  rudder_command(x[5], beta, settings))


def benchmark_escape_problem(intervals: int, settings: GuidanceSettings,
                             airframe: Airframe) -> EscapeProblem:
    """The escape NLP the benchmark solves: the strategies' lateral loops and stall threshold.

    Parameters
    ----------
    intervals : int
        Shooting intervals from the escape start to the end of the run.
    settings : GuidanceSettings
        Guidance settings (lateral gains, stall-prevention alpha, the microburst model; no
        turbulence: the optimum is deterministic).
    airframe : Airframe
        The airframe the strategies fly.

    Returns
    -------
    EscapeProblem
        Built once; reuse it for every encounter of a study.
    """
    if settings.turbulence:
        raise ValueError("the optimal escape is deterministic: compare it with the strategies "
                         "without turbulence (turbulence_w20_m_s = 0)")
    return EscapeProblem(intervals, alpha_max_rad=settings.stall_alpha_rad, airframe=airframe,
                         lateral_law=strategies_lateral_law(settings),
                         microburst_model=settings.microburst)


def strategy_runs(microburst, h_c: float, settings: GuidanceSettings, airframe: Airframe,
                  pilot_seed: int = 0, strategies=PAPER_STRATEGIES) -> dict:
    """h_min and flags of the strategies without the pilot and with the mean pilot.

    Parameters
    ----------
    microburst : sequence of 5 float
        [f_r, f_h, D_m, x_c_m, y_c_m].
    h_c : float
        Commanded altitude, m.
    settings : GuidanceSettings
        Guidance settings.
    airframe : Airframe
        The airframe.
    pilot_seed : int
        Noise seed of the mean pilot.
    strategies : sequence of EscapeStrategy or str
        The strategies to fly (default the paper's three).

    Returns
    -------
    dict
        Strategy name to its runs without and with the pilot.
    """
    runs = {}
    for strategy in strategies:
        strategy = parse_strategy(strategy)
        entry = {}
        for label, pilot in (("", None), ("_mean_pilot", "mean")):
            summary = simulate(strategy, h_c=h_c, microburst=microburst, pilot=pilot,
                               pilot_seed=pilot_seed, settings=settings, airframe=airframe).summary
            entry[f"h_min{label}_m"] = summary["h_min_m"]
            entry[f"crashed{label}"] = summary["crashed"]
            entry[f"stall_triggered{label}"] = summary["stall_triggered"]
            entry[f"status{label}"] = summary["status"]
            entry[f"outcome{label}"] = summary["outcome"]
        runs[strategy.label] = entry
    return runs


def escape_benchmark(microburst=DEFAULT_MICROBURST, h_c: float = DEFAULT_COMMANDED_ALTITUDE_M,
                     intervals: int = 100, settings: GuidanceSettings | None = None,
                     airframe: Airframe | None = None, pilot_seed: int = 0,
                     escape_problem: EscapeProblem | None = None,
                     strategies=PAPER_STRATEGIES) -> dict:
    """The optimal escape and the strategies for one encounter.

    Parameters
    ----------
    microburst : sequence of 5 floats
        [f_r, f_h, D_m, x_c_m, y_c_m], eq. (26).
    h_c : float
        Commanded altitude of dive and altitude guidance, m.
    intervals : int
        Shooting intervals of the optimum from the escape start to the end of the run.
    settings : GuidanceSettings, optional
        Default: the documented defaults.
    airframe : Airframe, optional
        Default: the 747-100 data.
    pilot_seed : int
        Noise seed of the mean pilot.
    escape_problem : EscapeProblem, optional
        A built NLP (:func:`benchmark_escape_problem`) to reuse across encounters.
    strategies : sequence of EscapeStrategy or str
        The strategies compared with the optimum (default the paper's three).

    Returns
    -------
    dict
        JSON-ready: ``h_min_opt_m``, the solver record, ``t_escape_s``, and ``strategies`` =
        {name: {h_min_m, h_min_mean_pilot_m, regret_m, regret_mean_pilot_m, ...}}; the key
        ``optimal`` holds the :class:`windshear.optimal.escape.OptimalEscape` itself.
    """
    microburst = validate_microburst(microburst)
    h_c = check_commanded_altitude(h_c)
    settings = settings if settings is not None else GuidanceSettings()
    airframe = airframe if airframe is not None else load_airframe()
    start, horizon, guess, _ = escape_start_and_guess(microburst, intervals, settings, airframe)
    if escape_problem is None:
        escape_problem = benchmark_escape_problem(intervals, settings, airframe)
    elif escape_problem.intervals != intervals:
        raise ValueError(f"escape_problem has {escape_problem.intervals} intervals; "
                         f"intervals = {intervals}")
    optimal = escape_problem.solve(start, microburst, horizon, guess)
    strategies = strategy_runs(microburst, h_c, settings, airframe, pilot_seed, strategies)
    for entry in strategies.values():
        for label in ("", "_mean_pilot"):
            # a lost aircraft keeps no altitude: its regret is the whole optimum
            kept = 0.0 if entry[f"outcome{label}"] == "loss_of_control" else entry[f"h_min{label}_m"]
            entry[f"regret{label}_m"] = optimal.h_min_m - kept
    return {"microburst": dict(zip(("f_r", "f_h", "D_m", "x_c_m", "y_c_m"), microburst)),
            "h_c_m": h_c, "t_escape_s": start.time_s, "horizon_s": horizon,
            **optimal.as_dict(), "strategies": strategies, "pilot_seed": pilot_seed,
            "optimal": optimal}


