"""The paper's conclusions from evidence pooled over independent seeds of one study.

A verdict per seed at a simultaneous level cannot decide a cell whose difference is small
against one seed's sampling error, and a count of seeds that agree is no statistic. Here the
seeds' runs are pooled instead:

- **Pooled cells.** Seeds of one configuration draw independent runs from one population, so the
  runs of k seeds are one sample k times as large. Paired cells pool their pairs (the discordant
  counts add; Tango's interval and the exact McNemar test on the sums), probabilities their
  runs, interactions their per-run scores; every cell is then the same test as on one seed
  (:mod:`windshear.analyses.hypotheses`), at the same simultaneous level, and the conclusion's
  verdict is the pooled one. Equivalence is claimed only when the pooled interval lies inside the
  margin (two one-sided tests).
- **Heterogeneity.** Each cell's per-seed estimates are tested for one common value
  (:func:`windshear.montecarlo.heterogeneity.homogeneity_test`); a conclusion is *stable* when
  no cell rejects at the family-wise level, Bonferroni over its cells.
- **What may be pooled.** Folders of one configuration (apart from the seed and the number of
  samples), one model (fingerprint, or version where none is recorded) and plain Monte Carlo;
  each seed once. :func:`check_poolable` refuses anything else, naming the field.
"""

from __future__ import annotations

import pandas as pd

from windshear.analyses.conclusions import CONFIDENCE, EQUIVALENCE_MARGIN, check_study
from windshear.analyses.hypotheses import StudyCases
from windshear.montecarlo.heterogeneity import (
    METHOD,
    binomial_moments,
    homogeneity_test,
    paired_moments,
)

IGNORED_FIELDS = (("study", "seed"), ("study", "samples"))
"""Configuration fields in which seeds of one study may differ."""


class PoolingError(ValueError):
    """Folders that cannot be pooled as seeds of one study (the message names the field)."""


def _flat(table: dict, prefix: str = "") -> dict:
    flat = {}
    for key, value in table.items():
        name = f"{prefix}{key}"
        if isinstance(value, dict):
            flat.update(_flat(value, f"{name}."))
        else:
            flat[name] = value
    return flat


def _comparable_configuration(metadata: dict) -> dict:
    flat = _flat(metadata.get("configuration", {}))
    for section, key in IGNORED_FIELDS:
        flat.pop(f"{section}.{key}", None)
    return flat


def _first_difference(a: dict, b: dict) -> str | None:
    for key in sorted(set(a) | set(b)):
        if a.get(key, "<absent>") != b.get(key, "<absent>"):
            return key
    return None


def _resolved_difference(a: dict, b: dict) -> str | None:
    """The first field of the resolved study (defaults filled in, seed and samples aside) in
    which two folders differ: a table written out in one and left to its defaults in the other
    is the same study."""
    from dataclasses import fields

    from windshear.study.config import config_from_dict

    studies = [config_from_dict(m.get("configuration", {})).replace(seed=0, samples=1)
               for m in (a, b)]
    for item in fields(studies[0]):
        if item.compare and getattr(studies[0], item.name) != getattr(studies[1], item.name):
            return item.name
    return None


def _refuse_kind(name: str, metadata: dict) -> None:
    if "design" in metadata:
        raise PoolingError(f"{name} is a sensitivity-design study (metadata field 'design'): its "
                           f"rows are a Saltelli design, not the paper study's random samples")
    method = metadata.get("sampling", {}).get("method", "mc")
    if method != "mc":
        raise PoolingError(f"{name} was sampled with sampling.method = {method!r}; the paired "
                           f"tests need independent pairs (sampling = \"mc\")")


def check_poolable(metadatas: dict) -> None:
    """Refuse folders that are not independent seeds of one study, naming the field.

    Parameters
    ----------
    metadatas : dict
        Folder name -> its ``metadata.json``.

    Raises
    ------
    PoolingError
        On a sensitivity design or an RQMC study, a seed given twice, or a configuration,
        model or airframe that differs from the first folder's.
    """
    seen = {}
    names = list(metadatas)
    for name in names:
        metadata = metadatas[name]
        _refuse_kind(name, metadata)
        seed = metadata.get("seed")
        if seed in seen:
            raise PoolingError(f"{seen[seed]} and {name} have the same seed ({seed}): their runs "
                               f"are the same samples, not independent evidence")
        seen[seed] = name
    first = metadatas[names[0]]
    for name in names[1:]:
        other = metadatas[name]
        field = _resolved_difference(first, other)
        if field is not None:
            raw = _first_difference(_comparable_configuration(first),
                                    _comparable_configuration(other))
            # the raw field is named only where it is the resolved field's own table
            where = (f" (configuration field {raw!r})" if raw and raw.split(".")[0] == field
                     else "")
            raise PoolingError(f"{names[0]} and {name} differ in the study's {field!r}{where}; "
                               f"only seeds of one study are pooled")
        # the fingerprint decides where both record one (a release that moves no number keeps
        # it); before 0.11 only the version can tell the models apart
        both = first.get("model_fingerprint") and other.get("model_fingerprint")
        model = "model_fingerprint" if both else "windshear_version"
        for key in ("model_fingerprint", model, "airframe", "plugin_strategies"):
            if first.get(key) != other.get(key):
                raise PoolingError(f"{names[0]} and {name} differ in {key!r} ({first.get(key)!r} "
                                   f"against {other.get(key)!r}): they come from other models")


