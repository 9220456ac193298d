"""A design sweep: the study flown once per value of the strategy parameters the paper fixes.

Each variant (one point of the Cartesian product of the ``[sweep]`` axes) is a complete study
in its own folder, ``DIR/variant_KK``, run by :func:`windshear.montecarlo.study.run_study` with
the same seed, so every variant flies the same microbursts, pilots and noise (common random
numbers). Each folder is chunked, resumable and readable by ``mc report``. Variant 0 is the
configuration's own settings (the paper's, by default). Every other variant is compared with it
case by case: the paired difference in P(crash) over the samples that escaped in both, with
its 95 % interval (:func:`windshear.montecarlo.statistics.paired_difference`), so a small
improvement is not lost in the spread of the encounters.
"""

from __future__ import annotations

import itertools
import math
from pathlib import Path

from windshear.analyses.sweep_figures import draw_sweep
from windshear.analyses.variants import run_variants
from windshear.study.analysis_result import AnalysisResult
from windshear.study.config import StudyConfig
from windshear.study.files import csv_text
from windshear.study.fingerprint import provenance
from windshear.study.run_options import RunOptions

__all__ = ["SWEEP_COLUMNS", "SweepResult", "sweep_variants", "run_sweep", "best_variants",
           "sweep_rows"]

SWEEP_COLUMNS = ("variant", "axis_values", "strategy", "h_c_m", "pilot", "n", "p_crash",
                 "p_crash_ci_low", "p_crash_ci_high", "vs_base", "vs_base_ci_low",
                 "vs_base_ci_high", "paired_n")
"""Columns of ``sweep.csv``: one row per variant and case (``vs_base``: P(crash) minus the
base variant's, paired)."""


def sweep_variants(config: StudyConfig) -> list[dict]:
    """The variants of the sweep: the base (the configuration's own values) first, then every
    other point of the product of the axes.

    Parameters
    ----------
    config : StudyConfig
        A study with a ``[sweep]`` section.

    Returns
    -------
    list of dict
        ``{"values": {axis: value}, "config": StudyConfig}``, values in the
        configuration's units (a plug-in's parameter in its declared unit).
    """
    if not config.sweep:
        raise ValueError("the configuration has no [sweep] section: nothing to sweep")
    base = {axis: config.setting(axis) for axis in config.sweep}
    variants = [{"values": base, "config": config}]
    for point in itertools.product(*config.sweep.values()):
        values = dict(zip(config.sweep, point))
        if all(math.isclose(values[a], base[a], rel_tol=0.0, abs_tol=1e-12) for a in values):
            continue
        variants.append({"values": values, "config": config.with_values(values)})
    return variants


class SweepResult(AnalysisResult):
    """A sweep's result (:func:`run_sweep`): ``sweep.json``'s content, which writes
    ``sweep.csv`` (:data:`SWEEP_COLUMNS`) and draws ``sweep.png``
    (:func:`windshear.analyses.sweep_figures.draw_sweep`).

    Parameters
    ----------
    content : dict
        sweep.json's content.
    folder : str or pathlib.Path, optional
        Where its files are (set by :meth:`write`).
    """

    kind = "sweep"
    json_name = "sweep.json"
    files = ("sweep.json", "sweep.csv", "sweep.png")

    def _tables(self) -> dict:
        return {"sweep.csv": csv_text(sweep_rows(self["variants"]), SWEEP_COLUMNS)}

    def _figures(self) -> dict:
        return {"sweep.png": lambda: draw_sweep(self)}


def run_sweep(config: StudyConfig, out_dir, *, options: RunOptions | None = None,
              confidence: float = 0.95) -> SweepResult:
    """Run every variant and write ``sweep.json``, ``sweep.csv`` and ``sweep.png`` in
    ``out_dir``.

    Parameters
    ----------
    config : StudyConfig
        The study with its ``[sweep]`` axes.
    out_dir : str or pathlib.Path
        The sweep's folder (one sub-folder per variant).
    options : RunOptions, optional
        Threads, chunks, backend, workers, resume, progress.
    confidence : float
        Level of the intervals.

    Returns
    -------
    SweepResult
        The content of sweep.json (the axes, and per variant its values, folder and cases).
    """
    out_dir = Path(out_dir)
    SweepResult.claim(out_dir)
    variants = sweep_variants(config)
    with (options or RunOptions()).study_arguments() as arguments:
        runs = run_variants([(f"variant_{k:02d}", variant["config"])
                             for k, variant in enumerate(variants)], out_dir, confidence,
                            **arguments)
    results = [{"variant": k, "values": variant["values"], "folder": run["folder"].name,
                "runs": run["metadata"]["runs"], "seed": run["metadata"]["seed"],
                "windshear_version": run["metadata"]["windshear_version"],
                "cases": run["cases"]}
               for k, (variant, run) in enumerate(zip(variants, runs))]
    summary = {"axes": {axis: list(values) for axis, values in config.sweep.items()},
               "base": results[0]["values"], **provenance(seed=config.seed,
                                                          configuration=config.raw),
               "samples": config.samples,
               "confidence": confidence, "common_random_numbers": True,
               "variants": results, "best": best_variants(results)}
    result = SweepResult(summary)
    result.write(out_dir)
    return result


def best_variants(results: list[dict]) -> list[dict]:
    """Per case, the variant of least P(crash), with its paired difference from the base.

    Parameters
    ----------
    results : list of dict
        The variants of :func:`run_sweep`.

    Returns
    -------
    list of dict
        One row per case.
    """
    best = []
    for j, case in enumerate(results[0]["cases"]):
        scored = [(r["cases"][j]["p_crash"], r["variant"]) for r in results
                  if not math.isnan(r["cases"][j]["p_crash"])]
        if not scored:
            continue
        p, k = min(scored)
        chosen = results[k]["cases"][j]
        best.append({"strategy": case["strategy"], "h_c_m": case["h_c_m"], "pilot": case["pilot"],
                     "variant": k, "values": results[k]["values"], "p_crash": p,
                     "p_crash_ci": chosen["p_crash_ci"], "vs_base": chosen["vs_base"]})
    return best


def sweep_rows(results: list[dict]) -> list[dict]:
    """The rows of ``sweep.csv`` (:data:`SWEEP_COLUMNS`).

    Parameters
    ----------
    results : list of dict
        The variants of :func:`run_sweep`.

    Returns
    -------
    list of dict
        The rows.
    """
    rows = []
    for result in results:
        label = "; ".join(f"{a}={v:g}" for a, v in result["values"].items())
        for case in result["cases"]:
            paired = case["vs_base"]
            rows.append({"variant": result["variant"], "axis_values": label,
                         "strategy": case["strategy"], "h_c_m": case["h_c_m"],
                         "pilot": case["pilot"], "n": case["n"], "p_crash": case["p_crash"],
                         "p_crash_ci_low": case["p_crash_ci"][0],
                         "p_crash_ci_high": case["p_crash_ci"][1],
                         "vs_base": paired["difference"], "vs_base_ci_low": paired["ci"][0],
                         "vs_base_ci_high": paired["ci"][1], "paired_n": paired["n"]})
    return rows
