"""Run a Monte Carlo study: every case over every sample, chunk by chunk (or, asked for a
precision, stage by stage until it is reached: :mod:`windshear.montecarlo.precision`).

Each finished (chunk, case) block is written atomically to ``DIR/chunks/`` as it completes, so
an interrupted run loses nothing already computed; ``resume=True`` computes only the missing
blocks. At the end the blocks are merged into ``DIR/samples.csv`` (sorted by case and sample,
so the table is identical whatever the chunking or threads) and ``DIR/metadata.json`` records
the configuration, seed, versions, backend and timings.
"""

from __future__ import annotations

import functools
import math
import time
from dataclasses import dataclass
from pathlib import Path

import windshear
from windshear.guidance.run_setup import check_still_air_approach
from windshear.montecarlo.chunk_files import chunk_problem, read_chunk, write_chunk
from windshear.montecarlo.chunks import ChunkTask, compute_chunk, process_runner
from windshear.montecarlo.columnar import PARQUET_FILE, write_parquet
from windshear.montecarlo.precision import PrecisionTarget, half_width, stein_scramblings, unmet_cases
from windshear.montecarlo.report import streamed_case_summaries
from windshear.montecarlo.results import read_samples
from windshear.study.config import StudyConfig
from windshear.study.executors import LocalExecutor
from windshear.study.fingerprint import provenance
from windshear.study.folder_lock import folder_lock
from windshear.study.interrupt import deferred_interrupt
from windshear.study.owned_files import claim_role, owned_writer, refuse_foreign, write_owned_json
from windshear.study.plan import PLAN_FILE, StudyFolderError, claim_folder
from windshear.study.progress import Progress
from windshear.study.table_records import TABLE_FILES, file_record, verified_study

__all__ = [
    "case_key",
    "StudyIncomplete",
    "plan_tasks",
    "chunk_path",
    "run_study",
    "run_design_study",
    "run_precision_study",
    "StageOptions",
    "merge_chunks",
    "load_study",
]


def case_key(strategy, h_c, pilot_on) -> str:
    """Name of a case in plans and chunk files, e.g. ``altitude_hc30_pilot``.

    Parameters
    ----------
    strategy : EscapeStrategy
        Escape strategy.
    h_c : float
        Commanded altitude, m (NaN for pitch guidance).
    pilot_on : bool
        Whether the pilot flies.

    Returns
    -------
    str
        The case's name.
    """
    altitude = "na" if math.isnan(h_c) else f"{h_c:g}"
    return f"{strategy.label}_hc{altitude}_{'pilot' if pilot_on else 'nopilot'}"


class StudyIncomplete(RuntimeError):
    """Some chunks kept failing after their retries; everything else is on disk.

    ``failures`` is a list of {"samples": "a-b", "error": text}.

    Parameters
    ----------
    out_dir : str or pathlib.Path
        The study folder.
    failures : list of dict
        The failed chunks.
    """

    def __init__(self, out_dir, failures):
        self.failures = failures
        super().__init__(f"{len(failures)} chunk(s) failed after retries (first: "
                         f"{failures[0]['samples']}: {failures[0]['error'].strip().splitlines()[-1]}); "
                         f"the others are kept in {out_dir}/chunks and listed in metadata.json. "
                         f"Run again with --resume to retry only the missing chunks.")


def plan_tasks(config: StudyConfig, chunks_dir: Path, chunk_size: int, backend: str,
               threads: int, resume: bool, invalid: list | None = None, design=None) -> list:
    """One task per block of samples, holding only the cases whose chunk is not computed and
    intact (:func:`windshear.montecarlo.chunk_files.chunk_problem`). A chunk file that exists
    but fails its check is recomputed and listed in ``invalid`` (file name, problem).

    Parameters
    ----------
    config : StudyConfig
        The study.
    chunks_dir : pathlib.Path
        Its chunk folder.
    chunk_size : int
        Samples per task.
    backend : str
        ``"c"`` or ``"vm"``.
    threads : int
        Threads of the CasADi map.
    resume : bool
        Keep intact chunks.
    invalid : list, optional
        Receives the chunks that failed their check.
    design : windshear.analyses.sensitivity_design.SensitivityDesign, optional
        The rows of a sensitivity study (``config.samples`` of them), instead of random samples.

    Returns
    -------
    list of ChunkTask
        The work still to do.
    """
    tasks = []
    for start in range(0, config.samples, chunk_size):
        stop = min(start + chunk_size, config.samples)
        cases = []
        for case in config.cases():
            path = chunk_path(chunks_dir, start, case)
            problem = chunk_problem(path, stop - start) if resume else "missing"
            if problem is None:
                continue
            if problem != "missing" and invalid is not None:
                invalid.append({"chunk": path.name, "problem": problem})
            cases.append(case)
        if cases:
            tasks.append(ChunkTask(config, start, stop, tuple(cases), backend, threads, design))
    return tasks


