"""The estimators of ``mc rare --method`` (a module of names only, so that the command line
lists them without loading the model)."""

from __future__ import annotations

__all__ = ["METHODS", "SEARCH_PER_LEVEL", "MAX_SEARCH_LEVELS", "BISECTION_STEPS",
           "runs_in_all"]

METHODS = {"subset": "subset simulation (OpenTURNS SubsetSampling)",
           "importance": "cross-entropy importance sampling (OpenTURNS "
                         "StandardSpaceCrossEntropyImportanceSampling)",
           "design-point": "importance sampling centred on the design point (OpenTURNS "
                           "ImportanceSamplingExperiment; the design point found by a "
                           "subset-simulation search)"}
"""Each method's name and what the result calls it."""

SEARCH_PER_LEVEL = 500
"""Runs of each level of the design-point method's search (50 Markov chains)."""
MAX_SEARCH_LEVELS = 40
"""Levels, over its attempts, before a search that has met no loss stops (StalledError); one
search serves every repetition of a study."""
BISECTION_STEPS = 8
"""Runs that move the design point onto the loss boundary along its ray from the origin (within
1/256 of its distance); one more run decides whether the losses' mean is itself lost."""


def runs_in_all(method: str, samples_per_level: int, repetitions: int,
                searched: bool = False) -> tuple:
    """(fewest, most) runs ``repetitions`` repetitions take for a probability of 1e-2 to 1e-6.

    Subset simulation and cross-entropy steps take about log10(1 / p) levels of N each
    repetition. The design-point method searches once (2 to 6 levels of
    :data:`SEARCH_PER_LEVEL` when its chains do not freeze, at most
    :data:`MAX_SEARCH_LEVELS` with its restarts), places the design point, then flies N around
    it each repetition.

    Parameters
    ----------
    method : str
        A key of :data:`METHODS`.
    samples_per_level : int
        N.
    repetitions : int
        Repetitions to fly.
    searched : bool
        Whether an earlier repetition (kept in the folder) found the design point already.

    Returns
    -------
    tuple of int
        The range.
    """
    if method == "design-point":
        sampling = repetitions * samples_per_level
        if searched or repetitions == 0:
            return sampling, sampling
        fixed = BISECTION_STEPS + 1 + sampling
        return 2 * SEARCH_PER_LEVEL + fixed, MAX_SEARCH_LEVELS * SEARCH_PER_LEVEL + fixed
    return 2 * samples_per_level * repetitions, 6 * samples_per_level * repetitions
