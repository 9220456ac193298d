"""Statistics of a Monte Carlo study: binomial confidence limits and empirical CDFs.

- Clopper-Pearson: the exact binomial interval, from beta quantiles.
- Anderson-Burstein (the paper's method, its refs. [53, 54]): Poisson limits m for the count c,
  then corrected for the finite n. Lower limit ``m_L / (n - (c - 1)/2 + m_L/2)`` (within 0.1 %
  of the exact limit for n >= 16, c/n <= 1/8, as its authors state; tests/test_statistics.py);
  upper limit ``m_U / (n + (m_U - c)/2)``, our reconstruction from the second-order expansion of
  the exact limit at c = 0 (within 1.3 % of exact over the same range, the test shows). Both
  serve for small probabilities; for c/n > 1/8 use Clopper-Pearson.
- Empirical CDF of h_min (22)-(24) with pointwise Clopper-Pearson limits.
- Paired differences between two cases evaluated on the same samples (common random numbers):
  Tango's score interval and the exact McNemar test.
"""

from __future__ import annotations

import math

import numpy as np
from scipy import optimize, stats

__all__ = [
    "clopper_pearson",
    "anderson_burstein",
    "empirical_cdf",
    "wilson",
    "independent_difference",
    "tango_restricted_b_only",
    "tango_score",
    "paired_table_interval",
    "exact_mcnemar_p",
    "paired_difference",
    "replicate_ratio_interval",
    "mean_interval",
    "variance_ratio",
]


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

    Returns
    -------
    tuple
        (lower, upper).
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

    Returns
    -------
    tuple
        (lower, upper).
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

    Returns
    -------
    dict
        ``h_m`` (the grid), ``cdf``, ``lower`` and ``upper`` on it (numpy arrays), and
        ``n``.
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


def wilson(successes: int, trials: int, confidence: float = 0.95) -> tuple:
    """Wilson's score interval (lower, upper) of a binomial proportion.

    Parameters
    ----------
    successes : int
        Events counted.
    trials : int
        Trials.
    confidence : float
        Two-sided level.

    Returns
    -------
    tuple
        (lower, upper).
    """
    _check(successes, trials)
    if trials == 0:
        return (math.nan, math.nan)
    z = float(stats.norm.ppf(0.5 + confidence / 2))
    p, n = successes / trials, trials
    centre = (p + z * z / (2 * n)) / (1 + z * z / n)
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / (1 + z * z / n)
    return (max(centre - half, 0.0), min(centre + half, 1.0))


def independent_difference(successes_a: int, trials_a: int, successes_b: int, trials_b: int,
                           confidence: float = 0.95) -> dict:
    """P(A) - P(B) of two independent binomial samples with Newcombe's hybrid score interval.

    Method 10 of Newcombe (1998, Stat. Med. 17, 873-890): the Wilson limits of each proportion
    combined by squares, ``(D - sqrt((p_a - l_a)^2 + (u_b - p_b)^2), D + sqrt((u_a - p_a)^2 +
    (p_b - l_b)^2))``; used to compare our estimate with a published one of its own sample size.

    Parameters
    ----------
    successes_a, trials_a, successes_b, trials_b : int
        The two samples.
    confidence : float
        Two-sided level.

    Returns
    -------
    dict
        ``difference``, ``ci`` (lower, upper).
    """
    p_a, p_b = successes_a / trials_a, successes_b / trials_b
    low_a, high_a = wilson(successes_a, trials_a, confidence)
    low_b, high_b = wilson(successes_b, trials_b, confidence)
    difference = p_a - p_b
    return {"difference": difference,
            "ci": (difference - math.hypot(p_a - low_a, high_b - p_b),
                   difference + math.hypot(high_a - p_a, p_b - low_b))}