def chunk_path(chunks_dir: Path, start: int, case) -> Path:
    """The file of one case's chunk starting at sample ``start``.

    Parameters
    ----------
    chunks_dir : pathlib.Path
        The chunk folder.
    start : int
        First sample of the chunk.
    case : tuple
        (strategy, h_c, pilot_on).

    Returns
    -------
    pathlib.Path
        The chunk file.
    """
    return chunks_dir / f"chunk{start:08d}_{case_key(*case)}.csv"


def run_study(config: StudyConfig, out_dir, threads: int = 1, chunk_size: int = 100,
              backend: str = "auto", resume: bool = False, progress: bool = True,
              executor=None) -> dict:
    """Run the study's samples and write its files; returns the metadata dictionary.

    ``executor`` runs the chunk tasks (default: :class:`LocalExecutor`, in this process; a
    :class:`windshear.study.executors.DaskExecutor` sends them to a cluster). Each finished
    chunk is written atomically as it arrives. Raises :class:`StudyIncomplete` if some chunks
    failed after their retries, KeyboardInterrupt on Ctrl-C (finished chunks are kept).
    :func:`run_design_study` runs a sensitivity design's rows instead, and
    :func:`run_precision_study` stops at a precision.

    Parameters
    ----------
    config : StudyConfig
        The study.
    out_dir : str or pathlib.Path
        The study folder.
    threads : int
        Threads of the CasADi map in each process.
    chunk_size : int
        Samples per task.
    backend : str
        ``"auto"``, ``"c"`` or ``"vm"`` (:data:`windshear.base.backends.BACKENDS`).
    resume : bool
        Continue an interrupted study of the same plan.
    progress : bool
        Show progress on stderr.
    executor : LocalExecutor or DaskExecutor, optional
        Where the tasks run.

    Returns
    -------
    dict
        The study's metadata (also written to ``out_dir/metadata.json``).
    """
    return _run(config, out_dir, threads, chunk_size, backend, resume, progress, executor)


def run_design_study(config: StudyConfig, design, out_dir, **options) -> dict:
    """Run the rows of a sensitivity design (its ``rows`` replace ``config.samples``) instead of
    random samples; the design is recorded in the plan and the metadata.

    Parameters
    ----------
    config : StudyConfig
        The study whose cases every row flies.
    design : windshear.analyses.sensitivity_design.SensitivityDesign
        The rows.
    out_dir : str or pathlib.Path
        The study folder.
    **options
        As in :func:`run_study` (threads, chunk_size, backend, resume, progress, executor).

    Returns
    -------
    dict
        The study's metadata, with its ``design``.
    """
    return _run(config, out_dir, design=design, **options)


def run_precision_study(config: StudyConfig, target: PrecisionTarget, out_dir, **options) -> dict:
    """Add samples stage by stage until every case meets ``target``
    (:mod:`windshear.montecarlo.precision`): ``config.samples`` is the cap, and the metadata's
    ``samples`` the count the study stopped at.

    Parameters
    ----------
    config : StudyConfig
        The study (its samples: the most it may fly).
    target : PrecisionTarget
        The precision asked for.
    out_dir : str or pathlib.Path
        The study folder.
    **options
        As in :func:`run_study`.

    Returns
    -------
    dict
        The study's metadata, with its ``target`` (stages, met).
    """
    return _run(config, out_dir, target=target, **options)


def _run(config: StudyConfig, out_dir, *args, **kwargs) -> dict:
    """The three kinds of study, run alike (:func:`run_study`), one writer at a time."""
    with folder_lock(out_dir):
        return _run_in_folder(config, out_dir, *args, **kwargs)


