"""The hold-gain identification run as an analysis (issue 35's protocol):
:func:`run_calibration` flies every (seed, candidate) task of a study configuration and returns a
:class:`CalibrationResult` that writes ``calibration.json`` and ``hold_gain_posterior.png``.

The statistics and the identification are :mod:`windshear.analyses.calibration`'s; this module
cuts the work into self-contained tasks (:class:`CalibrationTask`, which a Dask worker runs),
keeps each as it finishes (:mod:`windshear.analyses.calibration_tasks`, so ``--resume`` flies only
the rest) and assembles the result. The configuration gives the distributions of the microbursts
and pilots, the models and the airframe; each seed's samples are its own (``samples`` and
``seed`` replaced), and the hold gains are the reference gains times each candidate's scales.
"""

from __future__ import annotations

import sys
from dataclasses import dataclass

from windshear.analyses.calibration import (
    REFERENCE_GAINS,
    Candidate,
    candidate_statistics,
    fig11_noise_seeds,
    fig11_samples,
    gain_free_targets,
    grid,
    identify,
    reference_settings,
)
from windshear.analyses.calibration_figures import draw_gain_posterior
from windshear.analyses.calibration_tasks import DEFAULT_GRID, DEFAULT_SEEDS
from windshear.analyses.hold_gain_likelihood import pool
from windshear.study.analysis_result import AnalysisResult
from windshear.study.config import StudyConfig
from windshear.study.run_options import RunOptions
from windshear.study.sampling import draw_sample

__all__ = [
    "CalibrationTask",
    "CalibrationResult",
    "task_config",
    "run_task",
    "run_calibration",
]

@dataclass(frozen=True)
class CalibrationTask:
    """One piece of the identification: a candidate's statistics on one seed's samples, or (with
    ``candidate`` None) that seed's gain-free Fig. 6 values. Self-contained, so a Dask worker can
    run it (:func:`run_task`).

    Parameters
    ----------
    config : StudyConfig
        The study whose distributions, models and airframe are flown.
    seed : int
        The master seed of the samples.
    samples : int
        Samples per case.
    candidate : Candidate or None
        The gain scales, or None for the gain-free targets.
    noise_seeds : int
        Noise seeds per Fig. 11 encounter.
    backend : str
        ``"auto"``, ``"c"`` or ``"vm"``.
    threads : int
        Threads of the CasADi map.
    """
    config: StudyConfig
    seed: int
    samples: int
    candidate: Candidate | None
    noise_seeds: int
    backend: str = "auto"
    threads: int = 1


def task_config(task: CalibrationTask) -> StudyConfig:
    """The study configuration of a task: its seed and samples, the reference hold gains.

    Parameters
    ----------
    task : CalibrationTask
        The task.

    Returns
    -------
    StudyConfig
        The task's study.
    """
    config = task.config.with_overrides(samples=task.samples, seed=task.seed)
    return config.replace(settings=reference_settings(config.settings))


def run_task(task: CalibrationTask) -> dict:
    """Fly one task (in this process or on a worker) and return its statistics.

    Parameters
    ----------
    task : CalibrationTask
        The task.

    Returns
    -------
    dict
        The task's statistics.
    """
    from windshear.montecarlo.chunks import process_runner, process_shared_approach

    config = task_config(task)
    runner, backend = process_runner(config.airframe, config.settings, task.backend, task.threads)
    shared = process_shared_approach(config.airframe, config.settings, backend)
    samples = [draw_sample(config, i) for i in range(config.samples)]
    trims = runner.prepare(samples)
    if task.candidate is None:
        return gain_free_targets(runner, shared, samples, trims)
    fig11 = fig11_samples(fig11_noise_seeds(config.seed, task.noise_seeds),
                          config.settings.noise_samples, config.settings.turbulence)
    scale = (task.candidate.scale_pi, task.candidate.scale_d)
    return candidate_statistics(runner, shared, scale, samples, trims, fig11,
                                runner.prepare(fig11))


def _run_tasks(tasks: list, executor, progress, kept=None) -> dict:
    """Each task's statistics: read back from ``kept`` (a :class:`TaskFolder`) where finished
    before, flown otherwise and written there as each finishes."""
    results, failed, missing = {}, [], []
    for task in tasks:
        stored = kept.load(task) if kept is not None else None
        if stored is None:
            missing.append(task)
            continue
        results[(task.seed, task.candidate)] = stored
        progress(task)
    for task, result, error in executor.run(run_task, missing) if missing else ():
        if error is not None:
            failed.append(f"seed {task.seed}, {task.candidate}: {error.strip().splitlines()[-1]}")
            continue
        if kept is not None:
            kept.save(task, result)
        results[(task.seed, task.candidate)] = result
        progress(task)
    if failed:
        raise RuntimeError("calibration tasks failed after their retries: " + "; ".join(failed))
    return results


