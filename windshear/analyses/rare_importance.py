"""P(crash) when it is small, by importance sampling toward the likeliest loss (issue 36).

Cross-entropy importance sampling (Rubinstein 1999; OpenTURNS'
``StandardSpaceCrossEntropyImportanceSampling``) works in the same standard normal space of the
10 microburst and pilot parameters as subset simulation (:mod:`windshear.analyses.rare_events`,
whose limit state it shares). It draws N points from a normal auxiliary density, moves the
density's mean and spread toward the worst ``quantile_level`` of them, and repeats until the
worst quantile reaches the loss region ``g <= 0``; the last step's points, weighted by the ratio
of the standard normal density to the auxiliary one, estimate P(g <= 0). The auxiliary mean of
the last step points toward the likeliest loss (the design point of FORM); on a linear limit
state it lies short of it (3.3 where the reliability index is 3.7, tests/test_rare_importance.py),
so it shows the direction of the loss, not its distance.

Why this and not FORM first: ``g`` is h_min, continuous where the escape survives but a step
where the aircraft is lost (``g = min(h_min, 0) - 1``), and flat where the alarm never fires;
a gradient-based search of the design point (FORM) meets zero gradients on the plateau and a
jump at the loss boundary. The cross-entropy method needs no gradient: it only ranks the
points by g. Its variance estimate is the weighted sample's own (the last step's points are
independent), so unlike subset simulation's it has no chain correlation to leave out; the
``--repeat K`` t interval over independent repetitions is the honest one all the same.
"""

from __future__ import annotations

import math

import numpy as np

from windshear.analyses.rare_events import crash_event, estimate_record

__all__ = ["MAX_STEPS", "QUANTILE_LEVEL", "StalledError", "importance_sampling"]

QUANTILE_LEVEL = 0.1
"""Share of each step's points the auxiliary density is moved toward (OpenTURNS' default is
0.1 as well, the conditional probability subset simulation uses)."""
MAX_STEPS = 20
"""Steps before a run that has not reached the loss region stops: at a quantile level of 0.1
each step moves the threshold about one decade of probability, so 20 steps reach 1e-20."""


class StalledError(RuntimeError):
    """The worst quantile of g did not reach the loss region within the step budget.

    Parameters
    ----------
    message : str
        What happened.
    thresholds : list of float
        The worst quantile of g at each step, m.
    """

    def __init__(self, message: str, thresholds: list):
        super().__init__(message)
        self.thresholds = thresholds


def importance_sampling(limit_state, samples_per_step: int = 1000,
                        quantile_level: float = QUANTILE_LEVEL, seed: int = 0,
                        confidence: float = 0.95, progress=None,
                        max_steps: int = MAX_STEPS) -> dict:
    """P(g(Z) <= 0) for Z standard normal in R^10, by cross-entropy importance sampling.

    Parameters
    ----------
    limit_state : callable
        ``g(z) -> (n,)`` for points z (n, 10), evaluated one step's points at a time.
    samples_per_step : int
        N, the runs of each step.
    quantile_level : float
        The share of the worst points the auxiliary density is fitted to at each step.
    seed : int
        OpenTURNS' random generator seed: the same seed gives the same estimate.
    confidence : float
        Level of the interval.
    progress : callable, optional
        ``progress(runs)`` after every step.
    max_steps : int
        The step budget: a run whose worst quantile has not reached ``g <= 0`` by then stops.

    Returns
    -------
    dict
        ``p``, ``cov``, ``ci`` (normal, clipped at 0, and lognormal), ``runs``, ``steps``, and
        ``auxiliary_mean`` (the last auxiliary density's mean, toward the likeliest loss, in the
        standard space) and its distance from the origin, ``auxiliary_distance`` (not the
        reliability index: the mean of the last step lies short of the design point).

    Raises
    ------
    StalledError
        When the step budget ran out first, with the thresholds it stalled at (one
        repetition's failure: the others go on, and the estimate is then not usable).
    """
    import openturns as ot

    event, runs = crash_event(limit_state, seed, progress)
    algorithm = ot.StandardSpaceCrossEntropyImportanceSampling(event, float(quantile_level))
    # one step's N points in one batch of runs (outer samplings x block size = N)
    algorithm.setMaximumOuterSampling(1)
    algorithm.setBlockSize(int(samples_per_step))
    algorithm.setStopCallback(lambda: runs[0] >= max_steps * samples_per_step)
    try:
        algorithm.run()
    except RuntimeError as error:
        if "User stopped" not in str(error):
            raise
    thresholds = [float(v) for v in algorithm.getThresholdPerStep()]
    if not thresholds or thresholds[-1] > 0.0:
        shown = ", ".join(f"{v:.2f}" for v in thresholds[-3:])
        raise StalledError(f"stalled: after {runs[0]} runs the worst {quantile_level:.0%} of g "
                           f"still lies above 0 (last thresholds {shown} m); the loss region "
                           f"lies beyond what a normal density drawn toward it reaches",
                           thresholds)
    result = algorithm.getResult()
    mean = np.array(result.getAuxiliaryDistribution().getMean(), dtype=float)
    details = {"method": "cross-entropy importance sampling", "runs": runs[0],
               "thresholds": thresholds,
               "samples_per_level": int(samples_per_step), "steps": runs[0] // samples_per_step,
               "quantile_level": float(quantile_level), "seed": int(seed),
               "auxiliary_mean": [float(v) for v in mean],
               "auxiliary_distance": float(math.sqrt(float(mean @ mean)))}
    return estimate_record(float(result.getProbabilityEstimate()),
                     float(result.getCoefficientOfVariation()), confidence, details)