def _run_in_folder(config: StudyConfig, out_dir, threads: int = 1, chunk_size: int = 100,
                   backend: str = "auto", resume: bool = False, progress: bool = True,
                   executor=None, design=None, target: PrecisionTarget | None = None) -> dict:
    """:func:`_run` with the folder's lock held."""
    config = _checked(config, design, target)
    check_still_air_approach(config.airframe, config.settings)
    out_dir = Path(out_dir)
    started = time.perf_counter()
    executor = executor if executor is not None else LocalExecutor()
    # decide the backend here, once, so every worker computes with the same one; this process's
    # runner is cached, so in-process chunks reuse it instead of loading the library again
    _, backend = process_runner(config.airframe, config.settings, backend, threads,
                                config.strategies)
    build_s = time.perf_counter() - started
    plan = {"windshear_version": windshear.__version__, "seed": config.seed,
            "samples": config.samples, "chunk_size": chunk_size, "backend": backend,
            "configuration": config.raw, "settings": config.settings.as_dict(),
            "cases": [case_key(*case) for case in config.cases()],
            **config.model_records(),
            **({"design": design.plan()} if design is not None else {}),
            **({"target": target.as_dict()} if target is not None else {})}
    _claim(out_dir, plan, resume)
    compute_started = time.perf_counter()
    stages = _run_stages(config, out_dir, StageOptions(chunk_size, backend, threads, resume,
                                                       progress, executor, design, target))
    config = _at_size(config, stages["samples"])
    metadata = {
        **provenance(seed=config.seed, configuration=config.raw), "samples": config.samples,
        "threads": threads,
        "chunk_size": chunk_size, "backend": backend, "executor": executor.name,
        "retries": executor.retries, "retried_tasks": executor.retried,
        "failed_chunks": stages["failures"], "recomputed_chunks": stages["invalid"],
        "configuration": config.raw, "settings": config.settings.as_dict(),
        "cases": len(config.cases()), **config.model_records(),
        "timings_s": {"build": build_s, "compute": time.perf_counter() - compute_started,
                      "total": time.perf_counter() - started},
        "common_random_numbers": True,
        "sampling": {"method": config.sampling, "scramblings": config.scramblings,
                     "points_per_scrambling": config.points_per_scrambling},
        "estimator": (f"{design.plan()['method']} sensitivity design ({design.rows} rows, "
                      f"not a Monte Carlo sample)" if design is not None else
                      "plain Monte Carlo" if config.sampling == "mc" else
                      f"randomised QMC, {config.scramblings} scramblings of "
                      f"{config.points_per_scrambling} Sobol' points"),
        **({"design": design.plan()} if design is not None else {}),
        **({"target": {**target.as_dict(), "cap": stages["cap"], "stages": stages["stages"],
                       "met": stages["met"],
                       **({"rule": stages["rule"]} if "rule" in stages else {})}}
           if target is not None else {}),
    }
    return _finalise(out_dir, config, chunk_size, metadata, stages)


def _checked(config: StudyConfig, design, target) -> StudyConfig:
    """The study to run (a design's rows as its samples), or ValueError for a combination that
    cannot run."""
    if design is not None and target is not None:
        raise ValueError("a sensitivity design has a fixed number of rows: no precision target")
    if design is not None:
        return config.replace(samples=design.rows)
    if config.uncertain:
        raise ValueError("the configuration declares uncertain model parameters ([uncertain]); "
                         "they are factors of 'windshear mc sensitivity', which 'mc run' does "
                         "not sample: remove [uncertain] to run the Monte Carlo study")
    return config


def _claim(out_dir: Path, plan: dict, resume: bool) -> None:
    """Claim the study folder for this plan, before any run: never a file of the folder this
    study did not write, nor the results of another study whose plan (and chunks) are gone."""
    chunks_dir = out_dir / "chunks"
    refuse_foreign(out_dir / name for name in ("samples.csv", PARQUET_FILE, "metadata.json"))
    finished = [name for name in ("samples.csv", "metadata.json") if (out_dir / name).exists()]
    if finished and not (chunks_dir / PLAN_FILE).exists():
        raise StudyFolderError(
            f"{out_dir} already holds {' and '.join(finished)} of a study this one did not write "
            f"(no {chunks_dir / PLAN_FILE}); choose another output folder")
    claim_role(out_dir, "sensitivity" if "design" in plan else "study")
    claim_folder(chunks_dir, plan, resume)


@dataclass(frozen=True)
class StageOptions:
    """How :func:`run_study` computes: its arguments other than the study and the folder.

    Parameters
    ----------
    chunk_size, backend, threads, resume, progress, executor, design, target
        As in :func:`run_study` (``backend`` the one decided, "c" or "vm").
    """

    chunk_size: int
    backend: str
    threads: int
    resume: bool
    progress: bool
    executor: object
    design: object
    target: PrecisionTarget | None


