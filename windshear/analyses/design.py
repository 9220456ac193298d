"""Design an escape for the pilot population, then check it on encounters it never saw.

``[design]`` names an escape (strategy, h_c, with or without the pilot), an objective
(P(crash) or P(h_min < 15 m) over the escapes,
:data:`windshear.study.analysis_sections.DESIGN_OBJECTIVES`),
at least two of its parameters with their ranges, and a budget of candidate designs. Each
candidate is the study's case flown with those settings on the study's own encounters, pilots
and noise (common random numbers, so the objective is a deterministic function of the design and
two candidates differ only by their design); it is a study folder of its own, so a rerun reuses
every candidate already flown.

The optimiser is scipy's differential evolution: derivative-free and global, indifferent to the
objective's steps (a probability over N runs moves in steps of 1/N), seeded (the same seed, the
same candidates), and already a dependency. Then, because the best of K noisy candidates is
optimistic, the chosen design and the paper's strategies are flown on fresh encounters (another
seed): the out-of-sample P with its limits, the paired differences against each strategy, and the
optimism of selection (in-sample minus out-of-sample).
"""

from __future__ import annotations

import hashlib
import json
import math
from pathlib import Path

import numpy as np

from windshear.analyses.design_figures import draw_design
from windshear.analyses.variants import table_case
from windshear.base.encounter import DEFAULT_COMMANDED_ALTITUDE_M
from windshear.guidance.outcome import escape_h_min, escapes, lost
from windshear.montecarlo.pairing import paired_crash_difference
from windshear.montecarlo.results import iter_case_tables
from windshear.montecarlo.statistics import clopper_pearson, replicate_ratio_interval
from windshear.study.analysis_result import AnalysisResult
from windshear.study.config import StudyConfig
from windshear.study.fingerprint import provenance
from windshear.study.plan import StudyFolderError
from windshear.study.run_options import RunOptions

__all__ = [
    "LOW_PASS_M",
    "DesignResult",
    "designed_case",
    "candidate_config",
    "risk",
    "candidate_folder",
    "evaluate",
    "optimise",
    "best",
    "compare",
    "run_design",
    "design_markdown",
]

LOW_PASS_M = 15.0
"""The height of objective "p_h_min_below_15m", m: a lost aircraft counts as below it."""


def designed_case(config: StudyConfig) -> tuple:
    """(strategy, h_c or NaN, pilot) of the escape ``[design]`` designs.

    Parameters
    ----------
    config : StudyConfig
        A study with ``[design]``.

    Returns
    -------
    tuple
        The case, as :meth:`StudyConfig.cases` names it.
    """
    from windshear.guidance.strategies import parse_strategy

    design = config.design
    h_c = math.nan if design["h_c_m"] is None else design["h_c_m"]
    return (parse_strategy(design["strategy_spec"], design["strategy_values"]), h_c,
            design["pilot"])


def candidate_config(config: StudyConfig, values: dict) -> StudyConfig:
    """The study of one candidate: the designed case alone, flown with ``values``.

    Parameters
    ----------
    config : StudyConfig
        A study with ``[design]``.
    values : dict
        Parameter name to value (the configuration's units).

    Returns
    -------
    StudyConfig
        The candidate's study.
    """
    candidate = config.with_values(values)
    strategy, _, pilot = designed_case(candidate)
    h_c = config.design["h_c_m"] or DEFAULT_COMMANDED_ALTITUDE_M  # pitch guidance ignores it
    return candidate.replace(strategies=(strategy,), commanded_altitudes_m=(h_c,),
                             pilot_cases=(pilot,))


def risk(table: dict, objective: str, confidence: float = 0.95,
         points_per_scrambling: int = 0) -> dict:
    """The objective over one case's escapes, with its Clopper-Pearson limits (plain Monte
    Carlo) or Student's t over the scramblings (RQMC, the report's construction).

    Parameters
    ----------
    table : dict
        One case's per-run columns (:func:`windshear.montecarlo.results.iter_case_tables`).
    objective : str
        "p_crash" or "p_h_min_below_15m".
    confidence : float
        Two-sided level.
    points_per_scrambling : int
        0 for plain Monte Carlo; an RQMC study's samples per scrambling.

    Returns
    -------
    dict
        ``p``, ``ci`` (list) and ``n`` (escapes); under RQMC also ``scramblings``.
    """
    rows = escapes(table)
    events = (lost(table, rows) if objective == "p_crash"
              else escape_h_min(table) < LOW_PASS_M)
    n, k = int(rows.size), int(np.sum(events))
    if not points_per_scrambling:
        return {"p": k / n if n else math.nan, "ci": list(clopper_pearson(k, n, confidence)),
                "n": n}
    scrambling = np.asarray(table["sample"], dtype=int)[rows] // int(points_per_scrambling)
    found = replicate_ratio_interval(np.asarray(events, dtype=float), np.ones(n, bool),
                                     scrambling, confidence)
    return {"p": found["p"], "ci": list(found["ci"]), "n": n,
            "scramblings": int(found["replicates"])}


