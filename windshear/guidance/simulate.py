"""Closed-loop simulation of one encounter: the Python API behind ``windshear simulate``.

``simulate(strategy, h_c=..., microburst=..., pilot=..., ...)`` returns a
:class:`SimulationResult` with the summary and, when asked, the full time history.
Summary-only runs fold the step over time and never build the history.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass, field

import casadi as ca
import numpy as np

import windshear
from windshear.guidance.closed_loop import PARAMETER_LAYOUT, ClosedLoop
from windshear.guidance.noise import standard_noise
from windshear.guidance.pade import pade_steady_state
from windshear.guidance.pilot import PilotParameters
from windshear.guidance.settings import GuidanceSettings
from windshear.guidance.strategies import MODE_NAMES, Strategy
from windshear.symbolic.aircraft import Aircraft
from windshear.symbolic.airframe import Airframe, load_airframe
from windshear.symbolic.microburst import PARAMETER_NAMES, microburst_function
from windshear.symbolic.states import OUTPUT_INDEX, OUTPUT_NAMES, STATE_NAMES
from windshear.symbolic.trim import trim_glide_path

DEFAULT_MICROBURST = (2.0, 2.0, 2000.0, -1500.0, 0.0)
"""theta = [f_r, f_h, D_m, x_c_m, y_c_m] at the means of eq. (28)."""

UNUSED_COMMANDED_ALTITUDE_M = 1.0
"""Placeholder h_c of pitch guidance, which has none (see :func:`run_parameters`)."""



def validate_microburst(theta) -> tuple:
    """Check theta = [f_r, f_h, D, x_c, y_c]; raise ValueError naming the field."""
    values = tuple(float(v) for v in theta)
    if len(values) != 5:
        raise ValueError(f"microburst needs 5 parameters {PARAMETER_NAMES}, got {len(values)}")
    for name, value in zip(PARAMETER_NAMES, values):
        if not math.isfinite(value):
            raise ValueError(f"microburst {name} = {value} must be finite")
    f_r, f_h, diameter, _, _ = values
    if not 0.0 <= f_r <= 10.0:
        raise ValueError(f"microburst f_r = {f_r:g} is out of range; allowed [0, 10]")
    if not 0.0 <= f_h <= 10.0:
        raise ValueError(f"microburst f_h = {f_h:g} is out of range; allowed [0, 10]")
    if not 100.0 <= diameter <= 10000.0:
        raise ValueError(f"microburst D = {diameter:g} m is out of range; allowed [100, 10000] m")
    return values


@dataclass
class SimulationResult:
    """Outcome of one closed-loop run.

    ``summary`` keys (SI, angles in degrees at this user-facing edge): h_min_m (minimum altitude
    from escape start to the end, NaN if the alarm never fired), t_escape_s, escaped,
    stall_triggered, crashed, landed (alarm never fired and the approach reached the runway),
    v_min_m_s, alpha_max_deg (over the escape), t_h_min_s, t_end_s, status ("ok"; "nan" when
    the run produced non-finite numbers; "out_of_envelope" when the state left the range where
    the model means something, :mod:`windshear.symbolic.envelope`), delay_clipped, and end_state
    (13 states, SI).
    ``history`` (when requested): dict of 1-D arrays over time, names with units.
    """

    strategy: Strategy
    commanded_altitude_m: float
    microburst: tuple
    pilot: PilotParameters | None
    settings: GuidanceSettings
    summary: dict
    history: dict | None = field(default=None, repr=False)
    pilot_seed: int | None = None

    def as_dict(self) -> dict:
        """Summary with what reproduces it: inputs, seed, time step, package versions."""
        return {
            "windshear_version": windshear.__version__,
            "casadi_version": ca.__version__,
            "pilot_seed": None if self.pilot is None else self.pilot_seed,
            "time_step_s": self.settings.time_step_s,
            "strategy": self.strategy.label,
            "h_c_m": self.commanded_altitude_m,
            "microburst": dict(zip(PARAMETER_NAMES, self.microburst)),
            "pilot": None if self.pilot is None else self.pilot.as_dict(),
            **self.summary,
        }


@functools.lru_cache(maxsize=8)
def compiled_loop(airframe: Airframe, settings: GuidanceSettings):
    """(ClosedLoop, step, run_summary) for an airframe and settings, built once and cached.

    ``run_summary(z0, noise[2 x M], p) -> z_end`` folds the step over a whole run:
    ``substeps`` steps per noise sample (noise held), M noise samples.
    """
    loop = ClosedLoop(Aircraft(airframe), settings)
    step = loop.step_function()
    z = ca.MX.sym("z", loop.layout.size)
    noise = ca.MX.sym("noise", 2)
    p = ca.MX.sym("p", PARAMETER_LAYOUT.size)
    k = settings.substeps
    inner = step.fold(k)
    held = ca.Function("noise_period", [z, noise, p],
                       [inner(z, ca.repmat(noise, 1, k), ca.repmat(p, 1, k))])
    m = settings.noise_samples
    outer = held.fold(m)
    noise_run = ca.MX.sym("noise", 2, m)
    run = ca.Function("run_summary", [z, noise_run, p], [outer(z, noise_run, ca.repmat(p, 1, m))],
                      ["z0", "noise", "p"], ["z_end"])
    return loop, step, run


def _start_point(settings: GuidanceSettings, theta):
    """Start position on the glide path and the microburst's wind and Jacobian there."""
    x0 = settings.aim_point_x_m - settings.start_altitude_m / math.tan(settings.glide_slope_rad)
    wind, jacobian = microburst_function()([x0, 0.0, -settings.start_altitude_m], theta)
    return x0, np.array(wind).ravel(), jacobian


