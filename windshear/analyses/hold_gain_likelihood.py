"""How likely the paper's published altitude-guidance outcomes are under a candidate of hold gains.

The paper's outcomes are data with their own sampling error; ours are Monte Carlo estimates with
theirs. For a candidate theta, the deviance ``D(theta) = -2 log L(theta)`` adds three terms:

- **Fig. 6** (pilots, P(h_min < 40 m) at h_c = 30 and 100 m: 1.0 and 0.45). Gaussian: the paper's
  estimate from about 500 runs has the binomial variance ``p* (1 - p*) / 500`` (with
  ``p* = (k* + 1/2) / (500 + 1)``, finite at 1.0) plus its two-decimal rounding (uniform,
  variance ``0.005^2 / 3``); ours has the covariance of the two indicators over the same samples
  (common random numbers: the targets are correlated). ``D = r' (S_paper + S_ours)^-1 r`` with r
  the differences.
- **Fig. 10** (no pilot: P(crash) falls as h_c falls). A qualitative observation, scored as the
  probability that the paper would see a non-negative least-squares slope of P(crash) on h_c:
  ``D = -2 log Phi(slope / sqrt(se_ours^2 + se_paper^2))``. Our slope's error comes from the
  per-sample slopes (the ten cases are flown on the same samples); the paper's from independent
  binomial cases of 500 runs at our probabilities.
- **Fig. 11** (the mean pilot at h_c = 50 m: (2, 2) recovers, (2, 3) and (3, 2) crash). Each is
  one Bernoulli observation of the encounter's crash probability over the pilot's noise, which
  we estimate from M noise seeds as ``(k + 1/2) / (M + 1)``: ``D = -2 sum log q^y (1 - q)^(1-y)``.
  Without the pilot the outcomes are deterministic: they are reported, not scored.

Over a grid of candidates with a flat prior, the posterior weights are ``exp(-D / 2)``
normalised; the chosen candidate is the most probable and the consistent region is the 95 %
credible set (the most probable candidates holding 95 % of the posterior). The statistics are
kept as sums (:func:`moments`), so repetitions on independent seeds pool exactly.
"""

from __future__ import annotations

import math

import numpy as np
from scipy import stats

__all__ = [
    "PAPER_RUNS",
    "ROUNDING_VARIANCE",
    "CREDIBLE_MASS",
    "moments",
    "pool",
    "fig6_deviance",
    "slope_weights",
    "fig10_deviance",
    "fig11_deviance",
    "posterior",
    "credible_set",
]

PAPER_RUNS = 500
"""Runs behind each of the paper's estimates (Sec. VI: about 500 per strategy and h_c)."""
ROUNDING_VARIANCE = 0.005 ** 2 / 3.0
"""Variance of a two-decimal value's rounding (uniform over one last digit)."""
CREDIBLE_MASS = 0.95


def moments(events) -> dict:
    """Sufficient statistics of indicator rows over common samples: n, sums and cross sums.

    Parameters
    ----------
    events : array_like (m, n)
        m indicators (0/1, or any per-sample values) over the same n samples.

    Returns
    -------
    dict
        ``n``, ``sum`` and ``cross`` (lists).
    """
    x = np.atleast_2d(np.asarray(events, dtype=float))
    return {"n": int(x.shape[1]), "sum": x.sum(axis=1).tolist(), "cross": (x @ x.T).tolist()}


def pool(first: dict, second: dict) -> dict:
    """The statistics of two independent sets of samples together.

    Parameters
    ----------
    first, second : dict
        :func:`moments` (or nested dicts of them, and counts), with the same keys.

    Returns
    -------
    dict
        The pooled statistics.
    """
    if isinstance(first, dict):
        return {key: pool(first[key], second[key]) for key in first}
    if isinstance(first, list):
        return [pool(a, b) for a, b in zip(first, second)]
    return first + second


def _mean_and_covariance(moment: dict) -> tuple:
    n = moment["n"]
    mean = np.asarray(moment["sum"]) / n
    second = np.asarray(moment["cross"]) / n
    covariance = (second - np.outer(mean, mean)) * n / max(n - 1, 1)
    return mean, covariance / n


