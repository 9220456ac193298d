"""Probability distributions of the study: shifted Rayleigh (16) and uniform.

Shifted Rayleigh, eq. (16): ``f(x) = (x - x0)/sigma^2 exp(-(x - x0)^2 / (2 sigma^2))`` for
x >= x0, with mean ``E = x0 + sigma sqrt(pi/2)``; sampled by inversion,
``x = x0 + sigma sqrt(-2 ln(1 - U))``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np


def rayleigh_sigma_from_mean(mean: float, shift: float = 0.0) -> float:
    """sigma of a shifted Rayleigh with the given mean and shift (Table 1's rule).

    Parameters
    ----------
    mean : float
        The distribution's mean.
    shift : float
        Its shift x0.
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
        """
        return self.shift + self.sigma * np.sqrt(-2.0 * np.log1p(-np.asarray(u)))

    def cdf(self, x):
        """Cumulative distribution function at x.

        Parameters
        ----------
        x : float or numpy.ndarray
            Where to evaluate.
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
        """
        return self.low + (self.high - self.low) * np.asarray(u)

    def cdf(self, x):
        """Cumulative distribution function at x.

        Parameters
        ----------
        x : float or numpy.ndarray
            Where to evaluate.
        """
        return np.clip((np.asarray(x, dtype=float) - self.low) / (self.high - self.low), 0.0, 1.0)