def pooled_frame(frames: dict) -> pd.DataFrame:
    """The runs of several seeds as one study: each seed's sample indices shifted past the
    previous seed's, so pairs stay pairs within a seed and never match across seeds.

    Parameters
    ----------
    frames : dict
        Folder name -> per-run table (:func:`windshear.montecarlo.load_study_frame`).

    Returns
    -------
    pandas.DataFrame
        The pooled table; its ``attrs["windshear"]`` holds the first folder's metadata with the
        list of pooled ``seeds``.
    """
    shifted, offset = [], 0
    for frame in frames.values():
        part = frame.copy()
        part["sample"] = part["sample"].astype("int64") + offset
        offset = int(part["sample"].max()) + 1 if len(part) else offset
        shifted.append(part)
    pooled = pd.concat(shifted, ignore_index=True)
    first = next(iter(frames.values())).attrs.get("windshear", {})
    pooled.attrs["windshear"] = {**first, "seeds": [f.attrs.get("windshear", {}).get("seed")
                                                    for f in frames.values()]}
    return pooled


def cell_moments(cell: dict) -> tuple:
    """(n, mean, variance) of the per-run score behind a cell, from what the cell records.

    Parameters
    ----------
    cell : dict
        A cell of :mod:`windshear.analyses.hypotheses` (or of Fig. 11).

    Returns
    -------
    tuple
        Runs, mean score and its variance about the mean (divisor n).
    """
    if "only_a" in cell:
        return paired_moments(cell["only_a"], cell["only_b"], cell["n"])
    if "score_variance" in cell:
        return cell["n"], cell["difference"], cell["score_variance"]
    return binomial_moments(cell["events"], cell["n"])


def cell_heterogeneity(per_seed_cells: list) -> dict:
    """The homogeneity test of one cell over the seeds.

    Parameters
    ----------
    per_seed_cells : list of dict
        The same cell on each seed.

    Returns
    -------
    dict
        :func:`windshear.montecarlo.heterogeneity.homogeneity_test`'s result with the per-seed
        ``differences``.
    """
    moments = [cell_moments(cell) for cell in per_seed_cells]
    result = homogeneity_test(*zip(*moments))
    result["differences"] = [cell["difference"] for cell in per_seed_cells]
    return result


def conclusion_heterogeneity(pooled_parts: list, per_seed_parts: list, confidence: float) -> dict:
    """Attach each cell's heterogeneity to the pooled cells; the conclusion's Bonferroni p.

    Parameters
    ----------
    pooled_parts : list of dict
        The conclusion's parts on the pooled runs (changed in place: each cell gains
        ``heterogeneity``).
    per_seed_parts : list of list of dict
        Its parts on each seed, in the same order.
    confidence : float
        The family-wise level.

    Returns
    -------
    dict
        ``p`` (Bonferroni over the cells: m times the smallest p, at most 1; None for a single
        seed), ``method``, ``cells`` (m), ``significant`` (p below 1 - confidence).
    """
    if len(per_seed_parts) < 2:
        return {"p": None, "method": "one seed: heterogeneity cannot be tested", "cells": 0,
                "significant": False}
    p_values = []
    for k, part in enumerate(pooled_parts):
        for j, cell in enumerate(part["cells"]):
            cell["heterogeneity"] = cell_heterogeneity([parts[k]["cells"][j]
                                                        for parts in per_seed_parts])
            p_values.append(cell["heterogeneity"]["p"])
    m = len(p_values)
    p = min(1.0, m * min(p_values)) if p_values else 1.0
    return {"p": p, "method": f"{METHOD}; Bonferroni over the conclusion's {m} cells",
            "cells": m, "significant": p < 1.0 - confidence}


def pooled_conclusions(frames: dict, confidence: float = CONFIDENCE,
                       margin: float = EQUIVALENCE_MARGIN, extra=None) -> tuple:
    """Every conclusion on each seed and on the pooled runs, with its heterogeneity.

    Parameters
    ----------
    frames : dict
        Folder name -> per-run table.
    confidence : float
        Family-wise level of each part.
    margin : float
        Equivalence margin.
    extra : callable, optional
        ``extra(name or None)`` -> further conclusions for that seed (None: pooled), e.g. Fig. 11.

    Returns
    -------
    tuple
        (per-seed results ``{name: {id: conclusion}}``, pooled ``{id: conclusion}``), the pooled
        conclusions carrying ``heterogeneity`` and their cells theirs.
    """
    per_seed = {}
    for name, frame in frames.items():
        results = check_study(StudyCases(frame), confidence, margin)
        results += list(extra(name)) if extra is not None else []
        per_seed[name] = {r["id"]: r for r in results}
    pooled_results = check_study(StudyCases(pooled_frame(frames)), confidence, margin)
    pooled_results += list(extra(None)) if extra is not None else []
    pooled = {r["id"]: r for r in pooled_results}
    for identifier, conclusion in pooled.items():
        conclusion["heterogeneity"] = conclusion_heterogeneity(
            conclusion["parts"], [seed[identifier]["parts"] for seed in per_seed.values()],
            confidence)
    return per_seed, pooled


__all__ = [
    "IGNORED_FIELDS",
    "cell_heterogeneity",
    "cell_moments",
    "check_poolable",
    "conclusion_heterogeneity",
    "pooled_conclusions",
    "pooled_frame",
    "PoolingError",
]