def _run_stages(config: StudyConfig, out_dir: Path, options: StageOptions) -> dict:
    """Compute the study's chunks, in one stage or, toward a precision target, stage by stage.

    Returns the samples reached, the failed and recomputed chunks, the stages' precision and,
    when a target merged its last stage, the merged run count ("merged", else None).
    """
    target = options.target
    if target is not None and config.sampling == "rqmc":
        return _run_stein_stages(config, out_dir, options)
    sizes = ([config.samples] if target is None
             else target.stages(config.samples, options.chunk_size))
    invalid, stages, merged, failures, samples = [], [], None, [], sizes[0]
    for k, samples in enumerate(sizes):
        failures, merged, summaries = _fly_stage(config, out_dir, options, samples, k, invalid)
        if failures or target is None:
            break
        unmet = unmet_cases(summaries, target)
        stages.append({"samples": samples, "unmet_cases": len(unmet),
                       "widest_half_width": max(half_width(c) for c in summaries)})
        if not unmet:
            break
    return {"samples": samples, "failures": failures, "invalid": invalid, "stages": stages,
            "merged": merged, "cap": sizes[-1],
            "met": bool(stages) and stages[-1]["unmet_cases"] == 0}


def _run_stein_stages(config: StudyConfig, out_dir: Path, options: StageOptions) -> dict:
    """Toward a precision target under RQMC: Stein's two stages
    (:mod:`windshear.montecarlo.precision`), the second one's scramblings decided by the first's
    spread alone."""
    target, points, invalid = options.target, config.points_per_scrambling, []
    samples = target.rqmc_first_stage(config.samples, options.chunk_size, points)
    failures, merged, summaries = _fly_stage(config, out_dir, options, samples, 0, invalid)
    stages, needed, met = [], None, False
    if not failures:
        first = samples // points
        # Stein's guarantee, |p - P(crash)| <= H, holds when the first stage's demand fits
        met = stein_scramblings(summaries, target, first, math.inf) <= config.scramblings
        needed = stein_scramblings(summaries, target, first, config.scramblings)
        stages.append({"samples": samples, "scramblings": first,
                       "widest_half_width": max(half_width(c) for c in summaries),
                       "scramblings_needed": needed})
        if needed > first:
            samples = needed * points
            failures, merged, summaries = _fly_stage(config, out_dir, options, samples, 1,
                                                     invalid)
            if not failures:
                stages.append({"samples": samples, "scramblings": needed,
                               "widest_half_width": max(half_width(c) for c in summaries)})
    return {"samples": samples, "failures": failures, "invalid": invalid, "stages": stages,
            "merged": merged, "cap": config.samples, "met": met and not failures,
            "rule": "Stein's two-stage procedure over scramblings (windshear.montecarlo.precision)"}


