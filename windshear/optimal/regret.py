"""Altitude regret over sampled encounters: how much altitude each strategy gives up against
the optimal escape, for microbursts drawn from the Monte Carlo's distribution (eq. 26, 28).

Encounter i draws its microburst exactly as sample i of a Monte Carlo study with the same
configuration (:func:`windshear.study.sampling.draw_sample`), so the two can be joined on
the sample index. The pilot is the mean pilot of Table 1 with noise seed i; the guidance settings
and the airframe are the configuration's. Each encounter is
written to ``DIR/encounters/NNNNNN.json`` as it finishes (atomically), so an interrupted study
resumes where it stopped; ``regret.csv`` and the figure are rebuilt from those files.
"""

from __future__ import annotations

import functools
import json
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

import windshear
from windshear.base.encounter import DEFAULT_COMMANDED_ALTITUDE_M
from windshear.guidance.settings import GuidanceSettings
from windshear.guidance.strategies import PAPER_STRATEGIES
from windshear.optimal.problem import SolverFailure
from windshear.optimal.strategy_benchmark import (
    STRATEGY_NAMES,
    NoEscape,
    benchmark_escape_problem,
    escape_benchmark,
)
from windshear.study.analysis_result import AnalysisResult
from windshear.study.config import StudyConfig
from windshear.study.files import atomic_write_text, csv_text
from windshear.study.fingerprint import provenance
from windshear.study.folder_lock import folder_lock
from windshear.study.interrupt import deferred_interrupt
from windshear.study.plan import claim_folder, read_json_object
from windshear.study.progress import Progress
from windshear.study.run_options import RunOptions
from windshear.study.sampling import draw_sample
from windshear.symbolic.microburst import PARAMETER_NAMES
from windshear.symbolic.trim import TrimError

__all__ = [
    "STRATEGY_QUANTITIES",
    "regret_columns",
    "REGRET_COLUMNS",
    "encounter_row",
    "strategy_regrets",
    "EncounterTask",
    "process_escape_problem",
    "solve_encounter",
    "RegretIncomplete",
    "RegretResult",
    "run_regret_study",
    "regret_summary",
    "draw_regret",
]

STRATEGY_QUANTITIES = ("h_min_m", "h_min_mean_pilot_m", "regret_m", "regret_mean_pilot_m",
                       "status", "status_mean_pilot")
"""What regret.csv holds of each strategy, as columns ``STRATEGY_QUANTITY``."""


def regret_columns(names=STRATEGY_NAMES) -> tuple:
    """Columns of regret.csv for the strategies ``names``; a strategy's regret counts only when
    its run's status is "ok".

    Parameters
    ----------
    names : sequence of str
        The strategies' names, in the study's order.

    Returns
    -------
    tuple of str
        The columns.
    """
    return (("sample", *PARAMETER_NAMES, "status", "h_min_opt_m", "iterations", "solve_time_s")
            + tuple(f"{s}_{q}" for s in names for q in STRATEGY_QUANTITIES))


REGRET_COLUMNS = regret_columns()
"""Columns of regret.csv for the paper's three strategies."""