def _progress_printer(total: int, shown: bool):
    """One stderr line per finished task (the tasks take minutes each)."""
    done = []

    def progress(task):
        done.append(task)
        if not shown:
            return
        what = "gain-free targets" if task.candidate is None else (
            f"s_pi {task.candidate.scale_pi:5.2f} s_d {task.candidate.scale_d:5.2f}")
        print(f"[{len(done)}/{total}] seed {task.seed}: {what}", file=sys.stderr, flush=True)

    return progress


class CalibrationResult(AnalysisResult):
    """The identification's result (:func:`run_calibration`): ``calibration.json``'s content,
    which draws ``hold_gain_posterior.png``
    (:func:`windshear.analyses.calibration_figures.draw_gain_posterior`).

    Parameters
    ----------
    content : dict
        calibration.json's content.
    folder : str or pathlib.Path, optional
        Where its files are (set by :meth:`write`).
    """

    kind = "calibration"
    json_name = "calibration.json"
    files = ("calibration.json", "hold_gain_posterior.png")

    def _figures(self) -> dict:
        return {"hold_gain_posterior.png": lambda: draw_gain_posterior(self)}


def run_calibration(config: StudyConfig, out=None, *, options: RunOptions | None = None,
                    seeds=DEFAULT_SEEDS, grid_pi=DEFAULT_GRID, grid_d=DEFAULT_GRID,
                    noise_count: int = 20) -> CalibrationResult:
    """The identification of the hold gains on each seed and on all seeds' samples pooled.

    Parameters
    ----------
    config : StudyConfig
        The study: its distributions, models and airframe, and its ``samples`` per case and
        seed (its seed is not used: ``seeds`` are).
    out : str or pathlib.Path, optional
        Folder for calibration.json, hold_gain_posterior.png and ``tasks/`` (each task kept
        as it finishes); without it nothing is written.
    options : RunOptions, optional
        Backend, threads, workers, progress; ``resume`` reads back the tasks kept in ``out``.
    seeds : sequence of int
        Independent master seeds (distinct).
    grid_pi, grid_d : sequence of float
        The scales of K_ph and K_ih, and of K_dh (:func:`windshear.analyses.calibration.grid`).
    noise_count : int
        Noise realisations of each Fig. 11 encounter per seed.

    Returns
    -------
    CalibrationResult
        ``per_seed`` and ``pooled`` identifications, the seeds, samples, noise seeds, reference
        gains, the hold loop's margins along the gain scale, the settings and the provenance.
    """
    from windshear.analyses.calibration_tasks import TaskFolder
    from windshear.guidance.hold_margins import margin_table
    from windshear.study.fingerprint import provenance

    options = options or RunOptions()
    seeds = [int(s) for s in seeds]
    if len(set(seeds)) != len(seeds):
        raise ValueError("seeds: each must differ (they are pooled as independent evidence)")
    candidates = grid(grid_pi, grid_d)
    if out is not None:
        CalibrationResult.claim(out)
    kept = TaskFolder(out, options.resume) if out is not None else None
    tasks = [CalibrationTask(config, seed, config.samples, candidate, noise_count,
                             options.backend, options.threads_per_process)
             for seed in seeds for candidate in [*candidates, None]]
    with options.opened_executor() as executor:
        results = _run_tasks(tasks, executor, _progress_printer(len(tasks), options.progress),
                             kept)
        executor_name = executor.name
    settings = reference_settings(config.settings)
    result = CalibrationResult({
        **_identifications(results, candidates, seeds), "samples_per_seed": config.samples,
        "noise_seeds": noise_count, "reference_gains": REFERENCE_GAINS,
        "grid_pi": sorted({c.scale_pi for c in candidates}),
        "grid_d": sorted({c.scale_d for c in candidates}), "executor": executor_name,
        **provenance(configuration=config.raw), "backend": options.backend,
        "command": "windshear calibrate hold-gains", "settings": settings.as_dict(),
        "airframe": config.airframe.name,
        # the linear reason (docs/calibration.md): margins of the hold loop along the gain scale
        "margins": margin_table(settings, scales=[s for s in sorted(grid_pi) if s in grid_d])})
    if out is not None:
        result.write(out)
    return result


def _identifications(results: dict, candidates: list, seeds: list) -> dict:
    """Each seed's identification and the pooled one, from every task's statistics."""
    per_seed, pooled = [], None
    for seed in seeds:
        statistics = [results[(seed, c)] for c in candidates]
        per_seed.append({"seed": seed, "identification": identify(candidates, statistics),
                         "gain_free_fig6": results[(seed, None)]})
        # the per-case summaries are estimates, not sums: they do not pool
        sums = [{key: value for key, value in s.items() if key != "cases"} for s in statistics]
        pooled = sums if pooled is None else [pool(a, b) for a, b in zip(pooled, sums)]
    return {"per_seed": per_seed, "pooled": identify(candidates, pooled), "seeds": seeds}
