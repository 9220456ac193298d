"""Probability distributions of the study: shifted Rayleigh (16), uniform, and shifted gamma,
Weibull and lognormal families for pilot parameters (scipy.stats).

Shifted Rayleigh, eq. (16): ``f(x) = (x - x0)/sigma^2 exp(-(x - x0)^2 / (2 sigma^2))`` for
x >= x0, with mean ``E = x0 + sigma sqrt(pi/2)``; sampled by inversion,
``x = x0 + sigma sqrt(-2 ln(1 - U))``.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import numpy as np

__all__ = [
    "rayleigh_sigma_from_mean",
    "ShiftedRayleigh",
    "Uniform",
    "RAYLEIGH_COEFFICIENT_OF_VARIATION",
    "FAMILIES",
    "ShiftedFamily",
]


def rayleigh_sigma_from_mean(mean: float, shift: float = 0.0) -> float:
    """sigma of a shifted Rayleigh with the given mean and shift (Table 1's rule).

    Parameters
    ----------
    mean : float
        The distribution's mean.
    shift : float
        Its shift x0.

    Returns
    -------
    float
        sigma, in the parameter's unit.
    """
    return (mean - shift) / math.sqrt(math.pi / 2.0)


@dataclass(frozen=True)
class ShiftedRayleigh:
    """Shifted Rayleigh distribution (16); ``shift`` x0 and ``sigma``.

    Parameters
    ----------
    shift : float
        x0, the lower end of the support.
    sigma : float
        The scale.
    """

    shift: float
    sigma: float

    @classmethod
    def from_mean(cls, mean: float, shift: float = 0.0) -> ShiftedRayleigh:
        """The shifted Rayleigh of the given mean and shift.

        Parameters
        ----------
        mean : float
            Mean, greater than ``shift``.
        shift : float
            x0.
        """
        return cls(shift, rayleigh_sigma_from_mean(mean, shift))

    @property
    def mean(self) -> float:
        """Mean, ``shift + sigma sqrt(pi / 2)``."""
        return self.shift + self.sigma * math.sqrt(math.pi / 2.0)

    def from_uniform(self, u):
        """Inverse CDF at u in [0, 1).

        Parameters
        ----------
        u : float or numpy.ndarray
            Uniform numbers.

        Returns
        -------
        float or numpy.ndarray
            The quantile.
        """
        return self.shift + self.sigma * np.sqrt(-2.0 * np.log1p(-np.asarray(u)))

    def cdf(self, x):
        """Cumulative distribution function at x.

        Parameters
        ----------
        x : float or numpy.ndarray
            Where to evaluate.

        Returns
        -------
        float or numpy.ndarray
            P(X <= x).
        """
        z = np.maximum(np.asarray(x, dtype=float) - self.shift, 0.0)
        return 1.0 - np.exp(-(z**2) / (2.0 * self.sigma**2))


@dataclass(frozen=True)
class Uniform:
    """Uniform distribution on [low, high].

    Parameters
    ----------
    low, high : float
        The interval.
    """

    low: float
    high: float

    @property
    def mean(self) -> float:
        """Mean, the midpoint."""
        return 0.5 * (self.low + self.high)

    def from_uniform(self, u):
        """Inverse CDF at u in [0, 1).

        Parameters
        ----------
        u : float or numpy.ndarray
            Uniform numbers.

        Returns
        -------
        float or numpy.ndarray
            The quantile.
        """
        return self.low + (self.high - self.low) * np.asarray(u)

    def cdf(self, x):
        """Cumulative distribution function at x.

        Parameters
        ----------
        x : float or numpy.ndarray
            Where to evaluate.

        Returns
        -------
        float or numpy.ndarray
            P(X <= x).
        """
        return np.clip((np.asarray(x, dtype=float) - self.low) / (self.high - self.low), 0.0, 1.0)


RAYLEIGH_COEFFICIENT_OF_VARIATION = math.sqrt((4.0 - math.pi) / math.pi)
"""std / (mean - shift) of every (shifted) Rayleigh: 0.5227."""
FAMILIES = ("gamma", "weibull", "lognormal")
"""Shifted families besides the Rayleigh, each given by its shift, mean and standard deviation."""


@functools.lru_cache(maxsize=64)
def _frozen_family(family: str, shift: float, mean: float, std: float):
    """The scipy distribution of y = x - shift (cached: a study draws from it per sample)."""
    from scipy import special, stats

    m = mean - shift
    cv = std / m
    if family == "gamma":
        shape = 1.0 / cv**2
        return stats.gamma(shape, scale=m / shape)
    if family == "lognormal":
        s2 = math.log1p(cv**2)
        return stats.lognorm(math.sqrt(s2), scale=m * math.exp(-s2 / 2.0))
    c = _weibull_shape(cv)
    return stats.weibull_min(c, scale=m / special.gamma(1.0 + 1.0 / c))


def _weibull_shape(coefficient_of_variation: float) -> float:
    """Weibull shape c of a coefficient of variation (a decreasing function of c)."""
    from scipy import optimize, special

    def excess(c):
        return (math.sqrt(special.gamma(1 + 2 / c) / special.gamma(1 + 1 / c) ** 2 - 1.0)
                - coefficient_of_variation)
    return optimize.brentq(excess, 0.05, 200.0, xtol=1e-15, rtol=1e-15, maxiter=500)


@dataclass(frozen=True)
class ShiftedFamily:
    """A shifted gamma, Weibull or lognormal distribution with a given mean and standard
    deviation: ``x = shift + y``, y > 0 of the family (scipy.stats).

    Measured human reaction times are right-skewed; gamma (FAA-RD-79-74) and Weibull fits are
    common, lognormal the usual third. Given the same shift and mean as the paper's Rayleigh of
    Table 1, and by default its standard deviation too (``std = 0.5227 (mean - shift)``), the
    families differ only in shape: the Weibull of that spread *is* the Rayleigh (shape 2).

    Parameters
    ----------
    family : {"gamma", "weibull", "lognormal"}
        The family.
    shift : float
        Lower end of the support.
    mean : float
        Mean, greater than ``shift``.
    std : float
        Standard deviation, positive.
    """

    family: str
    shift: float
    mean: float
    std: float

    def __post_init__(self):
        if self.family not in FAMILIES:
            raise ValueError(f"family = {self.family!r}; allowed: {', '.join(FAMILIES)}")
        if not self.mean > self.shift or not self.std > 0.0:
            raise ValueError(f"{self.family}: needs mean > shift and std > 0, got "
                             f"shift {self.shift}, mean {self.mean}, std {self.std}")

    @classmethod
    def like_rayleigh(cls, family: str, mean: float, shift: float = 0.0) -> ShiftedFamily:
        """The family with the mean, shift and standard deviation of the shifted Rayleigh.

        Parameters
        ----------
        family : str
            One of :data:`FAMILIES`.
        mean, shift : float
            As the Rayleigh's.
        """
        return cls(family, shift, mean, RAYLEIGH_COEFFICIENT_OF_VARIATION * (mean - shift))

    def _frozen(self):
        return _frozen_family(self.family, self.shift, self.mean, self.std)

    def from_uniform(self, u):
        """Inverse CDF at u in [0, 1).

        Parameters
        ----------
        u : float or numpy.ndarray
            Uniform numbers.

        Returns
        -------
        float or numpy.ndarray
            The quantile.
        """
        frozen = self._frozen()
        if self.family == "gamma":
            # the same inverse as frozen.ppf, without scipy's generic per-call overhead (1 ms)
            from scipy import special

            shape, scale = frozen.args[0], frozen.kwds["scale"]
            return self.shift + scale * special.gammaincinv(shape, np.asarray(u))
        return self.shift + frozen.ppf(np.asarray(u))

    def cdf(self, x):
        """Cumulative distribution function at x.

        Parameters
        ----------
        x : float or numpy.ndarray
            Where to evaluate.

        Returns
        -------
        float or numpy.ndarray
            P(X <= x).
        """
        return self._frozen().cdf(np.asarray(x, dtype=float) - self.shift)
