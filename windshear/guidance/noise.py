"""Observation and motor noise, drawn in numpy from a seed and fed to the loop as inputs.

White noise only has a variance with a sample time (docs/paper-errata.md): each run gets standard-normal
samples at the fixed noise period ``GuidanceSettings.noise_period_s``, held between samples, and
the loop scales them by the pilot's standard deviations. The noise path therefore does not
change when the integration step changes, and strategies can share it (common random numbers).
"""

from __future__ import annotations

import numpy as np


def standard_noise(seed, n_samples: int) -> np.ndarray:
    """(2, n_samples) standard-normal array: row 0 observation noise, row 1 motor noise.

    ``seed`` is anything numpy's SeedSequence accepts (an int, or a SeedSequence itself).

    Parameters
    ----------
    seed : int or numpy.random.SeedSequence
        The run's noise seed.
    n_samples : int
        Noise samples.
    """
    sequence = seed if isinstance(seed, np.random.SeedSequence) else np.random.SeedSequence(seed)
    return np.random.default_rng(sequence).standard_normal((2, n_samples))


def extension_noise(base: np.random.SeedSequence, extension: int, n_samples: int) -> np.ndarray:
    """Standard noise of the ``extension``-th continuation of an undecided run (2, n_samples).

    Drawn from its own child of ``base`` (``spawn_key + (extension,)``), so a run flown on past
    the horizon continues with fresh noise that depends only on the run's own seed.

    Parameters
    ----------
    base : numpy.random.SeedSequence
        From :func:`extension_base`.
    extension : int
        Which continuation, 1 for the first.
    n_samples : int
        Noise samples of one horizon.
    """
    child = np.random.SeedSequence(base.entropy, spawn_key=tuple(base.spawn_key) + (extension,))
    return standard_noise(child, n_samples)


def extension_base(seed) -> np.random.SeedSequence:
    """The SeedSequence whose children feed the extensions of a run whose noise came from
    :func:`standard_noise` with ``seed``.

    Parameters
    ----------
    seed : int or numpy.random.SeedSequence
        The run's noise seed.
    """
    sequence = seed if isinstance(seed, np.random.SeedSequence) else np.random.SeedSequence(seed)
    return np.random.SeedSequence(sequence.entropy, spawn_key=tuple(sequence.spawn_key) + (1,))
