"""``mc rare`` as an analysis (issue 35's protocol): :func:`run_rare` estimates P(aircraft lost)
of one case, keeping each finished repetition in ``out/rare.json`` (:mod:`rare_folder`, so a
resumed run flies only the rest), and returns a :class:`RareResult`.

The estimators are :mod:`windshear.analyses.rare_events`' (subset simulation) and
:mod:`windshear.analyses.rare_importance`'s (cross-entropy importance sampling).
"""

from __future__ import annotations

from pathlib import Path

from windshear.analyses.rare_folder import RESULT_FILE, kept_repetitions, partial_record, rare_plan
from windshear.study.analysis_result import AnalysisResult
from windshear.study.config import StudyConfig
from windshear.study.run_options import RunOptions

__all__ = ["RareResult", "run_rare", "likeliest_loss_record", "loss_importance"]


class RareResult(AnalysisResult):
    """A rare-event estimate (:func:`run_rare`): ``rare.json``'s content (every repetition, the
    mean with its t interval and CoV, whether it is usable, the likeliest loss met, the plan).

    :meth:`plot` flies the likeliest loss again and draws its altitude, airspeed, pitch and
    angle of attack (without the pilot only, where the replay is the estimator's own run); it
    needs the study configuration, given at construction.

    Parameters
    ----------
    content : dict
        rare.json's content.
    config : StudyConfig, optional
        The study estimated on (its settings and airframe fly the likeliest loss again).
    folder : str or pathlib.Path, optional
        Where its files are (set by :meth:`write`).
    """

    kind = "rare"
    json_name = RESULT_FILE
    files = (RESULT_FILE,)

    def __init__(self, content: dict, config: StudyConfig | None = None, folder=None):
        super().__init__(content, folder)
        self.config = config

    @property
    def commanded_altitude_m(self) -> float:
        """The estimate's h_c, m (the default encounter's for a strategy that flies none)."""
        from windshear.base.encounter import DEFAULT_COMMANDED_ALTITUDE_M

        h_c = self.get("h_c_m")
        return DEFAULT_COMMANDED_ALTITUDE_M if h_c is None else float(h_c)

    def likeliest_loss(self) -> dict:
        """The likeliest loss the estimate met, to fly again.

        Returns
        -------
        dict
            ``rare.json``'s ``likeliest_loss``: the microburst, the pilot and the distance from
            the origin of the standard space.

        Raises
        ------
        ValueError
            Without the configuration, with the pilot's noise (a replay would not be the
            estimator's run), or when no flown encounter was lost.
        """
        loss = self.get("likeliest_loss")
        if self.config is None or self.get("pilot") or not loss:
            raise ValueError("rare result: the likeliest loss is drawn without the pilot, for a "
                             "result that met one, given its configuration")
        return loss

    def likeliest_loss_escape(self, intervals: int = 100) -> dict:
        """The optimal escape (maximum minimum altitude, IPOPT) of the likeliest loss's
        encounter, beside the strategy that lost it (about 25 s).

        Parameters
        ----------
        intervals : int
            Shooting intervals.

        Returns
        -------
        dict
            :func:`windshear.optimal.strategy_benchmark.escape_benchmark`'s result for that
            microburst and h_c, with the study's settings and airframe.
        """
        from windshear.optimal.strategy_benchmark import escape_benchmark
        from windshear.symbolic.microburst import PARAMETER_NAMES

        loss = self.likeliest_loss()
        microburst = tuple(loss["microburst"][name] for name in PARAMETER_NAMES)
        return escape_benchmark(microburst, self.commanded_altitude_m, intervals,
                                self.config.settings, self.config.airframe,
                                strategies=(self["strategy"],))

    def plot(self, name: str | None = None, escape: dict | None = None):
        """The likeliest loss met, flown again; with ``escape``, the optimal escape's altitude
        of the same encounter drawn beside it.

        Parameters
        ----------
        name : str, optional
            Not used: the result has this one figure.
        escape : dict, optional
            :meth:`likeliest_loss_escape`'s result.

        Returns
        -------
        matplotlib.figure.Figure

        Raises
        ------
        ValueError
            Without the configuration, with the pilot's noise (the replay would not be the
            estimator's run), or when no flown encounter was lost.
        """
        from windshear.analyses.rare_events import fly_likeliest_loss

        loss = self.likeliest_loss()
        figure = fly_likeliest_loss(self.config, self["strategy"], self.commanded_altitude_m,
                                    loss).plot()
        if escape is not None:
            optimal = escape["optimal"].optimal
            altitude = figure.axes[0]
            altitude.plot(optimal.time_s, optimal.states[11], color="tab:blue", lw=1.5,
                          label=f"optimal escape (h_min {escape['h_min_opt_m']:.1f} m)")
            altitude.plot([], [], color="k", label=f"{self['strategy']} (lost)")
            altitude.legend(fontsize=8, frameon=False)
        return figure


