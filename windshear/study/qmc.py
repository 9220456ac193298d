"""Randomised quasi-Monte Carlo: the microburst and pilot parameters from scrambled Sobol' points.

With ``[study] sampling = "rqmc"`` and ``scramblings = R``, a study of N samples is R independent
scramblings of the first ``N / R = 2^m`` points of a 10-dimensional Sobol' sequence (scipy's
``qmc.Sobol`` with ``random_base2``, so that every block is a whole base-2 net and keeps its
balance properties). Sample i is point ``i mod 2^m`` of scrambling ``i // 2^m``; its 10 uniform
numbers (5 microburst, then 5 pilot parameters, the order of
:func:`windshear.study.sampling.draw_sample`) replace the pseudo-random ones. Everything else of
sample i, its observation and motor noise, its turbulence and its extension seeds, is the plain
study's, so an RQMC study and a plain one fly the same noise.

Scrambling r draws its scrambles from ``SeedSequence(seed, spawn_key=(QMC_STREAM, r))``, a
stream no sample index reaches. The R scramblings are independent and identically distributed,
so the spread of the R per-scrambling estimates gives honest confidence limits
(:func:`windshear.montecarlo.statistics.replicate_ratio_interval`). R = 16 by default and at
least 8: the interval uses Student's t with R - 1 degrees of freedom, whose 97.5 % quantile is
2.13 at 15 against 2.36 at 7 and 2.78 at 4. A handful of scramblings also estimates the spread
itself poorly: with a rare event, all of them may see the same count and report a spread of 0.
More scramblings spend points that a finer net would use better.
"""

from __future__ import annotations

import functools

import numpy as np

__all__ = ["QMC_STREAM", "DIMENSIONS", "is_power_of_two", "scrambled_block", "qmc_uniforms"]

QMC_STREAM = 2**31 - 1
"""First spawn-key entry of the scramblings' streams (sample indices stay below it)."""
DIMENSIONS = 10
"""Uniform numbers per sample: 5 microburst, 5 pilot parameters."""


def is_power_of_two(n: int) -> bool:
    """Whether n is 1, 2, 4, 8, ...

    Parameters
    ----------
    n : int
        A positive integer.

    Returns
    -------
    bool
        Whether it is.
    """
    return n > 0 and n & (n - 1) == 0


@functools.lru_cache(maxsize=32)
def scrambled_block(seed: int, scrambling: int, points: int) -> np.ndarray:
    """The first ``points`` (a power of two) points of scrambling ``scrambling``, (points, 10).

    Parameters
    ----------
    seed : int
        The study's seed.
    scrambling : int
        Which scrambling, 0 .. R - 1.
    points : int
        Points per scrambling, 2^m.
    """
    from scipy.stats import qmc

    if not is_power_of_two(points):
        raise ValueError(f"points per scrambling = {points} must be a power of two")
    rng = np.random.default_rng(np.random.SeedSequence(seed, spawn_key=(QMC_STREAM, scrambling)))
    block = qmc.Sobol(d=DIMENSIONS, scramble=True, seed=rng).random_base2(points.bit_length() - 1)
    block.setflags(write=False)
    return block


def qmc_uniforms(seed: int, index: int, points: int) -> np.ndarray:
    """The 10 uniform numbers of sample ``index`` of an RQMC study with ``points`` per scrambling.

    Parameters
    ----------
    seed : int
        The study's seed.
    index : int
        Sample index.
    points : int
        Points per scrambling.

    Returns
    -------
    numpy.ndarray (10,)
        Uniform numbers in [0, 1).
    """
    scrambling, point = divmod(int(index), points)
    return scrambled_block(seed, scrambling, points)[point]