def tango_restricted_b_only(only_a: int, only_b: int, n: int, delta: float) -> float:
    """The maximum-likelihood P(B only) of a paired table under P(A) - P(B) = delta.

    The positive root of Tango's (1998) quadratic.

    Parameters
    ----------
    only_a, only_b : int
        Discordant counts b (A only) and c (B only).
    n : int
        Pairs.
    delta : float
        The hypothesised difference.

    Returns
    -------
    float
        The restricted estimate of P(B only).
    """
    a2 = 2.0 * n
    b1 = -only_a - only_b + (2.0 * n - only_a + only_b) * delta
    c0 = -only_b * delta * (1.0 - delta)
    return (math.sqrt(max(b1 * b1 - 4.0 * a2 * c0, 0.0)) - b1) / (2.0 * a2)


def tango_score(only_a: int, only_b: int, n: int, delta: float) -> float:
    """Tango's score statistic of H0: P(A) - P(B) = delta for a paired table of n pairs.

    ``(b - c - n delta) / sqrt(n (2 q + delta (1 - delta)))`` with q the restricted maximum-
    likelihood P(B only) under H0; decreasing in delta.

    Parameters
    ----------
    only_a, only_b : int
        Discordant counts b (A only) and c (B only).
    n : int
        Pairs.
    delta : float
        The hypothesised difference, -1 < delta < 1.

    Returns
    -------
    float
        The score statistic (standard normal under H0).
    """
    q = tango_restricted_b_only(only_a, only_b, n, delta)
    excess = only_a - only_b - n * delta
    variance = n * (2.0 * q + delta * (1.0 - delta))
    if variance <= 0.0:
        return 0.0 if excess == 0 else math.copysign(math.inf, excess)
    return excess / math.sqrt(variance)


def paired_table_interval(only_a: int, only_b: int, n: int, confidence: float = 0.95) -> tuple:
    """Tango's score interval of P(A) - P(B) from the discordant counts of n pairs.

    The set of differences that Tango's score test (Tango 1998, Stat. Med. 17, 891-908;
    :func:`tango_score`) does not reject, found by root bracketing. Fagerland, Lydersen and
    Laake (2014, Stat. Med. 33, 2850-2875) recommend it for paired proportions at every n. We
    prefer it to Newcombe's hybrid score interval, the other one they recommend, because our
    strategy comparisons often have discordances on one side only (0 against 89 pairs), where
    Newcombe's exact coverage falls to 0.92 at n = 50 and Tango's stays at 0.95 or above
    (tests/test_statistics.py computes both exactly). Its width is never zero, even with no
    discordant pair.

    Parameters
    ----------
    only_a, only_b : int
        Discordant counts: A only, B only.
    n : int
        Pairs (concordant ones included).
    confidence : float
        Two-sided level.

    Returns
    -------
    tuple
        (lower, upper) of the difference.
    """
    b, c, n = int(only_a), int(only_b), int(n)
    if min(b, c) < 0 or b + c > n:
        raise ValueError(f"need 0 <= only_a + only_b <= n, got {b} + {c} of {n}")
    if n == 0:
        return (math.nan, math.nan)
    z = float(stats.norm.ppf(0.5 + confidence / 2))
    estimate = (b - c) / n
    edge = 1e-12

    def excess(delta, target):
        return tango_score(b, c, n, delta) - target

    lower = -1.0 if excess(-1.0 + edge, z) <= 0.0 else optimize.brentq(
        excess, -1.0 + edge, estimate, args=(z,), xtol=1e-12)
    upper = 1.0 if excess(1.0 - edge, -z) >= 0.0 else optimize.brentq(
        excess, estimate, 1.0 - edge, args=(-z,), xtol=1e-12)
    return (float(lower), float(upper))


def exact_mcnemar_p(only_a: int, only_b: int) -> float:
    """Two-sided exact (conditional) McNemar p-value: the discordant pairs as Binomial(b + c, 1/2).

    Parameters
    ----------
    only_a, only_b : int
        Discordant counts (A only, B only).

    Returns
    -------
    float
        The p-value (1 without discordant pairs).
    """
    discordant = int(only_a) + int(only_b)
    if discordant == 0:
        return 1.0
    return float(stats.binomtest(int(only_a), discordant, 0.5).pvalue)