def start_trim(loop: ClosedLoop, theta):
    """Trim on the glide path at the start point in the local wind of the microburst theta.

    Depends on the microburst only (not on the pilot or the strategy), so a study computes it
    once per sample. Raises TrimError when the local wind makes the approach untrimmable.
    """
    s = loop.settings
    x0, wind, _ = _start_point(s, theta)
    return trim_glide_path(loop.aircraft, s.approach_airspeed_m_s, -s.glide_slope_rad,
                           s.start_altitude_m, x_m=x0, wind_ned_m_s=wind)


def _delay_pilot(pilot: PilotParameters | None) -> PilotParameters:
    """The pilot whose delay and lag fill the loop's states; the mean pilot when there is none
    (the loop then ignores them, but their filters must stay well-posed)."""
    return pilot if pilot is not None else PilotParameters.mean()


def initial_conditions(loop: ClosedLoop, theta, pilot: PilotParameters | None, trim=None):
    """(z0, trim) on the glide path at the start point, trimmed in the local wind.

    ``trim`` may be passed in when already known for this microburst (:func:`start_trim`).
    """
    s = loop.settings
    _, wind, jacobian = _start_point(s, theta)
    if trim is None:
        trim = start_trim(loop, theta)
    y = np.array(loop.outputs_function(trim.state, trim.controls, wind, jacobian)).ravel()
    f_factor = y[OUTPUT_INDEX["f_factor"]]
    tau = _delay_pilot(pilot).reaction_delay_s
    pade = lambda u: np.array(ca.evalf(pade_steady_state(u, tau, s.pade_order))).ravel()  # noqa: E731
    n_reg = s.register_length
    z0 = loop.layout.join_numeric({
        "aircraft": trim.state, "pade_f_factor": pade(f_factor),
        "pade_pitch": pade(trim.theta_rad), "elevator_lag_rad": trim.elevator_rad,
        "hold_pitch_rad": 0.0, "hold_integral_m_s": 0.0, "actuators_rad": trim.controls[0:3],
        "mode": 0.0, "stall_latch": 0.0, "stall_active": 0.0, "stall_pitch_rad": 0.0,
        "register_stall": np.zeros(n_reg), "register_reached": np.zeros(n_reg),
        "register_out": np.zeros(n_reg), "h_min_m": 1e9, "t_escape_s": -1.0, "escaped": 0.0,
        "stall_triggered": 0.0, "crashed": 0.0, "landed": 0.0, "v_min_m_s": 1e9,
        "alpha_max_rad": -1e9, "t_h_min_s": -1.0, "left_envelope": 0.0, "time_s": 0.0,
    })
    return z0, trim