def encounter_row(index: int, microburst, h_c: float, intervals: int,
                  escape_problem=None, settings=None, airframe=None,
                  strategies=PAPER_STRATEGIES) -> dict:
    """One encounter's row; status "ok", "no_alarm", "no_trim" or "solver_failed: <IPOPT status>".

    Parameters
    ----------
    index : int
        Sample index.
    microburst : sequence of 5 float
        [f_r, f_h, D_m, x_c_m, y_c_m].
    h_c : float
        Commanded altitude, m.
    intervals : int
        Shooting intervals.
    escape_problem : EscapeProblem, optional
        A built NLP to reuse (built if None).
    settings : GuidanceSettings, optional
        Guidance settings of the strategies and the optimum (default: the documented defaults).
    airframe : windshear.symbolic.airframe.Airframe, optional
        Default: the 747-100 data.
    strategies : sequence of EscapeStrategy
        The strategies compared with the optimum (default the paper's three).

    Returns
    -------
    dict
        The row (:func:`regret_columns`).
    """
    row = {"sample": index, **dict(zip(PARAMETER_NAMES, (float(v) for v in microburst)))}
    blank = {c: (None if c.endswith(("status", "status_mean_pilot")) else math.nan)
             for c in regret_columns([s.label for s in strategies]) if c not in row}
    try:
        result = escape_benchmark(microburst, h_c=h_c, intervals=intervals, settings=settings,
                                  airframe=airframe, pilot_seed=index,
                                  escape_problem=escape_problem, strategies=strategies)
    except NoEscape:
        return {**blank, **row, "status": "no_alarm"}
    except TrimError:
        return {**blank, **row, "status": "no_trim"}
    except SolverFailure as failure:
        return {**blank, **row, "status": f"solver_failed: {failure.status}",
                "iterations": failure.iterations, "solve_time_s": failure.solve_time_s}
    row.update({"status": "ok", "h_min_opt_m": result["h_min_opt_m"],
                "iterations": result["iterations"], "solve_time_s": result["solve_time_s"]})
    for name, entry in result["strategies"].items():
        for q in STRATEGY_QUANTITIES:
            row[f"{name}_{q}"] = entry[q]
    return row


def strategy_regrets(rows: list[dict], name: str, label: str) -> np.ndarray:
    """Regrets of one strategy ("regret_m" or "regret_mean_pilot_m") over the solved encounters
    whose strategy run ended with status "ok" (finite numerics; a lost aircraft counts, with the
    whole optimum as its regret).

    Parameters
    ----------
    rows : list of dict
        Encounter rows.
    name : str
        Strategy name.
    label : str
        "regret_m" or "regret_mean_pilot_m".

    Returns
    -------
    numpy.ndarray
        Regrets, m.
    """
    status = "status_mean_pilot" if "pilot" in label else "status"
    values = [r[f"{name}_{label}"] for r in rows
              if r["status"] == "ok" and r.get(f"{name}_{status}") == "ok"]
    values = np.array(values, dtype=float)
    return values[np.isfinite(values)]


@dataclass(frozen=True)
class EncounterTask:
    """One encounter of a regret study, everything that decides its numbers.

    Parameters
    ----------
    config : StudyConfig
        Microburst distributions and seed (encounter i is sample i of the study).
    index : int
        Encounter (sample) index.
    h_c : float
        Commanded altitude of dive and altitude guidance, m.
    intervals : int
        Shooting intervals of the optimum.
    """

    config: StudyConfig
    index: int
    h_c: float
    intervals: int


@functools.lru_cache(maxsize=2)
def process_escape_problem(intervals: int, settings: GuidanceSettings, airframe):
    """This process's escape NLP, built at its first encounter and reused.

    Parameters
    ----------
    intervals : int
        Shooting intervals.
    settings : GuidanceSettings
        The study's guidance settings (lateral loops, stall-prevention alpha).
    airframe : windshear.symbolic.airframe.Airframe
        The study's airframe.
    """
    return benchmark_escape_problem(intervals, settings, airframe)


def solve_encounter(task: EncounterTask) -> dict:
    """The row of one encounter (:func:`encounter_row`), in whatever process runs it.

    Parameters
    ----------
    task : EncounterTask
        The encounter.

    Returns
    -------
    dict
        The row.
    """
    config = task.config
    microburst = draw_sample(config, task.index)["microburst"]
    problem = process_escape_problem(task.intervals, config.settings, config.airframe)
    return encounter_row(task.index, microburst, task.h_c, task.intervals, problem,
                         config.settings, config.airframe, config.strategies)


class RegretIncomplete(RuntimeError):
    """Some encounters raised (not a solver failure, which is a row): the rest are on disk."""


