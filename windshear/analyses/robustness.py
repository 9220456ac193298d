"""Does the ranking of the strategies survive the model? The study under declared model variants.

Each variant of ``[robustness.variants]`` (another microburst model, turbulence, another family
of pilot-parameter distributions, any model table) is a complete study in ``DIR/NAME``, run by
:func:`windshear.montecarlo.study.run_study` with the configuration's cases, samples and seed:
every variant flies the same sampled encounters, pilots and noise (common random numbers; a
variant that changes a distribution maps the same uniform numbers through it). ``DIR/base`` is
the configuration itself.

Within each variant every pair of strategies is compared on the same samples: at each h_c,
pitch against dive, pitch against altitude, dive against altitude, with and without the pilot,
by the paired difference in P(crash) with its 95 % interval
(:func:`windshear.montecarlo.pairing.paired_crash_difference`), and each strategy with the pilot
against the controller alone (the paper's conclusions on human factors). A *verdict* is which
strategy is safer, or "no difference" when the interval contains 0; a base verdict *holds*
under a variant when the variant gives the same verdict, *flips* when it gives the opposite
one, and *weakens* (or *emerges*) when one side finds no difference.
"""

from __future__ import annotations

import functools
import math
from pathlib import Path

from windshear.analyses.robustness_figures import (
    draw_robustness,
    robustness_figure_name,
    robustness_figure_names,
)
from windshear.analyses.robustness_tables import robustness_markdown
from windshear.analyses.variants import run_variants, scrambling_points
from windshear.montecarlo.pairing import paired_crash_difference
from windshear.montecarlo.results import iter_case_tables
from windshear.study.analysis_result import AnalysisResult
from windshear.study.config import StudyConfig
from windshear.study.files import csv_text
from windshear.study.fingerprint import provenance
from windshear.study.run_options import RunOptions

__all__ = [
    "PAIR_COLUMNS",
    "RobustnessResult",
    "robustness_variants",
    "strategy_pairs",
    "verdict",
    "variant_pairs",
    "variant_pilot_effects",
    "ranking",
    "conclusions",
    "run_robustness",
    "pair_rows",
]

PAIR_COLUMNS = ("variant", "pilot", "h_c_m", "strategy_a", "strategy_b", "n", "p_crash_a",
                "p_crash_b", "difference", "ci_low", "ci_high", "verdict", "vs_base")
"""Columns of ``pairs.csv``: one row per variant, pilot setting, h_c and pair of strategies
(difference = P(crash of a) - P(crash of b), paired)."""


def robustness_variants(config: StudyConfig, names=None) -> list[tuple[str, StudyConfig]]:
    """("base", the configuration) then (name, the study under that variant) for every declared
    variant, or those in ``names``.

    Parameters
    ----------
    config : StudyConfig
        A study with ``[robustness.variants]``.
    names : sequence of str, optional
        A subset of the declared variants, in this order.

    Returns
    -------
    list of tuple
        (name, StudyConfig), the base first.
    """
    if not config.robustness:
        raise ValueError("the configuration declares no [robustness.variants]: nothing to compare")
    chosen = list(config.robustness) if names is None else list(names)
    for name in chosen:
        if name not in config.robustness:
            raise ValueError(f"variant {name!r} is not declared; declared: "
                             f"{', '.join(config.robustness)}")
    base = config.replace(robustness={})
    return [("base", base)] + [(name, config.variant(name).replace(samples=config.samples,
                                                                  seed=config.seed))
                               for name in chosen]


def strategy_pairs(config: StudyConfig) -> list[tuple]:
    """(pilot, h_c, case_a, case_b) of every pair compared; a case is (strategy, h_c or None).

    Parameters
    ----------
    config : StudyConfig
        The study (its strategies, h_c values and pilot settings).

    Returns
    -------
    list of tuple
        The pairs.
    """
    pairs = []
    for pilot in config.pilot_cases:
        for h_c in config.commanded_altitudes_m:
            cases = [(s.label, h_c if s.needs_commanded_altitude else None)
                     for s in config.strategies]
            for i in range(len(cases)):
                for j in range(i + 1, len(cases)):
                    if cases[i][1] is None and cases[j][1] is None:
                        continue  # pitch against itself at another h_c: one comparison, below
                    pairs.append((pilot, h_c, cases[i], cases[j]))
    return pairs


