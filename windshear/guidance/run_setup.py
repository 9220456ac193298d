"""Everything a run starts from: the microburst check, the trimmed start point, the initial
closed-loop state and the run's parameter vector. Shared by :func:`windshear.guidance.simulate`,
the batch runner and the optimal-escape benchmark.
"""

from __future__ import annotations

import math

import casadi as ca
import numpy as np

from windshear.base.encounter import MICROBURST_RANGES, check_commanded_altitude
from windshear.base.ranges import check_number
from windshear.guidance.closed_loop import PARAMETER_LAYOUT, ClosedLoop
from windshear.guidance.escape_api import EscapeStrategy
from windshear.guidance.pade import pade_steady_state
from windshear.guidance.pilot import PilotParameters
from windshear.guidance.settings import GuidanceSettings
from windshear.guidance.strategies import PAPER_STRATEGIES, parse_strategy
from windshear.symbolic.dryden import N_TURBULENCE_STATES
from windshear.symbolic.microburst import PARAMETER_NAMES
from windshear.symbolic.states import OUTPUT_INDEX
from windshear.symbolic.trim import trim_glide_path

__all__ = [
    "UNUSED_COMMANDED_ALTITUDE_M",
    "validate_microburst",
    "start_position",
    "start_trim",
    "initial_conditions",
    "run_parameters",
    "check_still_air_approach",
]

UNUSED_COMMANDED_ALTITUDE_M = 1.0
"""Placeholder h_c of pitch guidance, which has none (see :func:`run_parameters`)."""


def validate_microburst(microburst) -> tuple:
    """Check microburst = [f_r, f_h, D, x_c, y_c]; raise ValueError naming the field.

    Parameters
    ----------
    microburst : sequence of 5 float
        [f_r, f_h, D_m, x_c_m, y_c_m], eq. (26).

    Returns
    -------
    tuple of 5 float
    """
    values = tuple(float(v) for v in microburst)
    if len(values) != 5:
        raise ValueError(f"microburst needs 5 parameters {PARAMETER_NAMES}, got {len(values)}")
    for name, value in zip(PARAMETER_NAMES, values):
        low, high = MICROBURST_RANGES.get(name, (None, None))
        check_number(f"microburst {name}", value, low, high)
    return values


def start_position(settings: GuidanceSettings, microburst) -> tuple:
    """(x0, h0) in m: where the approach starts on the glide path.

    By default ``start_altitude_m`` up the path, whatever the microburst. With
    ``start_clear_of_outflow`` = c > 0, an approach that would start within c D/2 of the
    microburst's centre (horizontally) starts farther out and higher on the same path, on that
    circle's upwind side, so that it always flies into the outflow from outside.

    Parameters
    ----------
    settings : GuidanceSettings
        Start height, glide slope, aim point and ``start_clear_of_outflow``.
    microburst : sequence of 5 float
        [f_r, f_h, D_m, x_c_m, y_c_m].

    Returns
    -------
    tuple
        (x0_m, h0_m).
    """
    s = settings
    tan_gamma = math.tan(s.glide_slope_rad)
    x0 = s.aim_point_x_m - s.start_altitude_m / tan_gamma
    clearance = s.start_clear_of_outflow * float(microburst[2]) / 2.0
    x_c, y_c = float(microburst[3]), float(microburst[4])
    if clearance > 0.0 and abs(y_c) < clearance and math.hypot(x0 - x_c, y_c) < clearance:
        x0 = x_c - math.sqrt(clearance**2 - y_c**2)
    return x0, (s.aim_point_x_m - x0) * tan_gamma


def _start_point(loop: ClosedLoop, microburst):
    """Start position (x0, h0) and the loop's microburst's wind and Jacobian there."""
    x0, h0 = start_position(loop.settings, microburst)
    wind, jacobian = loop.aircraft.microburst_wind([0.0] * 9 + [x0, 0.0, h0, 0.0], microburst)
    return (x0, h0), np.array(wind).ravel(), jacobian


