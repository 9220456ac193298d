"""Altitude regret over sampled encounters: how much altitude each strategy gives up against
the optimal escape, for microbursts drawn from the Monte Carlo's distribution (eq. 26, 28).

Encounter i draws its microburst exactly as sample i of a Monte Carlo study with the same
configuration (:func:`windshear.study.sampling.draw_sample`), so the two can be joined on
the sample index. The pilot is the mean pilot of Table 1 with noise seed i. Each encounter is
written to ``DIR/encounters/NNNNNN.json`` as it finishes (atomically), so an interrupted study
resumes where it stopped; ``regret.csv`` and the figure are rebuilt from those files.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import casadi as ca
import numpy as np

import windshear
from windshear.guidance.settings import GuidanceSettings
from windshear.optimal.problem import SolverFailure
from windshear.optimal.strategy_benchmark import (
    STRATEGY_NAMES,
    NoEscape,
    benchmark_escape_problem,
    escape_benchmark,
)
from windshear.study.config import StudyConfig
from windshear.study.files import atomic_write_text, csv_text, write_json
from windshear.study.interrupt import deferred_interrupt
from windshear.study.plan import claim_folder
from windshear.study.progress import Progress
from windshear.study.sampling import draw_sample
from windshear.symbolic.airframe import load_airframe
from windshear.symbolic.microburst import PARAMETER_NAMES
from windshear.symbolic.trim import TrimError

REGRET_COLUMNS = (("sample", *PARAMETER_NAMES, "status", "h_min_opt_m", "iterations",
                   "solve_time_s")
                  + tuple(f"{s}_{q}" for s in STRATEGY_NAMES
                          for q in ("h_min_m", "h_min_mean_pilot_m", "regret_m",
                                    "regret_mean_pilot_m", "status", "status_mean_pilot")))
"""Columns of regret.csv; a strategy's regret counts only when its run's status is "ok"."""


def encounter_row(index: int, microburst, h_c: float, intervals: int,
                  escape_problem=None) -> dict:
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
    """
    row = {"sample": index, **dict(zip(PARAMETER_NAMES, (float(v) for v in microburst)))}
    blank = {c: (None if c.endswith(("status", "status_mean_pilot")) else math.nan)
             for c in REGRET_COLUMNS if c not in row}
    try:
        result = escape_benchmark(microburst, h_c=h_c, intervals=intervals, pilot_seed=index,
                                  escape_problem=escape_problem)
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
        for q in ("h_min_m", "h_min_mean_pilot_m", "regret_m", "regret_mean_pilot_m", "status",
                  "status_mean_pilot"):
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
    """
    status = "status_mean_pilot" if "pilot" in label else "status"
    values = [r[f"{name}_{label}"] for r in rows
              if r["status"] == "ok" and r.get(f"{name}_{status}") == "ok"]
    values = np.array(values, dtype=float)
    return values[np.isfinite(values)]


def run_regret_study(config: StudyConfig, samples: int, out_dir, h_c: float = 40.0,
                     intervals: int = 100, progress: bool = True) -> list[dict]:
    """Solve ``samples`` encounters (skipping those already in ``out_dir``); write the table.

    Parameters
    ----------
    config : StudyConfig
        Microburst distributions and seed.
    samples : int
        Encounters.
    out_dir : str or pathlib.Path
        The study folder.
    h_c : float
        Commanded altitude, m.
    intervals : int
        Shooting intervals.
    progress : bool
        Show a progress bar.
    """
    out = Path(out_dir)
    folder = out / "encounters"
    # rerunning the command resumes, but only the same study: same seed, h_c, mesh, version
    claim_folder(folder, {"windshear_version": windshear.__version__, "seed": config.seed,
                          "configuration": config.raw, "h_c_m": h_c, "intervals": intervals},
                 resume=True, pieces="*.json")
    meter = Progress(samples, progress, unit="encounters")
    rows = []
    escape_problem = None     # built at the first encounter that needs it, then reused
    with meter, deferred_interrupt() as interrupted:
        for index in range(samples):
            path = folder / f"{index:06d}.json"
            if path.exists():
                row = json.loads(path.read_text())
            else:
                if escape_problem is None:
                    escape_problem = benchmark_escape_problem(intervals, GuidanceSettings(),
                                                              load_airframe())
                row = encounter_row(index, draw_sample(config, index)["microburst"], h_c, intervals,
                                    escape_problem)
                atomic_write_text(path, json.dumps(row, default=float))
            rows.append({k: (math.nan if row.get(k) is None else row[k]) for k in REGRET_COLUMNS})
            meter.advance(1, f"encounter {index}")
            if interrupted():
                raise KeyboardInterrupt(f"interrupted; the finished encounters are in {folder}: "
                                        "run the same command again to resume")
    atomic_write_text(out / "regret.csv", csv_text(rows, REGRET_COLUMNS))
    write_json(out / "metadata.json", {
        "windshear_version": windshear.__version__, "casadi_version": ca.__version__,
        "seed": config.seed, "samples": samples, "configuration": config.raw,
        "h_c_m": h_c, "intervals": intervals, "pilot": "Table 1 means, noise seed = sample",
        "summary": regret_summary(rows)})
    return rows


def regret_summary(rows: list[dict]) -> dict:
    """Per strategy and pilot: count, mean, median, 90th percentile, max and the share < 0.

    Parameters
    ----------
    rows : list of dict
        Encounter rows.
    """
    ok = [r for r in rows if r["status"] == "ok"]
    summary = {"encounters": len(rows), "solved": len(ok),
               "not_solved": {s: sum(r["status"] == s for r in rows)
                              for s in sorted({r["status"] for r in rows} - {"ok"})}}
    for name in STRATEGY_NAMES:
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


def regret_figure(rows: list[dict], path) -> None:
    """Empirical CDFs of the regret of each strategy, without (solid) and with the pilot (dashed).

    Parameters
    ----------
    rows : list of dict
        Encounter rows.
    path : str or pathlib.Path
        Image file to write.
    """
    from windshear.symbolic.plotting import headless_pyplot

    plt = headless_pyplot()
    figure, axes = plt.subplots(figsize=(6.4, 4.2))
    ok = [r for r in rows if r["status"] == "ok"]
    for colour, name in zip(("C0", "C1", "C2"), STRATEGY_NAMES):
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
    axes.legend(fontsize=8)
    figure.tight_layout()
    figure.savefig(path, dpi=120)
    plt.close(figure)
