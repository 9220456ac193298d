"""Statistics of a Monte Carlo study: binomial confidence limits and empirical CDFs.

- Clopper-Pearson: the exact binomial interval, from beta quantiles.
- Anderson-Burstein (the paper's method, its refs. [53, 54]): Poisson limits m for the count c,
  then corrected for the finite n. Lower limit ``m_L / (n - (c - 1)/2 + m_L/2)`` (within 0.1 %
  of the exact limit for n >= 16, c/n <= 1/8, as its authors state; tests/test_statistics.py);
  upper limit ``m_U / (n + (m_U - c)/2)``, our reconstruction from the second-order expansion of
  the exact limit at c = 0 (within 1.3 % of exact over the same range, the test shows). Both
  serve for small probabilities; for c/n > 1/8 use Clopper-Pearson.
- Empirical CDF of h_min (22)-(24) with pointwise Clopper-Pearson limits.
- Paired differences between two cases evaluated on the same samples (common random numbers).
"""

from __future__ import annotations

import math

import numpy as np
from scipy import stats


def _check(successes, trials):
    if trials < 0 or successes < 0 or successes > trials:
        raise ValueError(f"need 0 <= successes <= trials, got {successes} of {trials}")


def clopper_pearson(successes: int, trials: int, confidence: float = 0.95) -> tuple:
    """Exact two-sided binomial interval (lower, upper).

    Parameters
    ----------
    successes : int
        Events counted.
    trials : int
        Trials.
    confidence : float
        Two-sided level.
    """
    _check(successes, trials)
    if trials == 0:
        return (math.nan, math.nan)
    alpha = 1.0 - confidence
    lower = 0.0 if successes == 0 else stats.beta.ppf(alpha / 2, successes, trials - successes + 1)
    upper = 1.0 if successes == trials else stats.beta.ppf(1 - alpha / 2, successes + 1,
                                                           trials - successes)
    return (float(lower), float(upper))


def anderson_burstein(successes: int, trials: int, confidence: float = 0.95) -> tuple:
    """Two-sided (lower, upper) limits by the Poisson approximation of Anderson and Burstein.

    Parameters
    ----------
    successes : int
        Events counted.
    trials : int
        Trials.
    confidence : float
        Two-sided level.
    """
    _check(successes, trials)
    if trials == 0:
        return (math.nan, math.nan)
    alpha = 1.0 - confidence
    c, n = successes, trials
    m_upper = stats.chi2.ppf(1 - alpha / 2, 2 * (c + 1)) / 2.0
    upper = m_upper / (n + (m_upper - c) / 2.0)
    if c == 0:
        lower = 0.0
    else:
        m_lower = stats.chi2.ppf(alpha / 2, 2 * c) / 2.0
        lower = m_lower / (n - (c - 1) / 2.0 + m_lower / 2.0)
    return (float(max(lower, 0.0)), float(min(upper, 1.0)))


def empirical_cdf(values, grid, confidence: float = 0.95) -> dict:
    """F(h) = P(h_min <= h) on ``grid`` with pointwise Clopper-Pearson limits.

    Parameters
    ----------
    values : array_like
        The sample (may hold -inf).
    grid : array_like
        Where to evaluate F.
    confidence : float
        Two-sided level of the pointwise limits.
    """
    values = np.asarray(values, dtype=float)
    values = values[~np.isnan(values)]  # -inf (a lost aircraft) is below every h
    n = values.size
    sorted_values = np.sort(values)
    counts = np.searchsorted(sorted_values, np.asarray(grid, dtype=float), side="right")
    limits = np.array([clopper_pearson(int(k), n, confidence) for k in counts]) if n else \
        np.full((len(grid), 2), np.nan)
    return {"h_m": np.asarray(grid, dtype=float), "cdf": counts / n if n else counts * np.nan,
            "lower": limits[:, 0], "upper": limits[:, 1], "n": n}


def paired_difference(events_a, events_b, confidence: float = 0.95) -> dict:
    """Difference P(A) - P(B) of two events observed on the same samples, with its interval.

    Uses the paired (McNemar) variance ``(b + c - (b - c)^2 / n) / n^2`` of the discordant
    counts b (A only) and c (B only) with a normal quantile; exact when discordances are many,
    approximate when they are few (the counts are reported so a reader can judge).

    Parameters
    ----------
    events_a, events_b : array_like of bool
        The two events on the same samples.
    confidence : float
        Two-sided level.
    """
    a = np.asarray(events_a, dtype=bool)
    b = np.asarray(events_b, dtype=bool)
    if a.shape != b.shape:
        raise ValueError("paired events need the same samples")
    n = a.size
    only_a = int(np.sum(a & ~b))
    only_b = int(np.sum(~a & b))
    difference = (only_a - only_b) / n if n else math.nan
    variance = (only_a + only_b - (only_a - only_b) ** 2 / n) / n**2 if n else math.nan
    z = stats.norm.ppf(0.5 + confidence / 2)
    half = z * math.sqrt(max(variance, 0.0)) if n else math.nan
    return {"difference": difference, "ci": (difference - half, difference + half), "n": n,
            "only_a": only_a, "only_b": only_b}


def replicate_ratio_interval(events, counted, replicate, confidence: float = 0.95) -> dict:
    """``sum(events) / sum(counted)`` with its interval from independent replicates.

    For randomised QMC: each run belongs to one of R independent, identically distributed
    replicates (scramblings). The estimate is the pooled ratio; its standard error comes from
    the R linearised replicate residuals ``(E_r - p N_r) / mean(N)`` (the delta method for a
    ratio, which P(crash) per escape is), and the interval uses Student's t with R - 1 degrees
    of freedom. Clipped to [0, 1] when the events are 0/1.

    Parameters
    ----------
    events : array_like of float
        Per run, the event (0/1) or a paired difference of events (-1, 0, 1).
    counted : array_like of bool
        Per run, whether it is in the denominator (escaped, finite).
    replicate : array_like of int
        Per run, its replicate (0 .. R - 1).
    confidence : float
        Two-sided level.

    Returns
    -------
    dict
        ``p``, ``ci`` (list), ``se``, ``replicates``.
    """
    counted = np.asarray(counted, dtype=bool)
    events = np.where(counted, np.asarray(events, dtype=float), 0.0)
    replicate = np.asarray(replicate, dtype=int)
    labels, index = np.unique(replicate, return_inverse=True)
    r = labels.size
    total_events = np.bincount(index, weights=events, minlength=r)
    total_counted = np.bincount(index, weights=counted.astype(float), minlength=r)
    n = total_counted.sum()
    if n == 0 or r < 2:
        return {"p": math.nan, "ci": [math.nan, math.nan], "se": math.nan, "replicates": int(r)}
    p = total_events.sum() / n
    residuals = (total_events - p * total_counted) / (n / r)
    se = float(np.std(residuals, ddof=1) / math.sqrt(r))
    half = float(stats.t.ppf(0.5 + confidence / 2, r - 1)) * se
    low, high = p - half, p + half
    if np.all((events == 0.0) | (events == 1.0)):
        low, high = max(low, 0.0), min(high, 1.0)
    return {"p": float(p), "ci": [float(low), float(high)], "se": se, "replicates": int(r)}
