"""Paired comparison of two cases flown on the same samples (common random numbers)."""

from __future__ import annotations

import numpy as np

from windshear.guidance.outcome import lost
from windshear.montecarlo.heterogeneity import homogeneity_test, paired_moments
from windshear.montecarlo.statistics import (
    exact_mcnemar_p,
    paired_difference,
    paired_table_interval,
)

__all__ = ["paired_crash_difference", "difference_text", "pooled_paired", "pooled_text"]


def paired_crash_difference(table_a: dict, table_b: dict, confidence: float = 0.95) -> dict:
    """P(crash of A) - P(crash of B) over the samples that escaped in both with finite numerics.

    A crash is any lost aircraft (ground contact or loss of control,
    :func:`windshear.guidance.outcome.lost`); the interval is Tango's paired score interval of
    :func:`windshear.montecarlo.statistics.paired_difference`.

    Parameters
    ----------
    table_a, table_b : dict
        Per-run tables of one case each (columns ``sample``, ``status``, ``escaped`` and the
        outcome columns), over the same sample indices.
    confidence : float
        Two-sided level.

    Returns
    -------
    dict
        ``difference``, ``ci`` (a list), ``n`` (paired samples), ``only_a``, ``only_b``, ``both``,
        ``mcnemar_p``.
    """
    order_a = np.argsort(table_a["sample"], kind="stable")
    order_b = np.argsort(table_b["sample"], kind="stable")
    if not np.array_equal(np.asarray(table_a["sample"])[order_a],
                          np.asarray(table_b["sample"])[order_b]):
        raise ValueError("the two cases were not flown on the same samples")
    usable = ((table_a["status"][order_a] == "ok") & (table_b["status"][order_b] == "ok")
              & table_a["escaped"][order_a] & table_b["escaped"][order_b])
    result = paired_difference(lost(table_a)[order_a][usable], lost(table_b)[order_b][usable],
                               confidence)
    return {**result, "ci": list(result["ci"])}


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
