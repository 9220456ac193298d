"""Paired comparison of two cases flown on the same samples (common random numbers)."""

from __future__ import annotations

import numpy as np

from windshear.guidance.outcome import lost
from windshear.montecarlo.heterogeneity import homogeneity_test, paired_moments
from windshear.montecarlo.statistics import (
    exact_mcnemar_p,
    paired_difference,
    paired_table_interval,
    replicate_ratio_interval,
)

__all__ = ["paired_crash_difference", "difference_text", "pooled_paired", "pooled_text"]


def paired_crash_difference(table_a: dict, table_b: dict, confidence: float = 0.95,
                            points_per_scrambling: int = 0) -> dict:
    """P(crash of A) - P(crash of B) over the samples that escaped in both with finite numerics.

    A crash is any lost aircraft (ground contact or loss of control,
    :func:`windshear.guidance.outcome.lost`). For plain Monte Carlo the pairs are independent:
    the interval is Tango's paired score interval of
    :func:`windshear.montecarlo.statistics.paired_difference`, with the exact McNemar test. For
    randomised QMC (``points_per_scrambling`` > 0) the pairs of one scrambling are not
    independent, so neither applies: each scrambling gives its own paired difference, and the
    interval is Student's t over the R scramblings
    (:func:`windshear.montecarlo.statistics.replicate_ratio_interval`, the construction of the
    report's RQMC intervals); ``mcnemar_p`` is then None and the interval alone decides a verdict.

    Parameters
    ----------
    table_a, table_b : dict
        Per-run tables of one case each (columns ``sample``, ``status``, ``escaped`` and the
        outcome columns), over the same sample indices.
    confidence : float
        Two-sided level.
    points_per_scrambling : int
        0 for plain Monte Carlo; for an RQMC study, its samples per scrambling (sample ``i``
        belongs to scrambling ``i // points_per_scrambling``).

    Returns
    -------
    dict
        ``difference``, ``ci`` (a list), ``n`` (paired samples), ``only_a``, ``only_b``, ``both``,
        ``mcnemar_p``; under RQMC ``mcnemar_p`` is None, and ``scramblings`` and ``interval``
        say how ``ci`` was made.
    """
    order_a = np.argsort(table_a["sample"], kind="stable")
    order_b = np.argsort(table_b["sample"], kind="stable")
    samples = np.asarray(table_a["sample"])[order_a]
    if not np.array_equal(samples, np.asarray(table_b["sample"])[order_b]):
        raise ValueError("the two cases were not flown on the same samples")
    usable = ((table_a["status"][order_a] == "ok") & (table_b["status"][order_b] == "ok")
              & table_a["escaped"][order_a] & table_b["escaped"][order_b])
    a, b = lost(table_a)[order_a][usable], lost(table_b)[order_b][usable]
    result = paired_difference(a, b, confidence)
    result = {**result, "ci": list(result["ci"])}
    if points_per_scrambling:
        replicate = samples[usable].astype(int) // points_per_scrambling
        over = replicate_ratio_interval(a.astype(float) - b, np.ones(a.size, bool), replicate,
                                        confidence)
        result.update(ci=over["ci"], mcnemar_p=None, scramblings=over["replicates"],
                      interval="student-t over the RQMC scramblings")
    return result


def difference_text(paired: dict, digits: int = 3) -> str:
    """A paired difference as a table cell: ``+0.012 [-0.010, +0.034]``, with ``*`` appended
    when its interval excludes 0.

    Parameters
    ----------
    paired : dict
        With ``difference`` (or ``mean``) and ``ci`` (:func:`paired_crash_difference`,
        :func:`windshear.montecarlo.statistics.mean_interval`).
    digits : int
        Decimals.

    Returns
    -------
    str
        The cell.
    """
    value = paired["difference"] if "difference" in paired else paired["mean"]
    low, high = paired["ci"]
    star = "*" if low > 0 or high < 0 else ""
    return f"{value:+.{digits}f} [{low:+.{digits}f}, {high:+.{digits}f}]{star}"


def pooled_paired(per_seed: list, confidence: float = 0.95) -> dict:
    """One paired difference pooled over independent seeds: the discordant counts and pairs add,
    Tango's interval and the exact McNemar test on the sums, and the heterogeneity of the seeds'
    differences (:func:`windshear.montecarlo.heterogeneity.homogeneity_test`).

    Parameters
    ----------
    per_seed : list of dict
        Each seed's :func:`paired_crash_difference` (``only_a``, ``only_b``, ``n``).
    confidence : float
        Two-sided level of the interval.

    Returns
    -------
    dict
        ``difference``, ``ci``, ``n``, ``only_a``, ``only_b``, ``mcnemar_p``, ``seeds`` and
        ``heterogeneity`` (``q``, ``df``, ``p``, ``method``).
    """
    only_a = sum(int(d["only_a"]) for d in per_seed)
    only_b = sum(int(d["only_b"]) for d in per_seed)
    n = sum(int(d["n"]) for d in per_seed)
    moments = [paired_moments(d["only_a"], d["only_b"], d["n"]) for d in per_seed]
    return {"difference": (only_a - only_b) / n if n else float("nan"),
            "ci": list(paired_table_interval(only_a, only_b, n, confidence)), "n": n,
            "only_a": only_a, "only_b": only_b, "mcnemar_p": exact_mcnemar_p(only_a, only_b),
            "seeds": len(per_seed), "confidence": confidence,
            "heterogeneity": homogeneity_test(*zip(*moments))}


def pooled_text(pooled: dict, digits: int = 3, heterogeneity: bool = True) -> str:
    """A pooled paired difference as a table cell: the difference, its interval (``*`` when it
    excludes 0 and the exact McNemar test rejects at the same level) and the heterogeneity p.

    Parameters
    ----------
    pooled : dict
        :func:`pooled_paired`'s result.
    digits : int
        Decimals.
    heterogeneity : bool
        Add the seeds' heterogeneity p.

    Returns
    -------
    str
        ``+0.012 [-0.010, +0.034]* (het. p 0.41)``.
    """
    low, high = pooled["ci"]
    decided = (low > 0 or high < 0) and pooled["mcnemar_p"] < 1 - pooled["confidence"]
    text = (f"{pooled['difference']:+.{digits}f} [{low:+.{digits}f}, {high:+.{digits}f}]"
            f"{'*' if decided else ''}")
    return f"{text} (het. p {pooled['heterogeneity']['p']:.2f})" if heterogeneity else text
