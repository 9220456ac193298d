"""Is an effect the same on every seed? Cochran's Q with the variance pooled under homogeneity.

Each seed of a study estimates an effect as the mean of a per-run score: ``e_a - e_b`` (in
{-1, 0, 1}) for a paired difference of two cases, the event itself (0 or 1) for a probability,
the difference of two paired differences for an interaction. Independent seeds of one
configuration draw their runs from one population, so under homogeneity every run's score has
one law, and the seeds' means differ only by sampling. The statistic is

    Q = sum_i n_i (m_i - m)^2 / s^2,

with ``m_i`` and ``n_i`` seed i's mean and runs, ``m`` the pooled mean and ``s^2`` the pooled
variance of the scores about ``m``; under homogeneity Q is chi-square with k - 1 degrees of
freedom for k seeds. It is Cochran's Q of meta-analysis with the one variance the null hypothesis
implies, instead of each seed's own: a seed with no discordant pair has zero variance of its
own and would get an infinite weight, while the pooled variance stays finite. For 0/1 scores the
statistic is Pearson's chi-square of the 2 x k table of seeds and outcomes. Its size at the
study's sizes (and with few discordant pairs) is checked by simulation in
``tests/test_heterogeneity.py``.
"""

from __future__ import annotations

import math

import numpy as np
from scipy import stats

METHOD = ("Cochran's Q of the per-seed means against the pooled mean, variance pooled under "
          "homogeneity, chi-square with k - 1 degrees of freedom")
"""How :func:`homogeneity_test` decides (recorded with every result)."""


def homogeneity_test(counts, means, variances) -> dict:
    """Test that k seeds' mean scores estimate one mean (module docstring).

    Parameters
    ----------
    counts : array_like of int
        Runs n_i of each seed.
    means : array_like of float
        Mean score m_i of each seed.
    variances : array_like of float
        Variance of the scores within each seed, about its own mean (divisor n_i).

    Returns
    -------
    dict
        ``q``, ``df`` (k - 1), ``p`` (1 when there is a single seed or every score is the same)
        and ``method``.
    """
    n = np.asarray(counts, dtype=float)
    m = np.asarray(means, dtype=float)
    v = np.asarray(variances, dtype=float)
    keep = n > 0
    n, m, v = n[keep], m[keep], v[keep]
    k = int(n.size)
    if k < 2:
        return {"q": 0.0, "df": max(k - 1, 0), "p": 1.0, "method": METHOD}
    total = n.sum()
    pooled_mean = float((n * m).sum() / total)
    between = float((n * (m - pooled_mean) ** 2).sum())
    # the pooled variance about the pooled mean: within-seed plus between-seed scatter
    pooled_variance = float((n * v).sum() + between) / total
    if pooled_variance <= 0.0 or not math.isfinite(pooled_variance):
        return {"q": 0.0, "df": k - 1, "p": 1.0, "method": METHOD}
    q = between / pooled_variance
    return {"q": q, "df": k - 1, "p": float(stats.chi2.sf(q, k - 1)), "method": METHOD}


def paired_moments(only_a: int, only_b: int, n: int) -> tuple:
    """(n, mean, variance) of the score ``e_a - e_b`` from a paired table's discordant counts.

    Parameters
    ----------
    only_a, only_b : int
        Runs with the event in a only, in b only.
    n : int
        Paired runs.

    Returns
    -------
    tuple
        (n, mean, variance about the mean, divisor n).
    """
    if n <= 0:
        return 0, math.nan, math.nan
    mean = (only_a - only_b) / n
    return n, mean, (only_a + only_b) / n - mean * mean


def binomial_moments(events: int, n: int) -> tuple:
    """(n, mean, variance) of a 0/1 score with ``events`` ones in ``n``.

    Parameters
    ----------
    events, n : int
        Ones and runs.

    Returns
    -------
    tuple
        (n, p, p (1 - p)).
    """
    if n <= 0:
        return 0, math.nan, math.nan
    p = events / n
    return n, p, p * (1.0 - p)


def pooled_proportion(events, runs, confidence: float = 0.95) -> dict:
    """One probability pooled over independent seeds: the events and runs add, with the
    Clopper-Pearson interval of the sums and the heterogeneity of the seeds' estimates.

    Parameters
    ----------
    events, runs : sequence of int
        Each seed's events and runs.
    confidence : float
        Two-sided level of the interval.

    Returns
    -------
    dict
        ``p``, ``ci`` (list), ``events``, ``n`` and ``heterogeneity``
        (:func:`homogeneity_test`).
    """
    from windshear.montecarlo.statistics import clopper_pearson

    k, n = int(sum(events)), int(sum(runs))
    return {"p": k / n if n else math.nan, "ci": list(clopper_pearson(k, n, confidence)),
            "events": k, "n": n,
            "heterogeneity": homogeneity_test(*zip(*[binomial_moments(e, r)
                                                     for e, r in zip(events, runs)]))}


__all__ = ["METHOD", "binomial_moments", "homogeneity_test", "paired_moments",
           "pooled_proportion"]