def _at_size(config: StudyConfig, samples: int) -> StudyConfig:
    """The study cut to its first ``samples`` (an RQMC study keeps its points per scrambling)."""
    if config.sampling == "rqmc":
        return config.replace(samples=samples, scramblings=samples // config.points_per_scrambling)
    return config.replace(samples=samples)


def _fly_stage(config: StudyConfig, out_dir: Path, options: StageOptions, samples: int, k: int,
               invalid: list) -> tuple:
    """Fly the chunks of the first ``samples``; (failures, merged runs, case summaries), the last
    two None without a target or after a failure."""
    chunks_dir = out_dir / "chunks"
    stage = _at_size(config, samples)
    tasks = plan_tasks(stage, chunks_dir, options.chunk_size, options.backend, options.threads,
                       options.resume or k > 0, invalid, options.design)
    failures = _compute(tasks, options.executor, chunks_dir, options.progress)
    if failures or options.target is None:
        return failures, None, None
    # the precision reached after this stage, from the samples so far (index-keyed, so they are
    # the first N of the study whatever the chunking)
    merged = merge_chunks(chunks_dir, config.cases(), samples, options.chunk_size)
    summaries = streamed_case_summaries(out_dir / "samples.csv", options.target.confidence,
                                        points_per_scrambling=stage.points_per_scrambling)
    return failures, merged, summaries


def _finalise(out_dir: Path, config: StudyConfig, chunk_size: int, metadata: dict,
              stages: dict) -> dict:
    """Merge the chunks into the study's tables and write its metadata (marked incomplete, and
    StudyIncomplete raised, if some chunks failed)."""
    if stages["failures"]:
        write_owned_json(out_dir / "metadata.json", {**metadata, "complete": False})
        raise StudyIncomplete(out_dir, stages["failures"])
    # a precision target merged its last stage already
    merged = stages["merged"]
    metadata["runs"] = merged if merged is not None else merge_chunks(
        out_dir / "chunks", config.cases(), config.samples, chunk_size)
    metadata["complete"] = True
    metadata["files"] = {"samples.csv": "per-run table (CSV export)",
                         PARQUET_FILE: "the same runs, typed, one row group per case"}
    write_parquet(out_dir / "samples.csv", metadata)
    # every reader checks the tables against these records (windshear.study.table_records)
    metadata["tables"] = {name: file_record(out_dir / name, metadata["runs"])
                          for name in TABLE_FILES}
    write_owned_json(out_dir / "metadata.json", metadata)
    return metadata


def _compute(tasks: list, executor, chunks_dir: Path, progress: bool) -> list:
    """Run the tasks, writing each finished chunk; the failed ones, as {"samples", "error"}."""
    bar = Progress(sum(t.runs for t in tasks), progress)
    failures = []
    # in this process each finished case advances the bar; a cluster reports whole chunks
    in_process = isinstance(executor, LocalExecutor)
    counted = {"runs": 0}
    finished = 0

    def case_done(runs):
        counted["runs"] += runs
        bar.advance(runs)

    work = functools.partial(compute_chunk, on_case=case_done) if in_process else compute_chunk
    with bar, deferred_interrupt() as interrupted:
        for task, texts, error in executor.run(work, tasks):
            if error is not None:
                failures.append({"samples": f"{task.start}-{task.stop - 1}", "error": error})
            else:
                for k, case in enumerate(task.cases):
                    write_chunk(chunk_path(chunks_dir, task.start, case), texts[k],
                                task.stop - task.start)
            # the rest of the task's runs (all of them from a cluster, or a failed attempt's)
            finished += 1
            bar.advance(max(0, task.runs - counted["runs"]), f"{finished}/{len(tasks)} chunks done")
            counted["runs"] = 0
            if interrupted():
                raise KeyboardInterrupt("interrupted")
    return failures


def merge_chunks(chunks_dir: Path, cases, samples: int, chunk_size: int) -> int:
    """Merge the planned chunk files into samples.csv, ordered by case then sample.

    Every planned chunk must be present and verify; otherwise nothing is merged
    (:class:`StudyFolderError` names the chunk), so samples.csv never holds a partial study.

    Parameters
    ----------
    chunks_dir : pathlib.Path
        The chunk folder.
    cases : list
        The planned cases.
    samples : int
        Samples of the study.
    chunk_size : int
        Samples per chunk.

    Returns
    -------
    int
        The runs merged.
    """
    runs, header = 0, None
    with owned_writer(chunks_dir.parent / "samples.csv") as out:
        # chunk after chunk, never the whole table in memory; chunks of a case are visited in
        # sample order and hold their rows in sample order, so the file is sorted as it is written
        for case in cases:
            for start in range(0, samples, chunk_size):
                path = chunk_path(chunks_dir, start, case)
                text, problem = read_chunk(path, min(start + chunk_size, samples) - start)
                if problem is not None:
                    raise StudyFolderError(f"chunk {path} is not usable ({problem}); run again "
                                           f"with --resume to recompute it")
                first_line, _, rows = text.partition("\n")
                if header is None:
                    header = first_line
                    out.write(header + "\n")
                elif first_line != header:
                    raise StudyFolderError(f"chunk {path} has other columns than the study's")
                out.write(rows)
                runs += rows.count("\n")
        if runs != samples * len(cases):
            raise StudyFolderError(f"{chunks_dir} holds {runs} runs where "
                                   f"{samples * len(cases)} were planned")
    return runs


def load_study(out_dir) -> tuple[dict, dict]:
    """The per-run table and the metadata of a finished study folder.

    Parameters
    ----------
    out_dir : str or pathlib.Path
        The study folder.

    Returns
    -------
    (dict, dict)
        Columns of samples.csv (:func:`windshear.montecarlo.results.read_samples`) and
        metadata.json.
    """
    out_dir = Path(out_dir)
    metadata = verified_study(out_dir, ("samples.csv",))
    return read_samples(out_dir / "samples.csv"), metadata
