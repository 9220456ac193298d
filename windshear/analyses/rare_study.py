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

__all__ = ["RareResult", "run_rare"]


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

    def __init__(self, content: dict, config: StudyConfig | None = None, folder=None):
        super().__init__(content, folder)
        self.config = config

    def plot(self, name: str | None = None):
        """The likeliest loss met, flown again.

        Parameters
        ----------
        name : str, optional
            Not used: the result has this one figure.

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

        loss = self.get("likeliest_loss")
        if self.config is None or self.get("pilot") or not loss:
            raise ValueError("rare result: the likeliest loss is drawn without the pilot, for a "
                             "result that met one, given its configuration")
        return fly_likeliest_loss(self.config, self["strategy"], self["h_c_m"] or 0.0,
                                  loss).plot()


def _kept(out, plan: dict, resume: bool) -> tuple:
    """The repetitions an earlier run kept in ``out`` (``resume``), its folder claimed."""
    from windshear.study.owned_files import claim_role, refuse_foreign

    if out is None:
        if resume:
            raise ValueError("resume needs a folder: the one whose repetitions it continues")
        return [], []
    refuse_foreign([Path(out) / RESULT_FILE])
    claim_role(out, "rare")
    return kept_repetitions(out, plan, resume)


def _status(options: RunOptions, repeat: int, samples_per_level: int):
    from windshear.study.progress import StatusLine

    status = StatusLine(enabled=options.progress)

    def progress(repetition, runs):
        # the number of levels is not known in advance: runs so far, per repetition
        levels = runs // samples_per_level
        status.update(f"windshear mc rare: repetition {repetition + 1}/{repeat}: {runs} runs "
                      f"({levels} levels)", key=(repetition, levels))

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