def verdict(difference: float, ci, strategy_a: str, strategy_b: str, mcnemar_p: float = 0.0,
            confidence: float = 0.95) -> str:
    """"A safer", "B safer" or "no difference" of a paired difference P(A) - P(B).

    A difference counts only when its interval excludes 0 *and* the exact McNemar test rejects
    equality at the same level: with few discordant pairs the (asymptotic) score interval alone
    can exclude 0 where the exact test does not (0 against 4 pairs in 10: interval
    [-0.687, -0.011], exact p = 0.125).

    Parameters
    ----------
    difference : float
        P(crash of A) - P(crash of B).
    ci : (float, float)
        Its interval.
    strategy_a, strategy_b : str
        The strategies' names.
    mcnemar_p : float or None
        The exact McNemar p-value of the pair (0 or None: the interval decides alone, as under
        randomised QMC, whose pairs are not independent and whose interval is Student's t over
        the scramblings, :func:`windshear.montecarlo.pairing.paired_crash_difference`).
    confidence : float
        The interval's level; the test's is 1 - confidence.

    Returns
    -------
    str
        The verdict.
    """
    if math.isnan(difference) or ci[0] <= 0.0 <= ci[1] or (
            mcnemar_p is not None and mcnemar_p >= 1.0 - confidence):
        return "no difference"
    return f"{strategy_a} safer" if difference < 0.0 else f"{strategy_b} safer"


def _case_tables(samples_csv) -> dict:
    tables = {}
    for table in iter_case_tables(samples_csv):
        h_c = float(table["h_c_m"][0])
        key = (str(table["strategy"][0]), None if math.isnan(h_c) else h_c, bool(table["pilot"][0]))
        tables[key] = table
    return tables


def variant_pairs(samples_csv, config: StudyConfig, confidence: float = 0.95) -> list[dict]:
    """Every pair of :func:`strategy_pairs` compared in one study's samples.csv.

    Parameters
    ----------
    samples_csv : str or pathlib.Path
        The study's per-run table.
    config : StudyConfig
        Its configuration.
    confidence : float
        Level of the intervals.

    Returns
    -------
    list of dict
        One comparison per pair: the difference, its interval, the McNemar p and the
        verdict.
    """
    tables = _case_tables(samples_csv)
    rows = []
    for pilot, h_c, (a, h_a), (b, h_b) in strategy_pairs(config):
        table_a, table_b = tables[(a, h_a, pilot)], tables[(b, h_b, pilot)]
        paired = paired_crash_difference(table_a, table_b, confidence,
                                         scrambling_points(config))
        rows.append({"pilot": pilot, "h_c_m": h_c, "strategy_a": a, "strategy_b": b,
                     "n": paired["n"], "difference": paired["difference"], "ci": paired["ci"],
                     "mcnemar_p": paired["mcnemar_p"],
                     "verdict": verdict(paired["difference"], paired["ci"], a, b,
                                        paired["mcnemar_p"], confidence)})
    return rows


def variant_pilot_effects(samples_csv, config: StudyConfig, confidence: float = 0.95) -> list[dict]:
    """The pilot's effect on every strategy at every h_c: P(crash with the pilot) - P(crash of
    the controller alone), paired over the same encounters (the paper's Figs. 8-10).

    Parameters
    ----------
    samples_csv : str or pathlib.Path
        The study's per-run table.
    config : StudyConfig
        Its configuration (empty unless it flies both pilot settings).
    confidence : float
        Level of the intervals.

    Returns
    -------
    list of dict
        One comparison per strategy and h_c.
    """
    if set(config.pilot_cases) != {True, False}:
        return []
    tables = _case_tables(samples_csv)
    rows = []
    for strategy in config.strategies:
        altitudes = config.commanded_altitudes_m if strategy.needs_commanded_altitude else (None,)
        for h_c in altitudes:
            paired = paired_crash_difference(tables[(strategy.label, h_c, True)],
                                             tables[(strategy.label, h_c, False)], confidence,
                                             scrambling_points(config))
            rows.append({"strategy": strategy.label, "h_c_m": h_c, "n": paired["n"],
                         "difference": paired["difference"], "ci": paired["ci"],
                         "mcnemar_p": paired["mcnemar_p"],
                         "verdict": verdict(paired["difference"], paired["ci"], "with pilot",
                                            "without pilot", paired["mcnemar_p"], confidence)})
    return rows


