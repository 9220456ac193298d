"""Global sensitivity of the escape's outcome to every uncertain input, estimated by SALib.

``run_sensitivity`` flies the rows of a :class:`~windshear.analyses.sensitivity_design.
SensitivityDesign` through the same chunked, resumable, compiled batch runs as ``mc run``
(:func:`windshear.montecarlo.study.run_study`), then estimates for every case (strategy, h_c,
pilot):

- of h_min over the escape, m: Sobol' first-order (S1) and total (ST) indices with bootstrap
  confidence limits (Saltelli design; Jansen's ST and Saltelli's 2010 S1 estimators, as SALib
  computes them), or Borgonovo's delta, or PAWN;
- of the crash indicator (ground contact or loss of control, 1 or 0): PAWN's median KS
  statistic over conditioning slices, the moment-independent measure that reads well for a
  binary output (variance-based indices of an indicator are hard to interpret; for a 0/1
  output the KS statistic of a slice is ``abs(P(crash | slice) - P(crash))``), with its
  screening threshold (:func:`pawn_critical_value`).

h_min is defined only for runs that escaped. Sobol' estimators need every row of a base sample,
so a base sample with a row that did not escape (no alarm) or did not finish (non-finite,
untrimmable start) is left out of h_min's indices, and the number left out is reported: the
indices are those of h_min given an escape in every row of the group. The crash indicator is
defined for every run that finished, so PAWN uses all of them; a lost aircraft counts as a
crash, never dropped.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from windshear.analyses.sensitivity_design import (
    DEFAULT_BASE_SAMPLES,
    SensitivityDesign,
    study_factors,
)
from windshear.analyses.sensitivity_figures import draw_sensitivity
from windshear.montecarlo.results import iter_case_tables
from windshear.study.analysis_result import AnalysisResult
from windshear.study.files import csv_text
from windshear.study.fingerprint import provenance
from windshear.study.owned_files import owned_writer
from windshear.study.run_options import RunOptions

__all__ = [
    "INDEX_COLUMNS",
    "SensitivityResult",
    "imprecise",
    "PAWN_SLICES",
    "salib_problem",
    "sobol_indices",
    "pawn_critical_value",
    "moment_free_indices",
    "case_indices",
    "study_indices",
    "index_rows",
    "run_sensitivity",
    "write_design_csv",
]

INDEX_COLUMNS = ("strategy", "h_c_m", "pilot", "response", "measure", "factor", "value",
                 "ci_low", "ci_high", "imprecise", "critical", "n")
"""Columns of ``indices.csv``: one row per case, response, measure and factor (limits empty
where the measure has none; ``imprecise``: :func:`imprecise`; ``critical``: PAWN's screening
threshold)."""


def imprecise(value, low, high) -> bool:
    """Whether an index says little: its bootstrap interval is wider than the index itself, or
    the index (an estimate of a share of variance) lies outside [0, 1]. False without limits.

    Parameters
    ----------
    value, low, high : float or None
        The index and its limits.

    Returns
    -------
    bool
        Whether the index says little.
    """
    if value is None:
        return False
    if not -0.0 <= value <= 1.0 and (low is not None or high is not None):
        return True
    return low is not None and high is not None and (high - low) > abs(value)

PAWN_SLICES = 10
"""Conditioning intervals of PAWN (SALib's default S = 10)."""


def salib_problem(design: SensitivityDesign) -> dict:
    """SALib's problem dictionary of a design (bounds of the factors' values as drawn).

    Parameters
    ----------
    design : SensitivityDesign
        The design.

    Returns
    -------
    dict
        ``num_vars``, ``names``, ``bounds``.
    """
    values = design.values()
    return {"num_vars": len(design.factors), "names": design.names,
            "bounds": [[float(values[:, k].min()), float(values[:, k].max())]
                       for k in range(values.shape[1])]}


def _finite(x) -> float | None:
    x = float(x)
    return x if math.isfinite(x) else None


def sobol_indices(design: SensitivityDesign, y, usable_groups, confidence: float = 0.95,
                  resamples: int = 1000) -> dict:
    """Sobol' S1 and ST of ``y`` over the design's usable base samples, with bootstrap limits.

    Parameters
    ----------
    design : SensitivityDesign
        A ``"sobol"`` design.
    y : numpy.ndarray (rows,)
        The response of every row.
    usable_groups : numpy.ndarray of bool (base_samples,)
        Base samples whose rows all have a response.
    confidence : float
        Level of the bootstrap limits.
    resamples : int
        Bootstrap resamples.

    Returns
    -------
    dict
        ``{factor: {"S1": (value, low, high), "ST": (value, low, high)}}``, plus ``"n"``, the
        base samples used.
    """
    from SALib.analyze import sobol

    group = design.rows_per_group
    rows = np.repeat(np.asarray(usable_groups, dtype=bool), group)
    used = int(np.count_nonzero(usable_groups))
    if used < 2:
        return {"n": used}
    result = sobol.analyze(salib_problem(design), np.asarray(y, dtype=float)[rows],
                           calc_second_order=False, num_resamples=resamples,
                           conf_level=confidence, seed=design.seed)
    out = {"n": used}
    for k, name in enumerate(design.names):
        out[name] = {}
        for measure in ("S1", "ST"):
            value, half = float(result[measure][k]), float(result[f"{measure}_conf"][k])
            out[name][measure] = (_finite(value), _finite(value - half), _finite(value + half))
    return out


def pawn_critical_value(rows: int, confidence: float = 0.95, slices: int = PAWN_SLICES) -> float:
    """The KS statistic below which a factor is not influential at the given level.

    PAWN compares the output's distribution over all ``rows`` with its distribution over a
    slice of ``rows / slices`` rows; the two-sample Kolmogorov-Smirnov critical value
    ``c(alpha) sqrt((n + m) / (n m))``, ``c(alpha) = sqrt(-ln(alpha / 2) / 2)``, is the usual
    screening threshold (Pianosi & Wagener 2015). Finite samples make every KS statistic
    positive, so a value under it does not tell an influence from sampling noise.

    Parameters
    ----------
    rows : int
        Rows of the analysis.
    confidence : float
        1 - alpha.
    slices : int
        Conditioning intervals.

    Returns
    -------
    float
        The critical KS statistic.
    """
    n, m = float(rows), float(rows) / slices
    return math.sqrt(-math.log((1.0 - confidence) / 2.0) / 2.0) * math.sqrt((n + m) / (n * m))


def moment_free_indices(design: SensitivityDesign, values, y, usable, measure: str,
                        confidence: float = 0.95, resamples: int = 200) -> dict:
    """Borgonovo's delta (with SALib's bootstrap limits) or PAWN's median KS statistic of ``y``
    over the usable rows.

    PAWN has no confidence limits in SALib, and a bootstrap of a KS statistic is biased (tied
    resampled rows); its result carries :func:`pawn_critical_value` instead, as ``"critical"``.

    Parameters
    ----------
    design : SensitivityDesign
        The design (any method).
    values : numpy.ndarray (rows, factors)
        The factors' values (:meth:`SensitivityDesign.values`).
    y : numpy.ndarray (rows,)
        The response.
    usable : numpy.ndarray of bool (rows,)
        Rows with a response.
    measure : str
        ``"delta"`` or ``"pawn"``.
    confidence : float
        Level of the limits (delta) or of the critical value (PAWN).
    resamples : int
        Bootstrap resamples of delta.

    Returns
    -------
    dict
        ``n`` usable rows, and per factor its measure as (value, low, high).
    """
    from SALib.analyze import delta, pawn

    usable = np.asarray(usable, dtype=bool)
    x, y = np.asarray(values, dtype=float)[usable], np.asarray(y, dtype=float)[usable]
    n = int(y.size)
    out = {"n": n}
    if measure == "pawn" and n:
        out["critical"] = pawn_critical_value(n, confidence)
    if n < 2 * PAWN_SLICES or np.ptp(y) == 0.0:
        # too few rows, or a constant response: no factor can change it
        constant = n >= 2 and np.ptp(y) == 0.0
        return {**out, **{name: {measure: (0.0, None, None) if constant else (None, None, None)}
                          for name in design.names}}
    problem = salib_problem(design)
    if measure == "delta":
        result = delta.analyze(problem, x, y, num_resamples=resamples, conf_level=confidence,
                               seed=design.seed, method="delta")
        return {**out, **{name: {"delta": (_finite(result["delta"][k]),
                                           _finite(result["delta"][k] - result["delta_conf"][k]),
                                           _finite(result["delta"][k] + result["delta_conf"][k]))}
                          for k, name in enumerate(design.names)}}
    median = np.asarray(pawn.analyze(problem, x, y, S=PAWN_SLICES, seed=design.seed)["median"])
    return {**out, **{name: {"pawn": (_finite(median[k]), None, None)}
                      for k, name in enumerate(design.names)}}


def case_indices(design: SensitivityDesign, table: dict, values, confidence: float = 0.95,
                 resamples: int = 1000) -> dict:
    """The indices of one case: of h_min (the design's method) and of the crash indicator (PAWN).

    Parameters
    ----------
    design : SensitivityDesign
        The design.
    table : dict
        The case's columns, in row order (:func:`windshear.montecarlo.results.iter_case_tables`).
    values : numpy.ndarray (rows, factors)
        The factors' values.
    confidence : float
        Level of the limits.
    resamples : int
        Bootstrap resamples of the Sobol' limits (delta's take a fifth of them).

    Returns
    -------
    dict
        The case and, for h_min and for the crash indicator, each factor's indices with
        their limits.
    """
    order = np.argsort(table["sample"], kind="stable")
    if not np.array_equal(np.asarray(table["sample"])[order], np.arange(design.rows)):
        raise ValueError(f"the case has rows {len(order)}, not the design's {design.rows}")
    finished = (np.asarray(table["status"])[order] == "ok")
    escaped = finished & np.asarray(table["escaped"], dtype=bool)[order]
    h_min = np.asarray(table["h_min_m"], dtype=float)[order]
    lost = (np.asarray(table["crashed"], dtype=bool)
            | np.asarray(table["loss_of_control"], dtype=bool))[order].astype(float)
    strategy = str(table["strategy"][0])
    h_c = float(table["h_c_m"][0])
    result = {"strategy": strategy, "h_c_m": None if math.isnan(h_c) else h_c,
              "pilot": bool(table["pilot"][0]), "rows": design.rows,
              "rows_finished": int(finished.sum()), "rows_escaped": int(escaped.sum()),
              "p_crash": float(lost[finished].mean()) if finished.any() else None}
    if design.method == "sobol":
        groups = escaped.reshape(design.base_samples, design.rows_per_group).all(axis=1)
        result["h_min"] = sobol_indices(design, np.where(escaped, h_min, 0.0), groups, confidence,
                                        resamples)
        result["base_samples_left_out"] = int(design.base_samples - groups.sum())
    else:
        result["h_min"] = moment_free_indices(design, values, h_min, escaped, design.method,
                                              confidence, max(resamples // 5, 20))
    result["crash"] = moment_free_indices(design, values, lost, finished, "pawn", confidence,
                                          max(resamples // 5, 20))
    for response in ("h_min", "crash"):
        block = result[response]
        block["imprecise"] = [f"{factor} {measure}" for factor, measures in block.items()
                              if isinstance(measures, dict)
                              for measure, triple in measures.items() if imprecise(*triple)]
    return result


def study_indices(design: SensitivityDesign, samples_path, confidence: float = 0.95,
                  resamples: int = 1000) -> list[dict]:
    """:func:`case_indices` of every case of a finished sensitivity study, one case at a time.

    Parameters
    ----------
    design : SensitivityDesign
        The study's design.
    samples_path : str or pathlib.Path
        Its samples.csv.
    confidence : float
        Level of the limits.
    resamples : int
        Bootstrap resamples.

    Returns
    -------
    list of dict
        One :func:`case_indices` result per case.
    """
    values = design.values()
    return [case_indices(design, table, values, confidence, resamples)
            for table in iter_case_tables(samples_path)]


def index_rows(cases: list[dict]) -> list[dict]:
    """The rows of ``indices.csv`` (:data:`INDEX_COLUMNS`) of :func:`study_indices`' result.

    Parameters
    ----------
    cases : list of dict
        Per-case indices.

    Returns
    -------
    list of dict
        The rows.
    """
    rows = []
    for case in cases:
        for response in ("h_min", "crash"):
            block = case[response]
            for factor, measures in block.items():
                if factor in ("n", "critical", "imprecise"):
                    continue
                for measure, (value, low, high) in measures.items():
                    rows.append({"strategy": case["strategy"], "h_c_m": case["h_c_m"],
                                 "pilot": case["pilot"], "response": response,
                                 "measure": measure, "factor": factor, "value": value,
                                 "ci_low": low, "ci_high": high,
                                 "imprecise": imprecise(value, low, high),
                                 "critical": block.get("critical"), "n": block["n"]})
    return rows


class SensitivityResult(AnalysisResult):
    """A sensitivity study's result (:func:`run_sensitivity`): ``sensitivity.json``'s content,
    which writes ``indices.csv`` (:data:`INDEX_COLUMNS`) and draws ``sensitivity.png``
    (:func:`windshear.analyses.sensitivity_figures.draw_sensitivity`).

    Parameters
    ----------
    content : dict
        sensitivity.json's content.
    folder : str or pathlib.Path, optional
        Where its files are (set by :meth:`write`).
    """

    kind = "sensitivity"
    json_name = "sensitivity.json"
    files = ("design.csv", "indices.csv", "sensitivity.json", "sensitivity.png")

    def _tables(self) -> dict:
        return {"indices.csv": csv_text(index_rows(self["cases"]), INDEX_COLUMNS)}

    def _figures(self) -> dict:
        return {"sensitivity.png": lambda: draw_sensitivity(self)}


def run_sensitivity(config, out_dir, *, options: RunOptions | None = None,
                    design: SensitivityDesign | None = None, method: str = "sobol",
                    base_samples: int = DEFAULT_BASE_SAMPLES, confidence: float = 0.95,
                    resamples: int = 1000) -> SensitivityResult:
    """Fly the design's rows for every case of ``config`` and write the indices.

    Writes, besides the study's own files (samples.csv, samples.parquet, metadata.json):
    ``design.csv`` (every row's factor values), ``indices.csv`` (:data:`INDEX_COLUMNS`),
    ``sensitivity.json`` (the indices per case with the design, seed, confidence and versions)
    and ``sensitivity.png``.

    Parameters
    ----------
    config : StudyConfig
        The study (cases, distributions, settings, seed).
    out_dir : str or pathlib.Path
        The output folder.
    options : RunOptions, optional
        Threads, chunks, backend, workers, resume, progress.
    design : SensitivityDesign, optional
        The rows to fly; default the design of ``method`` with ``base_samples`` over the
        study's factors (:func:`windshear.analyses.sensitivity_design.study_factors`).
    method : str
        ``"sobol"``, ``"delta"`` or ``"pawn"``, without a design.
    base_samples : int
        Base samples N, without a design.
    confidence : float
        Level of the limits.
    resamples : int
        Bootstrap resamples.

    Returns
    -------
    SensitivityResult
        The content of sensitivity.json.
    """
    from windshear.montecarlo.study import run_design_study

    if design is None:
        design = SensitivityDesign(method, base_samples, study_factors(config), config.seed)
    out_dir = Path(out_dir)
    SensitivityResult.claim(out_dir)
    with (options or RunOptions()).study_arguments() as arguments:
        metadata = run_design_study(config, design, out_dir, **arguments)
    write_design_csv(design, out_dir / "design.csv")
    cases = study_indices(design, out_dir / "samples.csv", confidence, resamples)
    result = SensitivityResult({
        "design": design.plan(), "factor_groups": {f.name: f.group for f in design.factors},
        "confidence": confidence, "bootstrap_resamples": resamples,
        # SALib's scrambled Sobol' points come from scipy.stats.qmc: both decide the rows
        "runs": metadata["runs"],
        **provenance("SALib", "scipy", seed=config.seed, configuration=config.raw),
        "timings_s": metadata["timings_s"], "warnings": design.warnings, "cases": cases})
    result.write(out_dir)
    return result


def write_design_csv(design: SensitivityDesign, path, block_rows: int = 20_000) -> None:
    """The design's rows in the factors' units as CSV, written a block of rows at a time.

    Parameters
    ----------
    design : SensitivityDesign
        The design.
    path : str or pathlib.Path
        Where to write (atomically).
    block_rows : int
        Rows formatted at a time.
    """
    columns = ["row", "base_sample", *design.names]
    values = design.values()
    with owned_writer(path) as stream:
        for start in range(0, design.rows, block_rows):
            rows = [{"row": i, "base_sample": i // design.rows_per_group,
                     **dict(zip(design.names, values[i]))}
                    for i in range(start, min(start + block_rows, design.rows))]
            text = csv_text(rows, columns)
            stream.write(text if start == 0 else text.partition("\n")[2])