def start_trim(loop: ClosedLoop, microburst):
    """Trim on the glide path at the start point in the local wind of the microburst.

    Depends on the microburst only (not on the pilot or the strategy), so a study computes it
    once per sample. Raises TrimError when the local wind makes the approach untrimmable.

    Parameters
    ----------
    loop : ClosedLoop
        The closed loop (its aircraft and settings).
    microburst : sequence of 5 float
        [f_r, f_h, D_m, x_c_m, y_c_m].

    Returns
    -------
    windshear.symbolic.trim.TrimResult
    """
    s = loop.settings
    (x0, h0), wind, _ = _start_point(loop, microburst)
    return trim_glide_path(loop.aircraft, s.approach_airspeed_m_s, -s.glide_slope_rad,
                           h0, x_m=x0, wind_ned_m_s=wind)


def _delay_pilot(pilot: PilotParameters | None) -> PilotParameters:
    """The pilot whose delay and lag fill the loop's states; the mean pilot when there is none
    (the loop then ignores them, but their filters must stay well-posed)."""
    return pilot if pilot is not None else PilotParameters.mean()


def initial_conditions(loop: ClosedLoop, microburst, pilot: PilotParameters | None, trim=None,
                       turbulence_start=None):
    """(z0, trim) on the glide path at the start point, trimmed in the local wind.

    ``trim`` may be passed in when already known for this microburst (:func:`start_trim`).
    With turbulence, ``turbulence_start`` is the Dryden filters' initial state
    (:func:`windshear.guidance.noise.turbulence_start`; zeros if None).

    Parameters
    ----------
    loop : ClosedLoop
        The closed loop.
    microburst : sequence of 5 float
        [f_r, f_h, D_m, x_c_m, y_c_m].
    pilot : PilotParameters or None
        The pilot (None: no pilot model).
    trim : windshear.symbolic.trim.TrimResult, optional
        The start trim, if already computed.
    turbulence_start : numpy.ndarray (5,), optional
        Initial Dryden filter states (only read when the settings switch turbulence on).

    Returns
    -------
    tuple
        (z0 (nz,), TrimResult).
    """
    s = loop.settings
    _, wind, jacobian = _start_point(loop, microburst)
    if trim is None:
        trim = start_trim(loop, microburst)
    y = np.array(loop.outputs_function(trim.state, trim.controls, wind, jacobian)).ravel()
    f_factor = y[OUTPUT_INDEX["f_factor"]]
    tau = _delay_pilot(pilot).reaction_delay_s
    pade = lambda u: np.array(ca.evalf(pade_steady_state(u, tau, s.pade_order))).ravel()  # noqa: E731
    n_reg = s.register_length
    turbulence = {}
    if s.turbulence:
        turbulence = {"turbulence": np.zeros(N_TURBULENCE_STATES) if turbulence_start is None
                      else np.asarray(turbulence_start, dtype=float)}
    z0 = loop.layout.join_numeric({
        **turbulence, "aircraft": trim.state, "pade_f_factor": pade(f_factor),
        "pade_pitch": pade(trim.theta_rad), "elevator_lag_rad": trim.elevator_rad,
        "hold_pitch_rad": 0.0, "hold_integral_m_times_s": 0.0, "actuators_rad": trim.controls[0:3],
        "mode": 0.0, "stall_latch": 0.0, "stall_active": 0.0, "stall_pitch_rad": 0.0,
        "register_flags": np.zeros(n_reg), "h_min_m": 1e9, "t_escape_s": -1.0, "escaped": 0.0,
        "stall_triggered": 0.0, "crashed": 0.0, "landed": 0.0, "v_min_m_s": 1e9,
        "alpha_max_rad": -1e9, "t_h_min_s": -1.0, "left_envelope": 0.0, "time_s": 0.0,
    })
    return z0, trim