def candidate_folder(out_dir: Path, values: dict) -> Path:
    """Where a candidate's study lives: named by its values, so a rerun finds it.

    Parameters
    ----------
    out_dir : pathlib.Path
        The design's folder.
    values : dict
        Parameter name to value.

    Returns
    -------
    pathlib.Path
        The candidate's study folder.
    """
    text = json.dumps({k: float(v) for k, v in sorted(values.items())})
    return out_dir / "candidates" / hashlib.sha256(text.encode()).hexdigest()[:16]


def evaluate(config: StudyConfig, values: dict, out_dir: Path, **study_options) -> dict:
    """Fly one candidate on the study's encounters (reusing its folder if already flown).

    Parameters
    ----------
    config : StudyConfig
        A study with ``[design]``.
    values : dict
        Parameter name to value.
    out_dir : pathlib.Path
        The design's folder.
    **study_options
        Passed to :func:`windshear.montecarlo.study.run_study` (not ``resume``: always on).

    Returns
    -------
    dict
        ``values``, ``folder`` and the objective's ``p``, ``ci``, ``n``.
    """
    from windshear.montecarlo.study import run_study

    folder = candidate_folder(out_dir, values)
    run_study(candidate_config(config, values), folder, resume=True, **study_options)
    (table,) = list(iter_case_tables(folder / "samples.csv"))
    return {"values": dict(values), "folder": str(folder.relative_to(out_dir)),
            **risk(table, config.design["objective"],
                   points_per_scrambling=config.points_per_scrambling)}