def ranking(cases: list[dict]) -> dict:
    """Per pilot setting and h_c, the strategies from the least to the most P(crash).

    Parameters
    ----------
    cases : list of dict
        A study's case summaries (:func:`windshear.montecarlo.report.case_summaries`).

    Returns
    -------
    dict
        ``{"pilot" | "no_pilot": {h_c: [strategy, ...]}}`` (h_c as text).
    """
    result = {}
    for pilot in sorted({c["pilot"] for c in cases}, reverse=True):
        mine = [c for c in cases if c["pilot"] == pilot]
        pitch = [c for c in mine if c["h_c_m"] is None]
        by_h = {}
        for h_c in sorted({c["h_c_m"] for c in mine if c["h_c_m"] is not None}):
            at = pitch + [c for c in mine if c["h_c_m"] == h_c]
            by_h[f"{h_c:g}"] = [c["strategy"] for c in sorted(at, key=lambda c: c["p_crash"])]
        result["pilot" if pilot else "no_pilot"] = by_h
    return result


def _agreement(base: str, other: str) -> str:
    if base == other:
        return "holds"
    if base == "no difference":
        return "emerges"
    if other == "no difference":
        return "weakens"
    return "flips"


def conclusions(results: list[dict], key: str = "pairs") -> list[dict]:
    """Per comparison: the base verdict, each variant's, and whether it holds, weakens, emerges
    or flips.

    Parameters
    ----------
    results : list of dict
        The variants of :func:`run_robustness`, base first.
    key : {"pairs", "pilot_effects"}
        Which comparisons: between strategies, or of the pilot on each strategy.

    Returns
    -------
    list of dict
        One row per comparison.
    """
    rows = []
    for k, base_pair in enumerate(results[0][key]):
        verdicts = {r["variant"]: r[key][k]["verdict"] for r in results}
        agreement = {name: _agreement(base_pair["verdict"], v) for name, v in verdicts.items()
                     if name != "base"}
        if all(a == "holds" for a in agreement.values()):
            overall = "holds under every variant"
        elif any(a == "flips" for a in agreement.values()):
            overall = "flips under " + ", ".join(n for n, a in agreement.items() if a == "flips")
        else:
            overall = "not under " + ", ".join(n for n, a in agreement.items() if a != "holds")
        what = {name: base_pair[name] for name in ("pilot", "h_c_m", "strategy_a",
                                                   "strategy_b", "strategy") if name in base_pair}
        rows.append({**what, "base": base_pair["verdict"], "verdicts": verdicts,
                     "agreement": agreement, "overall": overall})
    return rows


class RobustnessResult(AnalysisResult):
    """A robustness study's result (:func:`run_robustness`): ``robustness.json``'s content,
    which writes ``pairs.csv`` (:data:`PAIR_COLUMNS`) and ``robustness.md`` and draws one figure
    per pilot setting (:func:`windshear.analyses.robustness_figures.draw_robustness`).

    Parameters
    ----------
    content : dict
        robustness.json's content.
    folder : str or pathlib.Path, optional
        Where its files are (set by :meth:`write`).
    """

    kind = "robustness"
    json_name = "robustness.json"
    files = ("robustness.json", "pairs.csv", "robustness.md",
             *(robustness_figure_name(pilot) for pilot in (True, False)))

    def _tables(self) -> dict:
        return {"pairs.csv": csv_text(pair_rows(self["variants"]), PAIR_COLUMNS),
                "robustness.md": robustness_markdown(self)}

    def _figures(self) -> dict:
        with_pilot = robustness_figure_name(True)
        return {name: functools.partial(draw_robustness, self, name == with_pilot)
                for name in robustness_figure_names(self)}


