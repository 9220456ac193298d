"""One variant runner: each variant's study on common random numbers, paired with the base.

The sweep (:mod:`windshear.analyses.sweep`), the robustness study
(:mod:`windshear.analyses.robustness`) and examples/model_sensitivity.py ask one question of
several versions of a study: how does P(crash) move, case by case, on the same encounters,
pilots and noise? :func:`run_variants` runs each version in its own sub-folder (resumable, as
every study), summarises its cases and pairs each case with the base's
(:func:`windshear.montecarlo.pairing.paired_crash_difference`: the same samples, run by run).
"""

from __future__ import annotations

import math
from pathlib import Path

from windshear.montecarlo.pairing import paired_crash_difference
from windshear.montecarlo.report import streamed_case_summaries
from windshear.montecarlo.results import iter_case_tables
from windshear.study.config import StudyConfig

__all__ = [
    "SAME_ENCOUNTERS",
    "table_case",
    "check_common_encounters",
    "scrambling_points",
    "pair_with_base",
    "run_variants",
]

SAME_ENCOUNTERS = ("seed", "samples", "sampling", "scramblings")
"""What every variant must share with the base for its runs to pair with the base's."""


def table_case(table: dict) -> tuple:
    """(strategy, h_c or None, pilot) of a one-case table (:func:`iter_case_tables`).

    Parameters
    ----------
    table : dict
        The columns of one case.

    Returns
    -------
    tuple
        The case's key.
    """
    h_c = float(table["h_c_m"][0])
    return str(table["strategy"][0]), None if math.isnan(h_c) else h_c, bool(table["pilot"][0])


def check_common_encounters(base: StudyConfig, variants) -> None:
    """ValueError naming the variant and the field unless every variant flies the base's
    encounters (same seed, samples and sampling) and a subset of its cases.

    Parameters
    ----------
    base : StudyConfig
        The base study.
    variants : sequence of (str, StudyConfig)
        The variants by name.
    """
    cases = set(base.cases())
    for name, config in variants:
        for field in SAME_ENCOUNTERS:
            if getattr(config, field) != getattr(base, field):
                raise ValueError(f"variant {name}: {field} = {getattr(config, field)!r} differs "
                                 f"from the base's {getattr(base, field)!r}; its runs would not "
                                 f"pair with the base's")
        extra = set(config.cases()) - cases
        if extra:
            raise ValueError(f"variant {name} has cases the base does not fly: "
                             f"{sorted(str(c) for c in extra)[:3]}")


def scrambling_points(config) -> int:
    """Samples per scrambling of an RQMC study, 0 for plain Monte Carlo: what its paired
    intervals and case summaries need (:func:`windshear.montecarlo.pairing.paired_crash_difference`).

    Parameters
    ----------
    config : StudyConfig
        The study.

    Returns
    -------
    int
    """
    return config.points_per_scrambling if config.sampling == "rqmc" else 0


def pair_with_base(samples_csv, base_samples_csv, cases: list[dict],
                   confidence: float = 0.95, points_per_scrambling: int = 0) -> None:
    """Add ``vs_base`` (the paired P(crash) difference, this study minus the base) to each case
    summary of a study, in place; the study's cases are a subset of the base's, in its order.

    Parameters
    ----------
    samples_csv, base_samples_csv : str or pathlib.Path
        The two per-run tables.
    cases : list of dict
        The study's case summaries (:func:`streamed_case_summaries`), in its case order.
    confidence : float
        Level of the intervals.
    points_per_scrambling : int
        0 for plain Monte Carlo, else the RQMC study's samples per scrambling
        (:func:`scrambling_points`).
    """
    base_tables = iter_case_tables(base_samples_csv)
    for case, table in zip(cases, iter_case_tables(samples_csv)):
        key = table_case(table)
        for base_table in base_tables:
            if table_case(base_table) == key:
                break
        else:
            raise ValueError(f"case {key} is not in {base_samples_csv} (or not in its order)")
        case["vs_base"] = paired_crash_difference(table, base_table, confidence,
                                                  points_per_scrambling)


def run_variants(variants, out_dir, confidence: float = 0.95, base_folder=None,
                 **study_options) -> list[dict]:
    """Run each variant's study in ``out_dir/NAME`` and pair its cases with the base's.

    Parameters
    ----------
    variants : sequence of (str, StudyConfig)
        Sub-folder names and studies; the first is the base unless ``base_folder`` is given.
    out_dir : str or pathlib.Path
        The parent folder.
    confidence : float
        Level of the intervals.
    base_folder : str or pathlib.Path, optional
        An existing study folder to pair with instead of running the first variant as the base
        (its samples.csv; the caller vouches that it is the same encounters).
    **study_options
        Passed to :func:`windshear.montecarlo.study.run_study` (threads, chunk_size, backend,
        resume, progress, executor).

    Returns
    -------
    list of dict
        Per variant, in order: ``name``, ``folder`` (Path), ``config``, ``metadata`` (the
        study's) and ``cases`` (summaries, each with ``vs_base``).
    """
    from windshear.montecarlo.study import run_study

    variants = list(variants)
    if base_folder is None:
        check_common_encounters(variants[0][1], variants[1:])
    out_dir = Path(out_dir)
    runs = []
    for name, config in variants:
        folder = out_dir / name
        metadata = run_study(config, folder, **study_options)
        cases = streamed_case_summaries(folder / "samples.csv", confidence,
                                        points_per_scrambling=scrambling_points(config))
        runs.append({"name": name, "folder": folder, "config": config, "metadata": metadata,
                     "cases": cases})
    base_samples = (Path(base_folder) if base_folder is not None else runs[0]["folder"]) \
        / "samples.csv"
    for run in runs:
        pair_with_base(run["folder"] / "samples.csv", base_samples, run["cases"], confidence,
                       scrambling_points(run["config"]))
    return runs