def run_parameters(strategy: Strategy, h_c: float, theta, pilot: PilotParameters | None,
                   settings: GuidanceSettings, trim_throttle: float):
    """(p vector, delay_clipped) for one run.

    Pitch guidance has no commanded altitude: its ``h_c`` (NaN in a study's table) is replaced
    by a finite placeholder, because the loop evaluates every strategy's branch and a NaN there
    would reach the altitude-hold states.
    """
    used = _delay_pilot(pilot)
    if strategy is Strategy.PITCH:
        h_c = UNUSED_COMMANDED_ALTITUDE_M
    elif not (math.isfinite(h_c) and h_c > 0.0):
        raise ValueError(f"h_c = {h_c!r} must be a positive number of metres for {strategy.label}")
    steps = int(round(used.reaction_delay_s / settings.time_step_s))
    clipped = steps > settings.register_length - 1
    observation_variance = (used.altitude_noise_variance_m2 if strategy is Strategy.ALTITUDE
                            else used.pitch_noise_variance_rad2)
    p = PARAMETER_LAYOUT.join_numeric({
        "theta": theta, "reaction_delay_s": used.reaction_delay_s,
        "neuromuscular_lag_s": used.neuromuscular_lag_s,
        "observation_std": math.sqrt(observation_variance),
        "motor_std_rad": math.sqrt(used.motor_noise_variance_rad2),
        "delay_steps": min(steps, settings.register_length - 1),
        "strategy": int(strategy), "commanded_altitude_m": h_c,
        "pilot_on": 0.0 if pilot is None else 1.0, "trim_throttle": trim_throttle,
    })
    return p, clipped


def run_status(finite, left_envelope):
    """"nan" (non-finite numbers), "out_of_envelope" (see windshear.symbolic.envelope) or "ok";
    works elementwise on numpy arrays."""
    return np.where(~np.asarray(finite), "nan",
                    np.where(np.asarray(left_envelope), "out_of_envelope", "ok")).tolist()


def summarize(loop: ClosedLoop, z_end: np.ndarray, delay_clipped: bool = False) -> dict:
    """Summary dictionary from the final closed-loop state."""
    z = loop.layout.split(np.asarray(z_end, dtype=float).ravel())
    escaped = bool(z["escaped"] > 0.5)
    finite = bool(np.all(np.isfinite(z_end)))
    summary = {
        "h_min_m": float(z["h_min_m"]) if escaped else math.nan,
        "t_escape_s": float(z["t_escape_s"]) if escaped else math.nan,
        "escaped": escaped,
        "stall_triggered": bool(z["stall_triggered"] > 0.5),
        "crashed": bool(z["crashed"] > 0.5),
        "landed": bool(z["landed"] > 0.5),
        "v_min_m_s": float(z["v_min_m_s"]) if escaped else math.nan,
        "alpha_max_deg": math.degrees(z["alpha_max_rad"]) if escaped else math.nan,
        "t_h_min_s": float(z["t_h_min_s"]) if escaped else math.nan,
        "t_end_s": float(z["time_s"]),
        "status": run_status(finite, z["left_envelope"] > 0.5),
        "delay_clipped": bool(delay_clipped),
        "end_state": dict(zip(STATE_NAMES, (float(v) for v in z["aircraft"]))),
    }
    return summary