def run_robustness(config: StudyConfig, out_dir, *, options: RunOptions | None = None,
                   names=None, confidence: float = 0.95) -> RobustnessResult:
    """Run the base study and every variant; write ``robustness.json``, ``pairs.csv``, the
    tables of ``robustness.md`` and the figures.

    Parameters
    ----------
    config : StudyConfig
        The study with its ``[robustness.variants]``.
    out_dir : str or pathlib.Path
        The folder (one sub-folder per variant, ``base`` for the configuration).
    options : RunOptions, optional
        Threads, chunks, backend, workers, resume, progress.
    names : sequence of str, optional
        Run only these variants (and the base).
    confidence : float
        Level of the intervals.

    Returns
    -------
    RobustnessResult
        The content of robustness.json: per variant its settings, cases, pairs and ranking, and
        the conclusions across variants.
    """
    out_dir = Path(out_dir)
    RobustnessResult.claim(out_dir)
    with (options or RunOptions()).study_arguments() as arguments:
        runs = run_variants(robustness_variants(config, names), out_dir, confidence, **arguments)
    results = [_variant_result(config, run, confidence) for run in runs]
    summary = {**provenance(seed=config.seed, configuration=config.raw),
               "samples": config.samples, "confidence": confidence,
               "common_random_numbers": True, "variants": results,
               "conclusions": conclusions(results),
               "pilot_conclusions": conclusions(results, "pilot_effects")}
    result = RobustnessResult(summary)
    result.write(out_dir)
    return result


def _variant_result(config: StudyConfig, run: dict, confidence: float) -> dict:
    name, variant, metadata, folder = run["name"], run["config"], run["metadata"], run["folder"]
    return {"variant": name, "folder": folder.name,
            "changes": config.robustness.get(name, {}),
            "settings": variant.settings.as_dict(),
            "runs": metadata["runs"], "seed": metadata["seed"],
            "windshear_version": metadata["windshear_version"],
            "cases": run["cases"], "ranking": ranking(run["cases"]),
            "pairs": variant_pairs(folder / "samples.csv", variant, confidence),
            "pilot_effects": variant_pilot_effects(folder / "samples.csv", variant, confidence)}


def pair_rows(results: list[dict]) -> list[dict]:
    """The rows of ``pairs.csv`` (:data:`PAIR_COLUMNS`).

    Parameters
    ----------
    results : list of dict
        The variants of :func:`run_robustness`.

    Returns
    -------
    list of dict
        The rows.
    """
    rows = []
    for result in results:
        p_crash = {(c["strategy"], c["h_c_m"], c["pilot"]): c["p_crash"] for c in result["cases"]}
        fixed = {c["strategy"] for c in result["cases"] if c["h_c_m"] is None}  # no h_c
        for k, pair in enumerate(result["pairs"]):
            h_a = None if pair["strategy_a"] in fixed else pair["h_c_m"]
            h_b = None if pair["strategy_b"] in fixed else pair["h_c_m"]
            rows.append({"variant": result["variant"], "pilot": pair["pilot"],
                         "h_c_m": pair["h_c_m"], "strategy_a": pair["strategy_a"],
                         "strategy_b": pair["strategy_b"], "n": pair["n"],
                         "p_crash_a": p_crash[(pair["strategy_a"], h_a, pair["pilot"])],
                         "p_crash_b": p_crash[(pair["strategy_b"], h_b, pair["pilot"])],
                         "difference": pair["difference"], "ci_low": pair["ci"][0],
                         "ci_high": pair["ci"][1], "verdict": pair["verdict"],
                         "vs_base": _agreement(results[0]["pairs"][k]["verdict"],
                                               pair["verdict"])})
    return rows