def _kept(out, plan: dict, resume: bool) -> tuple:
    """The repetitions an earlier run kept in ``out`` (``resume``), its folder claimed."""
    if out is None:
        if resume:
            raise ValueError("resume needs a folder: the one whose repetitions it continues")
        return [], []
    RareResult.claim(out)
    return kept_repetitions(out, plan, resume)


def _status(options: RunOptions, repeat: int, samples_per_level: int):
    from windshear.study.progress import StatusLine

    status = StatusLine(enabled=options.progress)

    def progress(repetition, runs):
        # the number of levels is not known in advance: runs so far, per repetition
        status.update(f"windshear mc rare: repetition {repetition + 1}/{repeat}: {runs} runs",
                      key=(repetition, runs // samples_per_level))

    return status, progress


def run_rare(config: StudyConfig, out=None, *, options: RunOptions | None = None,
             strategy, h_c: float, pilot: bool = False, samples_per_level: int = 1000,
             first_repetition: int = 0, repeat: int = 4, method: str = "subset") -> RareResult:
    """Estimate P(aircraft lost) per encounter of one case when it is small.

    Parameters
    ----------
    config : StudyConfig
        The study's distributions and models.
    out : str or pathlib.Path, optional
        Folder of ``rare.json``, rewritten after every repetition and once complete.
    options : RunOptions, optional
        Backend, threads, workers (each level's runs in slices), progress; ``resume``
        continues the repetitions kept in ``out`` (a larger ``repeat`` adds some).
    strategy : EscapeStrategy or str
        The escape strategy.
    h_c : float
        Commanded altitude, m.
    pilot : bool
        With the pilot model (its parameters among the sampled inputs).
    samples_per_level : int
        Runs per subset level or importance-sampling step.
    first_repetition : int
        OpenTURNS seed and noise sample of the first repetition.
    repeat : int
        Independent repetitions (their t interval is the honest one).
    method : str
        ``"subset"`` or ``"importance"`` (:data:`windshear.analyses.rare_methods.METHODS`).

    Returns
    -------
    RareResult
    """
    from windshear.analyses.rare_events import rare_crash_probability

    options = options or RunOptions()
    plan = rare_plan(config, strategy, h_c, pilot, samples_per_level, first_repetition, method)
    path = None if out is None else Path(out) / RESULT_FILE
    done = _kept(out, plan, options.resume)

    def keep(finished, failed):
        if path is not None:
            from windshear.study.owned_files import write_owned_json

            write_owned_json(path, partial_record(plan, finished, failed))

    status, progress = _status(options, repeat, samples_per_level)
    executor = None if not options.distributed else options.executor or options.new_executor()
    try:
        estimate = rare_crash_probability(
            config, strategy, h_c, pilot, samples_per_level, first_repetition, repeat,
            backend=options.backend, threads=options.threads_per_process, progress=progress,
            on_repetition=keep, executor=executor, done=done, method=method)
    finally:
        status.close()
        if executor is not None and executor is not options.executor:
            executor.close()
    result = RareResult({**estimate, "plan": plan}, config)
    if out is not None:
        result.write(out)
    return result


def likeliest_loss_record(result: RareResult, intervals: int = 100) -> dict:
    """What the likeliest loss of an estimate is, flown again and set beside its optimal escape:
    where and when the alarm fired, how the aircraft met the ground, and the best minimum
    altitude any escape from that alarm reaches (IPOPT, :meth:`RareResult.likeliest_loss_escape`).

    Parameters
    ----------
    result : RareResult
        An estimate without the pilot that met a loss, with its configuration.
    intervals : int
        Shooting intervals of the optimal escape.

    Returns
    -------
    dict
        JSON-ready: ``microburst``, ``h_c_m``, ``alarm`` (time s, altitude m, x m past the
        threshold), ``ground_contact`` (:func:`windshear.guidance.touchdown.ground_contact`, or
        None), ``outcome`` and ``h_min_m`` of the strategy, and ``optimal_escape`` (h_min m,
        horizon s, IPOPT status), with the provenance.
    """
    import numpy as np

    from windshear.analyses.rare_events import fly_likeliest_loss
    from windshear.guidance.touchdown import ground_contact
    from windshear.study.fingerprint import provenance

    loss = result.likeliest_loss()
    run = fly_likeliest_loss(result.config, result["strategy"], result.commanded_altitude_m, loss)
    h = run.history
    alarm = int(np.flatnonzero(np.asarray(h["escaped"]) > 0.5)[0])
    states = [h[n][-1] for n in ("u_m_s", "v_m_s", "w_m_s", "p_rad_s", "q_rad_s", "r_rad_s",
                                 "phi_rad", "theta_rad", "psi_rad", "x_m", "y_m", "h_m",
                                 "thrust_n")]
    contact = ground_contact(states, result.config.settings) if h["h_m"][-1] <= 0.0 else None
    escape = result.likeliest_loss_escape(intervals)
    return {**provenance(configuration=result.config.raw), "strategy": result["strategy"],
            "h_c_m": result["h_c_m"], "microburst": loss["microburst"],
            "distance": loss["distance"],
            "alarm": {"time_s": float(h["time_s"][alarm]), "h_m": float(h["h_m"][alarm]),
                      "x_m": float(h["x_m"][alarm])},
            "ground_contact": contact, "outcome": run.summary["outcome"],
            "h_min_m": run.summary["h_min_m"],
            "optimal_escape": {"h_min_m": escape["h_min_opt_m"],
                               "horizon_s": escape["horizon_s"], "status": escape["status"],
                               "intervals": intervals}}


def loss_importance(loss: dict, pilot_on: bool) -> dict:
    """The importance factors of the likeliest loss: the squared direction cosines of its point
    in the standard space, FORM's importance factors were it the design point.

    Without the pilot the five pilot coordinates change no run (the controller flies alone), so
    the loss moved onto ``z_pilot = 0`` is lost too: only the microburst's coordinates count,
    and the distance over them is a tighter bound on the reliability index.

    Parameters
    ----------
    loss : dict
        ``rare.json``'s ``likeliest_loss`` (its ``z``: the microburst's five coordinates, then
        the pilot's five in Table 1's order).
    pilot_on : bool
        Whether the estimate flew the pilot model.

    Returns
    -------
    dict
        ``factors`` (coordinate name to its share of the squared distance, summing to 1),
        ``distance`` (over the coordinates that count) and ``bound`` (Phi(-distance), the
        first-order probability at that distance).
    """
    import numpy as np
    from scipy import stats

    from windshear.guidance.pilot import TABLE_1
    from windshear.symbolic.microburst import PARAMETER_NAMES

    z = np.asarray(loss["z"], dtype=float)
    names = list(PARAMETER_NAMES) + list(TABLE_1)
    if not pilot_on:
        z, names = z[:len(PARAMETER_NAMES)], names[:len(PARAMETER_NAMES)]
    distance = float(np.sqrt(z @ z))
    return {"factors": {name: float(v * v / distance**2) for name, v in zip(names, z)},
            "distance": distance, "bound": float(stats.norm.sf(distance))}
