"""The estimators of ``mc rare --method`` (a module of names only, so that the command line
lists them without loading the model)."""

from __future__ import annotations

__all__ = ["METHODS", "SEARCH_PER_LEVEL", "BISECTION_STEPS", "runs_per_repetition"]

METHODS = {"subset": "subset simulation (OpenTURNS SubsetSampling)",
           "importance": "cross-entropy importance sampling (OpenTURNS "
                         "StandardSpaceCrossEntropyImportanceSampling)",
           "design-point": "importance sampling centred on the design point (OpenTURNS "
                           "ImportanceSamplingExperiment; the design point found by a "
                           "cross-entropy search)"}
"""Each method's name and what the result calls it."""

SEARCH_PER_LEVEL = 500
"""Runs of each level of the design-point method's search (50 Markov chains)."""
BISECTION_STEPS = 8
"""Runs that move the design point onto the loss boundary along its ray from the origin (within
1/256 of its distance); one more run decides whether the losses' mean is itself lost."""


def runs_per_repetition(method: str, samples_per_level: int) -> tuple:
    """(fewest, most) runs one repetition takes for a probability of 1e-2 to 1e-6.

    Subset simulation and cross-entropy steps take about log10(1 / p) levels of N; the
    design-point method a search of 2 to 6 levels of :data:`SEARCH_PER_LEVEL`, the runs that
    place the design point, and N around it.

    Parameters
    ----------
    method : str
        A key of :data:`METHODS`.
    samples_per_level : int
        N.

    Returns
    -------
    tuple of int
        The range.
    """
    if method == "design-point":
        fixed = BISECTION_STEPS + 1 + samples_per_level
        return 2 * SEARCH_PER_LEVEL + fixed, 6 * SEARCH_PER_LEVEL + fixed
    return 2 * samples_per_level, 6 * samples_per_level