def paired_difference(events_a, events_b, confidence: float = 0.95) -> dict:
    """Difference P(A) - P(B) of two events observed on the same samples, with its interval.

    The interval is Tango's score interval (:func:`paired_table_interval`), whose coverage holds
    at small n and with few discordant pairs; ``mcnemar_p`` is the exact McNemar
    test of P(A) = P(B).

    Parameters
    ----------
    events_a, events_b : array_like of bool
        The two events on the same samples.
    confidence : float
        Two-sided level.

    Returns
    -------
    dict
        ``difference``, ``ci`` (lower, upper), ``n``, ``only_a``, ``only_b``, ``both``,
        ``mcnemar_p``.
    """
    a = np.asarray(events_a, dtype=bool)
    b = np.asarray(events_b, dtype=bool)
    if a.shape != b.shape:
        raise ValueError("paired events need the same samples")
    n = a.size
    both = int(np.sum(a & b))
    only_a = int(np.sum(a & ~b))
    only_b = int(np.sum(~a & b))
    difference = (only_a - only_b) / n if n else math.nan
    ci = paired_table_interval(only_a, only_b, n, confidence)
    return {"difference": difference, "ci": ci, "n": n, "only_a": only_a, "only_b": only_b,
            "both": both, "mcnemar_p": exact_mcnemar_p(only_a, only_b)}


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


def mean_interval(values, confidence: float = 0.95) -> dict:
    """The mean of independent, identically distributed estimates with Student's t interval
    (K - 1 degrees of freedom): what ``mc rare --repeat K`` reports.

    Parameters
    ----------
    values : array_like of float
        The K estimates (K >= 2 for an interval).
    confidence : float
        Two-sided level.

    Returns
    -------
    dict
        ``mean``, ``ci`` (list; NaN for fewer than 2 estimates), ``se``, ``k``.
    """
    values = np.asarray(values, dtype=float)
    k = values.size
    mean = float(values.mean()) if k else math.nan
    if k < 2:
        return {"mean": mean, "ci": [math.nan, math.nan], "se": math.nan, "k": int(k)}
    se = float(values.std(ddof=1) / math.sqrt(k))
    half = float(stats.t.ppf(0.5 + confidence / 2, k - 1)) * se
    return {"mean": mean, "ci": [mean - half, mean + half], "se": se, "k": int(k)}


def variance_ratio(mc_blocks, rqmc_blocks, confidence: float = 0.95) -> dict:
    """var(MC) / var(RQMC) of block estimates, with its F interval (the QMC variance-ratio
    study, :mod:`windshear.analyses.qmc_gain`).

    Parameters
    ----------
    mc_blocks, rqmc_blocks : array_like
        The R block estimates of each method.
    confidence : float
        Two-sided level.

    Returns
    -------
    dict
        ``ratio``, ``ci`` (list), ``var_mc``, ``var_rqmc``.
    """
    a = np.asarray(mc_blocks, dtype=float)
    b = np.asarray(rqmc_blocks, dtype=float)
    a, b = a[np.isfinite(a)], b[np.isfinite(b)]
    if a.size < 2 or b.size < 2:
        return {"ratio": math.nan, "ci": [math.nan, math.nan], "var_mc": math.nan,
                "var_rqmc": math.nan}
    var_a, var_b = float(np.var(a, ddof=1)), float(np.var(b, ddof=1))
    if var_b == 0.0:
        ratio = math.inf if var_a > 0 else math.nan
        return {"ratio": ratio, "ci": [math.nan, math.nan], "var_mc": var_a, "var_rqmc": var_b}
    ratio = var_a / var_b
    tail = 0.5 - confidence / 2
    # ratio / F has the F(n_a - 1, n_b - 1) law under the null of equal variances
    low = ratio / stats.f.ppf(1 - tail, a.size - 1, b.size - 1)
    high = ratio / stats.f.ppf(tail, a.size - 1, b.size - 1)
    return {"ratio": ratio, "ci": [float(low), float(high)], "var_mc": var_a, "var_rqmc": var_b}