class RegretResult(AnalysisResult):
    """A regret study's result (:func:`run_regret_study`): ``metadata.json``'s content (the
    provenance and the ``summary``), with the table's rows, which writes ``regret.csv`` and
    draws ``regret.png`` (:func:`draw_regret`).

    Parameters
    ----------
    content : dict
        metadata.json's content.
    rows : list of dict
        The encounters' rows, in encounter order (regret.csv).
    names : sequence of str
        The strategies' labels (the table's column groups).
    folder : str or pathlib.Path, optional
        Where its files are.
    """

    kind = "regret"
    json_name = "metadata.json"
    files = ("regret.csv", "metadata.json", "regret.png")
    dpi = 120

    def __init__(self, content: dict, rows: list, names=STRATEGY_NAMES, folder=None):
        super().__init__(content, folder)
        self.rows = rows
        self.names = list(names)

    def _tables(self) -> dict:
        return {"regret.csv": csv_text(self.rows, regret_columns(self.names))}

    def _figures(self) -> dict:
        return {"regret.png": lambda: draw_regret(self.rows, self.names)}


def run_regret_study(config: StudyConfig, out_dir, *, options: RunOptions | None = None,
                     samples: int = 30, h_c: float = DEFAULT_COMMANDED_ALTITUDE_M,
                     intervals: int = 100) -> RegretResult:
    """Solve ``samples`` encounters (skipping those already in ``out_dir``); write the table,
    metadata.json and the figure.

    Encounters are independent, so the options' executor may solve them in parallel (a
    :class:`windshear.study.executors.DaskExecutor` over local processes or a cluster); each
    row is written as it arrives and the table is assembled in encounter order, so the result
    does not depend on where or in which order they were solved.

    Parameters
    ----------
    config : StudyConfig
        Microburst distributions and seed, guidance settings, airframe, strategies.
    out_dir : str or pathlib.Path
        The study folder.
    options : RunOptions, optional
        Workers or scheduler, progress; ``resume`` continues a folder of the same study (the
        finished encounters are kept), without it a folder already used is refused.
    samples : int
        Encounters.
    h_c : float
        Commanded altitude, m.
    intervals : int
        Shooting intervals.

    Raises
    ------
    RegretIncomplete
        If an encounter raised after its retries (the others are kept; rerun with resume).
    KeyboardInterrupt
        On Ctrl-C, after the encounter in hand (the finished ones are kept).

    Returns
    -------
    RegretResult
        metadata.json's content, with the rows in encounter order.
    """
    options = options or RunOptions(retries=0)
    with folder_lock(out_dir), options.opened_executor() as executor:
        return _regret_study_in_folder(config, samples, out_dir, h_c, intervals,
                                       options.progress, executor, options.resume)


def _regret_study_in_folder(config: StudyConfig, samples: int, out_dir, h_c: float,
                            intervals: int, progress: bool, executor, resume: bool):
    """:func:`run_regret_study` with the folder's lock held."""
    out = Path(out_dir)
    RegretResult.claim(out)
    folder = out / "encounters"
    # resuming continues only the same study: same seed, h_c, mesh, version
    claim_folder(folder, {"windshear_version": windshear.__version__, "seed": config.seed,
                          "configuration": config.raw, "h_c_m": h_c, "intervals": intervals,
                          **config.model_records()},
                 resume=resume, pieces="*.json")
    names = [s.label for s in config.strategies]
    columns = regret_columns(names)
    todo = [EncounterTask(config, index, h_c, intervals) for index in range(samples)
            if not (folder / f"{index:06d}.json").exists()]
    _solve_missing(todo, executor, folder, samples, progress)
    rows = []
    for index in range(samples):
        row = read_json_object(folder / f"{index:06d}.json", "encounter result")
        rows.append({k: (math.nan if row.get(k) is None else row[k]) for k in columns})
    result = RegretResult({
        **provenance(seed=config.seed, configuration=config.raw), "samples": samples,
        "configuration": config.raw, **config.model_records(),
        "h_c_m": h_c, "intervals": intervals, "pilot": "Table 1 means, noise seed = sample",
        "executor": executor.name, "summary": regret_summary(rows, names)}, rows, names)
    result.write(out)
    return result