def simulate(strategy="pitch", h_c: float = 40.0, microburst=DEFAULT_MICROBURST,
             pilot: PilotParameters | str | None = None, pilot_seed=0,
             settings: GuidanceSettings | None = None, airframe: Airframe | None = None,
             history: bool = False) -> SimulationResult:
    """Simulate one approach and escape.

    Parameters
    ----------
    strategy : {"pitch", "dive", "altitude"} or Strategy
    h_c : float
        Commanded altitude of dive and altitude guidance, m (> 0; ignored by pitch guidance).
    microburst : sequence of 5 floats
        [f_r, f_h, D_m, x_c_m, y_c_m].
    pilot : PilotParameters, "mean", "none" or None
        The human pilot; None or "none" flies the controller alone (no delay, lag or noise).
    pilot_seed : int or numpy.random.SeedSequence
        Seed of the observation and motor noise.
    settings : GuidanceSettings, optional
    airframe : Airframe, optional
    history : bool
        Also return the full time history (costs memory; summaries never need it).
    """
    strategy = Strategy.parse(strategy)
    if not (isinstance(h_c, (int, float)) and math.isfinite(h_c) and h_c > 0.0):
        raise ValueError(f"h_c = {h_c!r} must be a positive number of metres")
    theta = validate_microburst(microburst)
    if isinstance(pilot, str):
        if pilot not in ("mean", "none"):
            raise ValueError(f"pilot = {pilot!r}; allowed: 'mean', 'none' or PilotParameters")
        pilot = PilotParameters.mean() if pilot == "mean" else None
    if not isinstance(pilot_seed, np.random.SeedSequence) and not (
            isinstance(pilot_seed, (int, np.integer)) and pilot_seed >= 0):
        raise ValueError(f"pilot_seed = {pilot_seed!r} must be a non-negative integer")
    settings = settings if settings is not None else GuidanceSettings()
    airframe = airframe if airframe is not None else load_airframe()
    loop, step, run = compiled_loop(airframe, settings)
    z0, trim = initial_conditions(loop, theta, pilot)
    p, clipped = run_parameters(strategy, float(h_c), theta, pilot, settings, trim.throttle)
    noise = standard_noise(pilot_seed, settings.noise_samples)
    recorded = None
    if history:
        n = settings.steps
        noise_steps = np.repeat(noise, settings.substeps, axis=1)
        trajectory = np.array(step.mapaccum(n)(z0, noise_steps, np.tile(p[:, None], (1, n))))
        trajectory = np.hstack([z0[:, None], trajectory])
        z_end = trajectory[:, -1]
        recorded = history_table(loop, trajectory, p)
    else:
        z_end = np.array(run(z0, noise, p)).ravel()
    return SimulationResult(strategy, float(h_c), theta, pilot, settings,
                            summarize(loop, z_end, clipped), recorded,
                            pilot_seed if isinstance(pilot_seed, (int, np.integer)) else None)


def history_table(loop: ClosedLoop, trajectory: np.ndarray, p: np.ndarray) -> dict:
    """Named time histories (SI; ``*_deg`` in degrees) from a state trajectory (nz x N)."""
    z = loop.layout.split(trajectory)
    theta = PARAMETER_LAYOUT.split(p)["theta"]
    outputs = loop.aircraft.output_function().map(trajectory.shape[1])
    controls = np.vstack([z["actuators_rad"], np.zeros((1, trajectory.shape[1]))])
    y = np.array(outputs(z["aircraft"], controls, np.asarray(theta)))
    table = {"time_s": z["time_s"]}
    for i, name in enumerate(STATE_NAMES):
        table[name] = z["aircraft"][i]
    for i, name in enumerate(OUTPUT_NAMES):
        table[name] = y[i]
    table["elevator_rad"] = z["actuators_rad"][0]
    table["aileron_rad"] = z["actuators_rad"][1]
    table["rudder_rad"] = z["actuators_rad"][2]
    table["mode"] = z["mode"]
    table["stall_active"] = z["stall_active"]
    table["stall_latch"] = z["stall_latch"]
    table["escaped"] = z["escaped"]
    for name in ("theta_rad", "alpha_rad", "gamma_air_rad", "elevator_rad"):
        table[name.replace("_rad", "_deg")] = np.degrees(table[name])
    return table


def write_history_csv(path, history: dict) -> None:
    """Write a run's time history as CSV, one column per named series (units in the names)."""
    import csv

    names = list(history)
    with open(path, "w", newline="") as stream:
        writer = csv.writer(stream)
        writer.writerow(names)
        for row in zip(*(history[n] for n in names)):
            writer.writerow([f"{v:.9g}" for v in row])


def mode_sequence(result: SimulationResult) -> list[str]:
    """Names of the modes visited, in order (needs a history)."""
    if result.history is None:
        raise ValueError("mode_sequence needs a result simulated with history=True")
    names = MODE_NAMES[result.strategy]
    sequence = []
    for mode, stall in zip(result.history["mode"], result.history["stall_active"]):
        name = "stall prevention" if stall > 0.5 else names[int(round(mode))]
        if not sequence or sequence[-1] != name:
            sequence.append(name)
    return sequence