def fig6_deviance(moment: dict, targets) -> float:
    """Fig. 6's term: the Gaussian deviance of our P(h_min < 40 m) against the paper's.

    Parameters
    ----------
    moment : dict
        :func:`moments` of the below-40 m indicators, one row per target.
    targets : sequence of float
        The paper's values, in the same order.

    Returns
    -------
    float
        The deviance.
    """
    ours, covariance = _mean_and_covariance(moment)
    paper = np.asarray(targets, dtype=float)
    smoothed = (np.round(paper * PAPER_RUNS) + 0.5) / (PAPER_RUNS + 1.0)
    paper_variance = smoothed * (1.0 - smoothed) / PAPER_RUNS + ROUNDING_VARIANCE
    residual = ours - paper
    return float(residual @ np.linalg.solve(covariance + np.diag(paper_variance), residual))


def slope_weights(altitudes_m) -> np.ndarray:
    """Weights w with slope = sum w_h p_h, the least-squares slope of p on h (per m).

    Parameters
    ----------
    altitudes_m : sequence of float
        The commanded altitudes.

    Returns
    -------
    numpy.ndarray
        The weights, per m.
    """
    x = np.asarray(altitudes_m, dtype=float) - np.mean(altitudes_m)
    return x / np.sum(x ** 2)


def fig10_deviance(trend: dict, altitudes_m) -> dict:
    """Fig. 10's term from the per-sample slopes of the no-pilot crashes on h_c.

    Parameters
    ----------
    trend : dict
        ``slope``: :func:`moments` of the per-sample slopes; ``crashes``: :func:`moments` of the
        crash indicators, one row per altitude (same samples).
    altitudes_m : sequence of float
        The altitudes, in the rows' order.

    Returns
    -------
    dict
        ``slope_per_m``, ``se`` and ``deviance``.
    """
    slope, variance = _mean_and_covariance(trend["slope"])
    crashes = np.asarray(trend["crashes"]["sum"]) / trend["crashes"]["n"]
    paper_variance = np.sum(slope_weights(altitudes_m) ** 2 * crashes * (1 - crashes)) / PAPER_RUNS
    se = math.sqrt(float(variance[0, 0]) + paper_variance)
    z = float(slope[0]) / se if se > 0 else (math.inf if slope[0] >= 0 else -math.inf)
    return {"slope_per_m": float(slope[0]), "se": se,
            "deviance": max(0.0, float(-2.0 * stats.norm.logcdf(z)))}


def fig11_deviance(crashes, runs, observed) -> float:
    """Fig. 11's term: the paper's outcomes as Bernoulli draws of our crash probabilities.

    Parameters
    ----------
    crashes : sequence of int
        Our crashes of each encounter over its noise seeds.
    runs : int
        Noise seeds per encounter.
    observed : sequence of int
        The paper's outcome of each encounter (1 crash, 0 recovers).

    Returns
    -------
    float
        The deviance.
    """
    q = (np.asarray(crashes, dtype=float) + 0.5) / (runs + 1.0)
    y = np.asarray(observed, dtype=float)
    return float(-2.0 * np.sum(y * np.log(q) + (1 - y) * np.log(1 - q)))


def posterior(deviances) -> np.ndarray:
    """Posterior weights over a grid of candidates with a flat prior.

    Parameters
    ----------
    deviances : sequence of float
        D of each candidate.

    Returns
    -------
    numpy.ndarray
        Weights summing to 1.
    """
    d = np.asarray(deviances, dtype=float)
    weights = np.exp(-(d - d.min()) / 2.0)
    return weights / weights.sum()


def credible_set(weights, mass: float = CREDIBLE_MASS) -> list:
    """Indices of the most probable candidates that together hold ``mass`` of the posterior.

    Parameters
    ----------
    weights : sequence of float
        Posterior weights (summing to 1).
    mass : float
        The mass to cover.

    Returns
    -------
    list of int
        Candidate indices, ascending.
    """
    order = np.argsort(-np.asarray(weights), kind="stable")
    cumulative = np.cumsum(np.asarray(weights)[order])
    count = int(np.searchsorted(cumulative, mass - 1e-12) + 1)
    return sorted(int(i) for i in order[:count])