def optimise(objective, bounds: dict, budget: int, seed: int) -> list[dict]:
    """Minimise ``objective(values) -> dict with "p"`` by differential evolution within
    ``budget`` evaluations; every evaluation, in order.

    Parameters
    ----------
    objective : callable
        ``objective(values) -> dict`` with the value to minimise under ``"p"``.
    bounds : dict
        Parameter name to (low, high).
    budget : int
        Most evaluations.
    seed : int
        Seed of the optimiser's population.

    Returns
    -------
    list of dict
        The evaluations (each ``objective``'s dict), at most ``budget``.
    """
    from scipy.optimize import differential_evolution

    names = list(bounds)
    population = max(2, budget // (4 * len(names)))  # a quarter of the budget seeds it
    iterations = max(1, budget // (population * len(names)) - 1)
    evaluations = []

    def scored(x):
        if len(evaluations) >= budget:
            return math.inf  # past the budget: never chosen, never flown
        evaluations.append(objective(dict(zip(names, (float(v) for v in x)))))
        p = evaluations[-1]["p"]
        return math.inf if math.isnan(p) else p

    differential_evolution(scored, [bounds[n] for n in names], popsize=population,
                           maxiter=iterations, seed=seed, polish=False, tol=0.0, init="sobol",
                           updating="immediate")
    return evaluations


def best(evaluations: list[dict]) -> dict:
    """The evaluation of least ``p`` (the first of equals), NaN ones never.

    Parameters
    ----------
    evaluations : list of dict
        From :func:`optimise`.

    Returns
    -------
    dict
        The chosen evaluation.
    """
    finite = [e for e in evaluations if not math.isnan(e["p"])]
    return min(finite, key=lambda e: e["p"]) if finite else evaluations[0]


def compare(config: StudyConfig, values: dict, design_folder: Path, strategies_folder: Path,
            **study_options) -> dict:
    """The chosen design and the configuration's own cases on ``config``'s encounters: the
    design's objective with its limits, and its paired P(crash) difference from each case.

    Parameters
    ----------
    config : StudyConfig
        The study whose encounters are flown (the design's own seed, or the validation seed).
    values : dict
        The design.
    design_folder, strategies_folder : pathlib.Path
        The study folders of the design's case and of the configuration's cases (reused when
        already flown: in sample, the chosen candidate's own folder).
    **study_options
        As in :func:`evaluate`.

    Returns
    -------
    dict
        ``seed``, ``samples``, ``design`` (p, ci, n), ``vs`` (case name to the paired
        difference, design minus case) and ``trade`` (P(crash), P(stall prevention), median h_min
        of the design and of each case).
    """
    from windshear.montecarlo.study import run_study

    pilot = designed_case(config)[2]
    run_study(config.replace(pilot_cases=(pilot,)), strategies_folder, resume=True,
              **study_options)
    run_study(candidate_config(config, values), design_folder, resume=True, **study_options)
    (designed,) = list(iter_case_tables(design_folder / "samples.csv"))
    points = config.points_per_scrambling
    vs = {_label(*table_case(table)[:2]): paired_crash_difference(
              designed, table, points_per_scrambling=points)
          for table in iter_case_tables(strategies_folder / "samples.csv")}
    return {"seed": config.seed, "samples": config.samples,
            "design": risk(designed, config.design["objective"], points_per_scrambling=points),
            "vs": vs, "trade": _trade(design_folder, strategies_folder, points)}


def _label(strategy: str, h_c_m) -> str:
    """"pitch" or "dive 40 m": a case's name in design.json."""
    return strategy if h_c_m is None else f"{strategy} {h_c_m:g} m"


def _trade(design_folder: Path, strategies_folder: Path, points_per_scrambling: int = 0) -> dict:
    """What each escape trades: P(crash) with its limits, P(stall prevention) and the median
    h_min (m)."""
    from windshear.montecarlo.report import streamed_case_summaries

    rows = {}
    for label, folder in (("design", design_folder), (None, strategies_folder)):
        for case in streamed_case_summaries(folder / "samples.csv",
                                            points_per_scrambling=points_per_scrambling):
            rows[label or _label(case["strategy"], case["h_c_m"])] = {
                key: case[key] for key in ("p_crash", "p_crash_ci", "p_stall", "h_min_median_m",
                                           "n")}
    return rows


class DesignResult(AnalysisResult):
    """An escape design's result (:func:`run_design`): ``design.json``'s content, which draws
    ``design.png`` (:func:`windshear.analyses.design_figures.draw_design`).

    Parameters
    ----------
    content : dict
        design.json's content.
    folder : str or pathlib.Path, optional
        Where its files are (set by :meth:`write`).
    """

    kind = "design"
    json_name = "design.json"
    files = ("design.json", "design.png")
    dpi = 120

    def _figures(self) -> dict:
        return {"design.png": lambda: draw_design(self)}


def run_design(config: StudyConfig, out_dir, *, options: RunOptions | None = None,
               regret_folder=None) -> DesignResult:
    """Design the escape, validate it out of sample, write ``design.json`` and ``design.png``.

    Parameters
    ----------
    config : StudyConfig
        A study with ``[design]``.
    out_dir : str or pathlib.Path
        The design's folder (candidates, in-sample and out-of-sample studies inside).
    options : RunOptions, optional
        Threads, chunks, backend, workers, progress; with ``resume`` a design already begun in
        ``out_dir`` is continued (every candidate flown is reused), without it a used folder
        is refused.
    regret_folder : str or pathlib.Path, optional
        A regret study (``windshear optimal regret``): the design is also flown on its
        encounters and its altitude regret against their optimal escapes is the ``regret``
        block (:func:`windshear.analyses.design_regret.design_regret`).

    Returns
    -------
    DesignResult
        The content of design.json: ``design`` (values), ``in_sample`` and ``out_of_sample``
        blocks, the ``optimism`` of selection, every evaluation, the provenance, and with a
        regret study its ``regret``.
    """
    if not config.design:
        raise ValueError("the configuration has no [design] section: nothing to design")
    # the validation study keeps the scramblings of an RQMC study: building it here checks that
    # its samples split into them (ConfigError) before anything flies
    _validation_config(config)
    options = options or RunOptions()
    out_dir = Path(out_dir)
    DesignResult.claim(out_dir)
    candidates = out_dir / "candidates"
    if not options.resume and candidates.exists() and any(candidates.iterdir()):
        raise StudyFolderError(f"{out_dir} already holds a design: add --resume to continue it, "
                               f"or choose another output folder")
    with options.study_arguments() as arguments:
        # every candidate's own study is continued where flown before, whatever ``resume``
        study_options = {k: v for k, v in arguments.items() if k != "resume"}
        result = _designed(config, out_dir, study_options)
    if regret_folder is not None:
        from windshear.analyses.design_regret import design_regret

        result["regret"] = design_regret(regret_folder, result["design"],
                                         designed_case(config)[0])
    result.write(out_dir)
    return result


def _designed(config: StudyConfig, out_dir: Path, study_options: dict) -> DesignResult:
    """The search, the chosen design and its in- and out-of-sample comparisons."""
    design = config.design
    evaluations = _search(config, out_dir, study_options)
    chosen = best(evaluations)
    validation = _validation_config(config)
    in_sample = compare(config, chosen["values"], candidate_folder(out_dir, chosen["values"]),
                        out_dir / "in_sample" / "strategies", **study_options)
    out_of_sample = compare(validation, chosen["values"], out_dir / "out_of_sample" / "design",
                            out_dir / "out_of_sample" / "strategies", **study_options)
    return DesignResult({
        **provenance("scipy", seed=config.seed, configuration=config.raw),
        "problem": {**design, "parameters": {k: list(v) for k, v in
                                             design["parameters"].items()}},
        "sampling": {"method": config.sampling, "scramblings": config.scramblings,
                     "points_per_scrambling": config.points_per_scrambling},
        "design": chosen["values"], "in_sample": in_sample, "out_of_sample": out_of_sample,
        "optimism": in_sample["design"]["p"] - out_of_sample["design"]["p"],
        "evaluations": evaluations})


def _validation_config(config: StudyConfig) -> StudyConfig:
    """The out-of-sample study: the validation seed's encounters."""
    return config.replace(seed=config.design["validation_seed"],
                          samples=config.design["validation_samples"])


def _search(config: StudyConfig, out_dir: Path, study_options: dict) -> list[dict]:
    """The optimiser's evaluations, one progress step per candidate (the candidates' own
    studies are quiet)."""
    from windshear.study.progress import Progress

    options = {**study_options, "progress": False}
    design = config.design
    lowest = [math.inf]
    with Progress(design["budget"], study_options.get("progress", True),
                  unit="candidates") as meter:
        def flown(values):
            result = evaluate(config, values, out_dir, **options)
            lowest[0] = min(lowest[0], result["p"]) if not math.isnan(result["p"]) else lowest[0]
            meter.advance(1, f"best {design['objective']} so far {lowest[0]:.3f}")
            return result

        return optimise(flown, design["parameters"], design["budget"], config.seed)


def design_markdown(results: list[dict]) -> str:
    """docs/design.md's table: per design run, the chosen values, in- and out-of-sample
    objective with limits, the optimism, and the out-of-sample paired difference from each
    strategy (``*``: its 95 % interval excludes 0).

    Parameters
    ----------
    results : list of dict
        design.json contents.

    Returns
    -------
    str
        A Markdown table.
    """
    names = list(results[0]["out_of_sample"]["vs"])
    lines = ["| design seed | design | in sample | out of sample (seed) | optimism | "
             + " | ".join(f"vs {n}" for n in names) + " |",
             "|---|---|---|---|---|" + "---|" * len(names)]
    for r in results:
        values = ", ".join(f"{k} {v:.1f}" for k, v in r["design"].items())
        inside, outside = r["in_sample"]["design"], r["out_of_sample"]["design"]
        cells = []
        for name in names:
            d = r["out_of_sample"]["vs"][name]
            mark = "*" if not d["ci"][0] <= 0.0 <= d["ci"][1] else ""
            cells.append(f"{d['difference']:+.3f}{mark}")
        lines.append(f"| {r['seed']} | {values} | {inside['p']:.3f} [{inside['ci'][0]:.3f}, "
                     f"{inside['ci'][1]:.3f}] (n {inside['n']}) | {outside['p']:.3f} "
                     f"[{outside['ci'][0]:.3f}, {outside['ci'][1]:.3f}] ({r['out_of_sample']['seed']}, "
                     f"n {outside['n']}) | {r['optimism']:+.3f} | " + " | ".join(cells) + " |")
    return "\n".join(lines)