def _solve_missing(todo: list, executor, folder: Path, samples: int, progress: bool) -> None:
    """Solve the encounters not yet on disk, each saved as it arrives; RegretIncomplete if some
    failed, KeyboardInterrupt after the encounter in hand on Ctrl-C."""
    meter = Progress(samples, progress, unit="encounters")
    failures = []
    with meter, deferred_interrupt() as interrupted:
        meter.advance(samples - len(todo), "done before")
        for task, row, error in executor.run(solve_encounter, todo):
            if error is not None:
                failures.append(f"encounter {task.index}: {error.strip().splitlines()[-1]}")
            else:
                atomic_write_text(folder / f"{task.index:06d}.json", json.dumps(row, default=float))
            meter.advance(1, f"encounter {task.index}")
            if interrupted():
                raise KeyboardInterrupt(f"interrupted; the finished encounters are in {folder}: "
                                        "run the same command again with --resume")
    if failures:
        raise RegretIncomplete(f"{len(failures)} encounter(s) failed ({'; '.join(failures[:3])}); "
                               f"the others are in {folder}: run the same command again with "
                               f"--resume to retry them")


def regret_summary(rows: list[dict], names=STRATEGY_NAMES) -> dict:
    """Per strategy and pilot: count, mean, median, 90th percentile, max and the share < 0.

    Parameters
    ----------
    rows : list of dict
        Encounter rows.
    names : sequence of str
        The strategies (default the paper's three).

    Returns
    -------
    dict
        Strategy and pilot to their statistics.
    """
    ok = [r for r in rows if r["status"] == "ok"]
    summary = {"encounters": len(rows), "solved": len(ok),
               "not_solved": {s: sum(r["status"] == s for r in rows)
                              for s in sorted({r["status"] for r in rows} - {"ok"})}}
    for name in names:
        for label in ("regret_m", "regret_mean_pilot_m"):
            values = strategy_regrets(rows, name, label)
            if values.size == 0:
                continue
            summary[f"{name}_{label}"] = {
                "n": int(values.size), "excluded_runs": len(ok) - int(values.size),
                "mean": float(values.mean()),
                "median": float(np.median(values)), "p90": float(np.quantile(values, 0.9)),
                "min": float(values.min()), "max": float(values.max()),
                "share_negative": float(np.mean(values < 0.0))}
    return summary


def draw_regret(rows: list[dict], names=STRATEGY_NAMES):
    """Empirical CDFs of the regret of each strategy, without (solid) and with the pilot (dashed).

    Parameters
    ----------
    rows : list of dict
        Encounter rows.
    names : sequence of str
        The strategies (default the paper's three).

    Returns
    -------
    matplotlib.figure.Figure
    """
    from windshear.symbolic.plotting import headless_pyplot

    plt = headless_pyplot()
    figure, axes = plt.subplots(figsize=(6.4, 4.2))
    ok = [r for r in rows if r["status"] == "ok"]
    for k, name in enumerate(names):
        colour = f"C{k % 10}"
        for style, label in (("-", "regret_m"), ("--", "regret_mean_pilot_m")):
            values = np.sort(strategy_regrets(rows, name, label))
            if values.size:
                axes.step(values, np.arange(1, values.size + 1) / values.size, style, color=colour,
                          where="post",
                          label=f"{name}{' (mean pilot)' if 'pilot' in label else ''}")
    axes.set_xlabel("altitude regret: optimal h_min - strategy h_min (m)")
    axes.set_ylabel("cumulative probability")
    axes.set_title(f"Altitude given up against the optimal escape ({len(ok)} encounters)")
    axes.grid(True, alpha=0.3)
    if axes.get_legend_handles_labels()[0]:
        axes.legend(fontsize=8)
    figure.tight_layout()
    return figure