def run_parameters(strategy: EscapeStrategy, h_c: float, microburst, pilot: PilotParameters | None,
                   settings: GuidanceSettings, trim_throttle: float, hold_gain_scale=(1.0, 1.0),
                   stall_alpha_rad: float | None = None, engine_time_scale: float = 1.0,
                   code: int | None = None):
    """(p vector, delay_clipped) for one run.

    ``hold_gain_scale`` = (s_pi, s_d) scales the settings' altitude-hold gains for this run
    (:mod:`windshear.guidance.altitude_hold`); both must be positive. ``stall_alpha_rad``
    replaces the settings' alpha_max of stall prevention for this run, and ``engine_time_scale``
    scales the airframe's engine time constant (both sensitivity factors).

    A strategy without a commanded altitude (pitch guidance) has no h_c: its ``h_c`` (NaN in a
    study's table) is replaced
    by a finite placeholder, because the loop evaluates every strategy's branch and a NaN there
    would reach the altitude-hold states.

    Parameters
    ----------
    strategy : EscapeStrategy or str
        Escape strategy.
    h_c : float
        Commanded altitude, m (ignored by a strategy that needs none).
    microburst : sequence of 5 float
        [f_r, f_h, D_m, x_c_m, y_c_m].
    pilot : PilotParameters or None
        The pilot (None: no pilot model).
    settings : GuidanceSettings
        The loop's settings.
    trim_throttle : float
        Throttle of the start trim, 0..1.
    hold_gain_scale : (float, float)
        (s_pi, s_d).
    stall_alpha_rad : float, optional
        alpha_max of stall prevention, rad, 0 to 30 deg (default: ``settings.stall_alpha_rad``).
    engine_time_scale : float
        Scale on the engine time constant, 0 to 10 (1: the data file's).
    code : int, optional
        The strategy's code in the loop (:meth:`ClosedLoop.strategy_code`); by default that of
        one of the paper's three.

    Returns
    -------
    tuple
        (p (np,), whether the delay was clipped to the register).
    """
    used = _delay_pilot(pilot)
    if stall_alpha_rad is None:
        stall_alpha_rad = settings.stall_alpha_rad
    elif not (0.0 < stall_alpha_rad <= math.radians(30.0)):
        raise ValueError(f"stall_alpha_rad = {stall_alpha_rad!r}; allowed (0, 30 deg]")
    if not (0.0 < engine_time_scale <= 10.0):
        raise ValueError(f"engine_time_scale = {engine_time_scale!r}; allowed (0, 10]")
    scale_pi, scale_d = (float(v) for v in hold_gain_scale)
    if not (math.isfinite(scale_pi) and math.isfinite(scale_d) and scale_pi > 0 and scale_d >= 0):
        raise ValueError(f"hold_gain_scale = {hold_gain_scale!r}: need s_pi > 0 and s_d >= 0")
    strategy = parse_strategy(strategy)
    if code is None:
        code = PAPER_STRATEGIES.index(strategy)
    if not strategy.needs_commanded_altitude:
        h_c = UNUSED_COMMANDED_ALTITUDE_M
    else:
        check_commanded_altitude(h_c, f"h_c of {strategy.label}")
    steps = int(round(used.reaction_delay_s / settings.time_step_s))
    clipped = steps > settings.register_length - 1
    observation_variance = (used.altitude_noise_variance_m2 if strategy.observes == "altitude"
                            else used.pitch_noise_variance_rad2)
    p = PARAMETER_LAYOUT.join_numeric({
        "microburst": microburst, "reaction_delay_s": used.reaction_delay_s,
        "neuromuscular_lag_s": used.neuromuscular_lag_s,
        "observation_std": math.sqrt(observation_variance),
        "motor_std_rad": math.sqrt(used.motor_noise_variance_rad2),
        "delay_steps": min(steps, settings.register_length - 1),
        "strategy": code, "h_c_m": h_c,
        "pilot_on": 0.0 if pilot is None else 1.0, "trim_throttle": trim_throttle,
        "hold_gain_scale": [scale_pi, scale_d], "stall_alpha_rad": float(stall_alpha_rad),
        "engine_time_scale": float(engine_time_scale),
    })
    return p, clipped


def check_still_air_approach(airframe, settings: GuidanceSettings) -> None:
    """Trim the approach in still air at the start, or raise TrimError saying that no run of a
    study could start: a study checks this before its first run, so that an airframe that
    cannot fly the approach is one error, not a table of untrimmed runs.

    Parameters
    ----------
    airframe : windshear.symbolic.airframe.Airframe or None
        The study's airframe (None: the packaged 747-100).
    settings : GuidanceSettings
        Approach airspeed, glide slope and start height.
    """
    from windshear.symbolic.aircraft import Aircraft
    from windshear.symbolic.trim import TrimError

    try:
        trim_glide_path(Aircraft(airframe), settings.approach_airspeed_m_s,
                        -settings.glide_slope_rad, settings.start_altitude_m)
    except TrimError as error:
        raise TrimError(f"the airframe cannot trim the approach even in still air "
                        f"({settings.approach_airspeed_m_s:g} m/s on the glide slope at "
                        f"{settings.start_altitude_m:g} m), so no run of the study could start: "
                        f"{error}") from None

