"""Observation and motor noise, drawn in numpy from a seed and fed to the loop as inputs.

White noise only has a variance with a sample time (docs/paper-errata.md): each run gets standard-normal
samples at the fixed noise period ``GuidanceSettings.noise_period_s``, held between samples, and
the loop scales them by the pilot's standard deviations. The noise path therefore does not
change when the integration step changes, and strategies can share it (common random numbers).
With turbulence, three more rows drive the Dryden filters; they come from their own stream
(:func:`turbulence_sequence`).
"""

from __future__ import annotations

import numpy as np

from windshear.symbolic.dryden import N_TURBULENCE_STATES, stationary_start

__all__ = [
    "standard_noise",
    "turbulence_sequence",
    "turbulence_draws",
    "run_noise",
    "extension_noise",
    "extension_base",
]


def standard_noise(seed, n_samples: int) -> np.ndarray:
    """(2, n_samples) standard-normal array: row 0 observation noise, row 1 motor noise.

    ``seed`` is anything numpy's SeedSequence accepts (an int, or a SeedSequence itself).

    Parameters
    ----------
    seed : int or numpy.random.SeedSequence
        The run's noise seed.
    n_samples : int
        Noise samples.

    Returns
    -------
    numpy.ndarray (2, n_samples)
        Standard normals.
    """
    return np.random.default_rng(_sequence(seed)).standard_normal((2, n_samples))


def _sequence(seed) -> np.random.SeedSequence:
    return seed if isinstance(seed, np.random.SeedSequence) else np.random.SeedSequence(seed)


def _child(seed, key: int) -> np.random.SeedSequence:
    """The child ``spawn_key + (key,)`` of a run's noise sequence: 1 its extensions, 2 its
    turbulence."""
    sequence = _sequence(seed)
    return np.random.SeedSequence(sequence.entropy, spawn_key=tuple(sequence.spawn_key) + (key,))


def turbulence_sequence(seed) -> np.random.SeedSequence:
    """The SeedSequence of the turbulence that goes with the pilot noise of ``seed``: its child
    ``spawn_key + (2,)``. Turbulence has its own stream, so switching it on changes neither the
    pilot's noise nor the sampled microbursts and pilots (common random numbers).

    Parameters
    ----------
    seed : int or numpy.random.SeedSequence
        The seed of the pilot noise (:func:`standard_noise`).

    Returns
    -------
    numpy.random.SeedSequence
        The turbulence's own sequence.
    """
    return _child(seed, 2)


def turbulence_draws(seed, n_samples: int) -> tuple:
    """(start (5,), noise (3, n_samples)) of the Dryden turbulence of a run: the filters' initial
    state from their stationary distribution, then the standard normals that drive them, held
    like the pilot's noise over each noise period.

    Parameters
    ----------
    seed : int or numpy.random.SeedSequence
        The seed of the run's pilot noise (the turbulence draws from
        :func:`turbulence_sequence` of it).
    n_samples : int
        Noise samples.

    Returns
    -------
    tuple
        (start (5,), noise (3, n_samples)).
    """
    rng = np.random.default_rng(turbulence_sequence(seed))
    start = stationary_start(rng.standard_normal(N_TURBULENCE_STATES))
    return start, rng.standard_normal((3, n_samples))


def run_noise(seed, n_samples: int, turbulence: bool) -> tuple:
    """(noise, turbulence_start) of a run: the standard noise (2 or 5, n_samples), its
    turbulence rows last, and the filters' initial state (None without turbulence).

    Parameters
    ----------
    seed : int or numpy.random.SeedSequence
        The run's noise seed.
    n_samples : int
        Noise samples.
    turbulence : bool
        Whether the loop has Dryden turbulence.

    Returns
    -------
    tuple
        (noise, turbulence_start), as above.
    """
    noise = standard_noise(seed, n_samples)
    if not turbulence:
        return noise, None
    start, gusts = turbulence_draws(seed, n_samples)
    return np.vstack([noise, gusts]), start


def extension_noise(base: np.random.SeedSequence, extension: int, n_samples: int,
                    turbulence: bool = False) -> np.ndarray:
    """Standard noise of the ``extension``-th continuation of an undecided run (2 or 5 rows).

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
    turbulence : bool
        Append the turbulence rows (from the extension's own turbulence stream).

    Returns
    -------
    numpy.ndarray
        Standard noise, (2 or 5, n_samples).
    """
    child = np.random.SeedSequence(base.entropy, spawn_key=tuple(base.spawn_key) + (extension,))
    return run_noise(child, n_samples, turbulence)[0]


def extension_base(seed) -> np.random.SeedSequence:
    """The SeedSequence whose children feed the extensions of a run whose noise came from
    :func:`standard_noise` with ``seed``.

    Parameters
    ----------
    seed : int or numpy.random.SeedSequence
        The run's noise seed.

    Returns
    -------
    numpy.random.SeedSequence
        The extensions' parent sequence.
    """
    return _child(seed, 1)
