"""Closed-loop simulation of one encounter: the Python API behind ``windshear simulate``.

``simulate(strategy, h_c=..., microburst=..., pilot=..., ...)`` returns a
:class:`SimulationResult` with the summary and, when asked, the full time history.
Summary-only runs fold the step over time and never build the history.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from windshear.base.encounter import (
    DEFAULT_COMMANDED_ALTITUDE_M,
    DEFAULT_MICROBURST,
    check_commanded_altitude,
)
from windshear.base.provenance import provenance
from windshear.guidance.closed_loop import ClosedLoop
from windshear.guidance.compiled_run import compiled_loop
from windshear.guidance.escape_api import EscapeStrategy
from windshear.guidance.history import history_table
from windshear.guidance.noise import extension_base, extension_noise, run_noise
from windshear.guidance.outcome import (
    BOOLEAN_COLUMNS,
    INTEGER_COLUMNS,
    TEXT_COLUMNS,
    fly_until_decided,
    summaries_from_states,
)
from windshear.guidance.pilot import PilotParameters
from windshear.guidance.run_setup import (
    initial_conditions,
    run_parameters,
    validate_microburst,
)
from windshear.guidance.segmented_run import SegmentedRun
from windshear.guidance.settings import GuidanceSettings
from windshear.guidance.strategies import parse_strategy
from windshear.guidance.touchdown import ground_contact
from windshear.symbolic.airframe import Airframe, airframe_record, default_airframe
from windshear.symbolic.microburst import PARAMETER_NAMES
from windshear.symbolic.states import STATE_NAMES

__all__ = ["SimulationResult", "summarize", "simulate"]


@dataclass
class SimulationResult:
    """Outcome of one closed-loop run.

    ``summary`` keys (SI, angles in degrees at this user-facing edge): the columns of
    :data:`windshear.guidance.outcome.SUMMARY_COLUMNS` (h_min_m is the minimum altitude from the
    escape start to the end, NaN if the alarm never fired; ``outcome`` is survived, crashed,
    loss_of_control, undecided, no_alarm or crashed_without_alarm; ``status`` "ok" or "nan";
    ``extensions`` how many horizons an undecided run was flown on), end_state (13 states, SI)
    and ground_contact (where and how it reached the ground,
    :func:`windshear.guidance.touchdown.ground_contact`, or None).
    ``history`` (when requested): dict of 1-D arrays over time, names with units.

    Attributes
    ----------
    strategy : EscapeStrategy
        The escape strategy flown.
    h_c_m : float
        h_c, m (None in the JSON for pitch guidance, which does not use it).
    microburst : tuple of 5 float
        [f_r, f_h, D_m, x_c_m, y_c_m].
    pilot : PilotParameters or None
        The pilot, None without the pilot model.
    settings : GuidanceSettings
        The settings of the run.
    summary : dict
        As above.
    history : dict or None
        As above.
    pilot_seed : int or None
        The noise seed used (None without a pilot).
    airframe : Airframe or None
        The airframe flown (None: the packaged 747-100).
    """

    strategy: EscapeStrategy
    h_c_m: float
    microburst: tuple
    pilot: PilotParameters | None
    settings: GuidanceSettings
    summary: dict
    history: dict | None = field(default=None, repr=False)
    pilot_seed: int | None = None
    airframe: Airframe | None = None

    def _history(self) -> dict:
        if self.history is None:
            raise ValueError("this run kept no time history: simulate(..., history=True)")
        return self.history

    @property
    def frame(self):
        """The time history as a pandas DataFrame, one row per time step (columns named with
        their units, as :attr:`history`)."""
        import pandas as pd

        return pd.DataFrame(self._history())

    def plot(self, path=None):
        """Altitude, airspeed, pitch and angle of attack against time
        (:func:`windshear.guidance.figures.history_plot`).

        Parameters
        ----------
        path : str or pathlib.Path, optional
            Write the figure there (its suffix names the format) instead of returning it.

        Returns
        -------
        matplotlib.figure.Figure or None
            The figure, when no path is given.
        """
        from windshear.guidance.figures import history_figure, history_plot

        self._history()
        if path is not None:
            history_figure(path, self)
            return None
        return history_plot(self)

    def as_dict(self) -> dict:
        """Summary with what reproduces it: inputs, seed, time step, package versions.

        Returns
        -------
        dict
            JSON-ready: provenance, inputs, settings and the summary.
        """
        return {
            **provenance(),
            # the seed draws the pilot's noise and the turbulence
            "pilot_seed": (None if self.pilot is None and not self.settings.turbulence
                           else self.pilot_seed),
            "time_step_s": self.settings.time_step_s,
            "microburst_model": self.settings.microburst.as_dict(),
            "turbulence_w20_m_s": self.settings.turbulence_w20_m_s,
            "strategy": self.strategy.label,
            # a strategy with parameters of its own (a plug-in, a literature escape) records them
            **({"strategy_record": self.strategy.record()} if self.strategy.parameters
               or self.strategy.source_sha256 else {}),
            # pitch guidance has no commanded altitude
            "h_c_m": self.h_c_m if self.strategy.needs_commanded_altitude else None,
            "microburst": dict(zip(PARAMETER_NAMES, self.microburst)),
            "pilot": None if self.pilot is None else self.pilot.as_dict(),
            "airframe": airframe_record(self.airframe if self.airframe is not None
                                        else default_airframe()),
            **self.summary,
        }


def summarize(loop: ClosedLoop, z_end: np.ndarray, delay_clipped: bool = False,
              extensions: int = 0) -> dict:
    """Summary dictionary of one run from its final closed-loop state
    (:func:`windshear.guidance.outcome.summaries_from_states`, one column).

    Parameters
    ----------
    loop : ClosedLoop
        The loop that flew the run.
    z_end : numpy.ndarray (nz,)
        Final closed-loop state.
    delay_clipped : bool
        Whether the reaction delay was clipped.
    extensions : int
        Further horizons flown.

    Returns
    -------
    dict
        The run's summary (SI; angles in degrees), end state and ground contact.
    """
    columns = summaries_from_states(loop.layout, np.asarray(z_end, dtype=float).reshape(-1, 1),
                                    loop.settings.start_altitude_m, [delay_clipped], [extensions],
                                    loop.settings.touchdown_sink_rate_max_m_s,
                                    loop.settings.runway_half_width_m)
    summary = {}
    for name, values in columns.items():
        value = values[0]
        if name in BOOLEAN_COLUMNS:
            summary[name] = bool(value)
        elif name in TEXT_COLUMNS:
            summary[name] = str(value)
        elif name in INTEGER_COLUMNS:
            summary[name] = int(value)
        else:
            summary[name] = float(value)
    z = loop.layout.split(np.asarray(z_end, dtype=float).ravel())
    summary["end_state"] = dict(zip(STATE_NAMES, (float(v) for v in z["aircraft"])))
    # where the aircraft reached the ground and which touchdown limits it broke (None aloft)
    summary["ground_contact"] = (ground_contact(z["aircraft"], loop.settings)
                                 if z["crashed"] > 0.5 or z["landed"] > 0.5 else None)
    return summary


def _planned(progress, settings: GuidanceSettings, history: bool):
    """``progress(steps)`` for :class:`SegmentedRun`: ``progress(steps, planned)``, the plan
    one horizon (two with the history) and one more for each further horizon flown."""
    if progress is None:
        return None
    state = {"flown": 0, "planned": settings.steps * (2 if history else 1)}

    def report(steps):
        state["flown"] += steps
        if state["flown"] > state["planned"]:
            state["planned"] += settings.steps
        progress(steps, state["planned"])
    return report


def simulate(strategy="pitch", h_c: float = DEFAULT_COMMANDED_ALTITUDE_M, microburst=DEFAULT_MICROBURST,
             pilot: PilotParameters | str | None = None, pilot_seed=0,
             settings: GuidanceSettings | None = None, airframe: Airframe | None = None,
             history: bool = False, progress=None) -> SimulationResult:
    """Simulate one approach and escape.

    Parameters
    ----------
    strategy : str or EscapeStrategy
        A built-in's name ("pitch", "dive", "altitude"), ``FILE.py:CLASS`` or a strategy
        (:mod:`windshear.guidance.strategies`).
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
        Also return the full time history: the same run integrated again, recording every
        step (costs memory; summaries never need it).
    progress : callable, optional
        ``progress(steps, planned)`` after each block of the run
        (:mod:`windshear.guidance.segmented_run`): the steps just flown and the steps planned
        so far (a further horizon of an undecided run adds to the plan).

    Returns
    -------
    SimulationResult
        The run's inputs, summary and (with ``history``) its time histories.
    """
    strategy = parse_strategy(strategy)
    h_c = check_commanded_altitude(h_c)
    microburst = validate_microburst(microburst)
    if isinstance(pilot, str):
        if pilot not in ("mean", "none"):
            raise ValueError(f"pilot = {pilot!r}; allowed: 'mean', 'none' or PilotParameters")
        pilot = PilotParameters.mean() if pilot == "mean" else None
    if not isinstance(pilot_seed, np.random.SeedSequence) and not (
            isinstance(pilot_seed, (int, np.integer)) and pilot_seed >= 0):
        raise ValueError(f"pilot_seed = {pilot_seed!r} must be a non-negative integer")
    settings = settings if settings is not None else GuidanceSettings()
    airframe = airframe if airframe is not None else default_airframe()
    loop, step, _ = compiled_loop(airframe, settings, (strategy,))
    segmented = SegmentedRun(loop, step, _planned(progress, settings, history))
    noise, turbulence_start = run_noise(pilot_seed, settings.noise_samples, settings.turbulence)
    z0, trim = initial_conditions(loop, microburst, pilot, turbulence_start=turbulence_start)
    p, clipped = run_parameters(strategy, float(h_c), microburst, pilot, settings, trim.throttle,
                                code=loop.strategy_code(strategy))
    z_end, flown_on = fly_until_decided(
        segmented.run, segmented.run(z0, noise, p), p[:, None],
        lambda k, _: extension_noise(extension_base(pilot_seed), k, settings.noise_samples,
                                     settings.turbulence),
        loop.layout, settings.start_altitude_m, settings.max_extensions)
    z_end, extensions = z_end.ravel(), int(flown_on[0])
    recorded = None
    if history:
        # the same noise the summary run used, horizon after horizon
        noise = np.hstack([noise] + [extension_noise(extension_base(pilot_seed), k,
                                                     settings.noise_samples, settings.turbulence)
                                     for k in range(extensions)])
        trajectory = segmented.trajectory(z0, np.repeat(noise, settings.substeps, axis=1), p)
        trajectory = np.hstack([z0[:, None], trajectory])
        recorded = history_table(loop, trajectory, p)
    return SimulationResult(strategy, float(h_c), microburst, pilot, settings,
                            summarize(loop, z_end, clipped, extensions), recorded,
                            pilot_seed if isinstance(pilot_seed, (int, np.integer)) else None,
                            airframe)


