"""P(crash) when it is small, by importance sampling around the likeliest loss (issue 36).

Two stages, both in the standard normal space of the 10 microburst and pilot parameters that
subset simulation uses (:mod:`windshear.analyses.rare_events`, whose limit state it shares):

1. **The search for the design point** (the likeliest loss, FORM's design point): a subset
   simulation with few runs per level (OpenTURNS' ``SubsetSampling``,
   :data:`~windshear.analyses.rare_methods.SEARCH_PER_LEVEL` a level), run until it meets
   losses, and restarted when its chains freeze
   (:func:`~windshear.analyses.rare_events.frozen`). Its Markov chains of the last level
   sample the standard density given a loss; the mean of its losses (if lost, else the loss
   nearest the origin), moved along its ray from the origin to the boundary by bisection, is
   the design point. The search's own estimate is not used.
2. **Importance sampling around it**: N independent points of the unit normal density centred
   on the design point (OpenTURNS' ``ProbabilitySimulationAlgorithm`` with an
   ``ImportanceSamplingExperiment``), each weighted by the ratio of the standard normal density
   to it (Harbitz 1986, Structural Safety 3; Melchers, Structural Reliability Analysis and
   Prediction, 1999). The estimate is unbiased wherever the centre
   lies (it is chosen from the search's points, which the N points are independent of); a poor
   centre only widens the interval, which the weighted sample's variance and the t interval over
   ``--repeat`` repetitions both show.

Why this and not FORM or the cross-entropy method. h_min is flat where the alarm never fires
and steps from the escapes (g > 0) to a loss (g <= -1), so FORM's gradient search meets zero
gradients and a jump. The cross-entropy method needs no gradient but ranks points by g alone,
and dive guidance in weak microbursts bottoms out on a floor near 20 m for every alarm above
h_c: its worst tenth sits on that floor and it stalled there (``--method importance``,
docs/precision.md). Exploratory runs, not stored (docs/precision.md says which): with a later
alarm ranked worse, the cross-entropy method reached the losses but its two estimates, 8.9e-5
and 1.2e-4 at a CoV of 0.14 and 0.12, lay 1.7-2.3x below subset simulation's 2.09e-4; a density
fitted to the search's losses (an even mixture of it and the unit one) spread 1.5x wider than
the unit density's on the analytic limit state at 1e-6, and more than its CoV said (40 seeds).
The search's chains can freeze (two levels with one threshold): in windshear 0.11, which
searched once per repetition without restarting, two of three searches of the weaker case of
docs/precision.md stalled so. A frozen search now starts again with a seed of its own, and one
search serves every repetition.

Without the pilot the five pilot coordinates change no run; the design point is put on their
origin (the nominal density there, the best one for a coordinate nothing depends on).
"""

from __future__ import annotations

import math

import numpy as np

from windshear.analyses.rare_events import (
    CONDITIONAL_PROBABILITY,
    DIMENSION,
    counted,
    estimate_record,
    event_of,
    nearest_to_origin,
    stop_when_frozen,
    subset_algorithm,
)
from windshear.analyses.rare_importance import StalledError
from windshear.analyses.rare_methods import BISECTION_STEPS, MAX_SEARCH_LEVELS, SEARCH_PER_LEVEL

__all__ = ["attempt_seed", "lost_direction", "boundary_on_ray", "LossRecorder",
           "find_design_point", "design_point_sampling"]


class LossRecorder:
    """The limit state, recording the losses the search meets.

    Parameters
    ----------
    limit_state : callable
        ``g(z) -> (n,)``.
    """

    def __init__(self, limit_state):
        self.limit_state = limit_state
        self.searching = True
        self.search_losses = []
        self.sampled_losses = 0

    def __call__(self, z) -> np.ndarray:
        """g at the points z (n, 10), its losses recorded while searching.

        Parameters
        ----------
        z : array_like (n, 10)
            Points in standard space.
        """
        z = np.asarray(z, dtype=float)
        g = np.asarray(self.limit_state(z), dtype=float)
        lost = g <= 0.0
        if self.searching:
            self.search_losses.extend(z[lost])
        else:
            self.sampled_losses += int(lost.sum())
        return g

    def nearest_loss(self) -> np.ndarray | None:
        """The recorded loss nearest the origin.

        Returns
        -------
        numpy.ndarray (10,) or None
            The point, or None before any loss.
        """
        return nearest_to_origin(self.search_losses) if self.search_losses else None


def attempt_seed(seed: int, attempt: int) -> int:
    """OpenTURNS' seed of a search's restart: ``seed`` itself first, then one drawn from
    (seed, attempt) by numpy's SeedSequence, so that restarts of repetition k do not replay
    repetition k + 1.

    Parameters
    ----------
    seed : int
        The repetition's seed.
    attempt : int
        0 for the first search, 1, 2, ... for the restarts.

    Returns
    -------
    int
        The seed.
    """
    if attempt == 0:
        return int(seed)
    return int(np.random.SeedSequence([int(seed), int(attempt)]).generate_state(1)[0])


def _search_attempt(batch, recorder: LossRecorder, runs: list, per_level: int, budget: int,
                    seed: int) -> list:
    """One subset simulation of the search, stopped at the budget or when its chains freeze."""
    algorithm, _ = subset_algorithm(event_of(batch, seed), per_level, CONDITIONAL_PROBABILITY)
    stopped = stop_when_frozen(algorithm, lambda: runs[0] >= budget)
    try:
        algorithm.run()
    except (TypeError, RuntimeError):
        # OpenTURNS' estimate of a search that met losses or was stopped may fail
        # (docs/precision.md); the search's estimate is not used
        if not (recorder.search_losses or stopped[0]):
            raise
    return [float(v) for v in algorithm.getThresholdPerStep()]


def _search(batch, recorder: LossRecorder, runs: list, per_level: int, max_levels: int,
            seed: int) -> list:
    """Stage 1: subset simulations until one meets losses, each restarted when its chains
    freeze; every attempt's thresholds."""
    budget = max_levels * per_level
    attempts = []
    while not recorder.search_losses and runs[0] < budget:
        attempts.append(_search_attempt(batch, recorder, runs, per_level, budget,
                                        attempt_seed(seed, len(attempts))))
    if not recorder.search_losses:
        raise StalledError(f"stalled: the search for the design point flew {runs[0]} runs in "
                           f"{len(attempts)} attempts and met no loss", attempts[-1])
    return attempts


def _lost(batch, point: np.ndarray) -> bool:
    """Whether the aircraft is lost at one point (one run, counted by ``batch``)."""
    return float(batch(point[None, :])[0, 0]) <= 0.0


def lost_direction(batch, recorder: LossRecorder, inert: list) -> np.ndarray:
    """A lost point along the losses' mean: the mean itself when it is lost (one run), else the
    nearest loss. On a linear limit state the mean of the losses lies on the ray to the design
    point; the nearest loss lies off it, and the boundary on its ray farther than the design
    point.

    Parameters
    ----------
    batch : callable
        ``batch(points) -> (n, 1)``, the counted limit state
        (:func:`~windshear.analyses.rare_events.counted`).
    recorder : LossRecorder
        The search's losses.
    inert : list of int
        Coordinates no run depends on, put on their origin.

    Returns
    -------
    numpy.ndarray (10,)
        A lost point.
    """
    mean = np.mean(recorder.search_losses, axis=0)
    mean[inert] = 0.0
    if _lost(batch, mean):
        return mean
    nearest = recorder.nearest_loss()
    nearest[inert] = 0.0
    return nearest


def boundary_on_ray(batch, loss: np.ndarray, steps: int = BISECTION_STEPS) -> np.ndarray:
    """The lost point nearest the origin on the segment from the origin to a loss, by bisection.

    The search's losses lie somewhere inside the loss region; importance sampling centred
    beyond the boundary gives the points between it and the boundary large weights. The origin
    (the median encounter) is taken to be safe; the end of the bracket kept is always a flown
    loss.

    Parameters
    ----------
    batch : callable
        ``batch(points) -> (n, 1)``, the counted limit state.
    loss : numpy.ndarray (10,)
        A lost point.
    steps : int
        Bisection steps (one run each).

    Returns
    -------
    numpy.ndarray (10,)
        The lost point.
    """
    safe, lost = 0.0, 1.0
    for _ in range(int(steps)):
        middle = 0.5 * (safe + lost)
        safe, lost = (safe, middle) if _lost(batch, middle * loss) else (middle, lost)
    return lost * loss


def find_design_point(batch, recorder: LossRecorder, runs: list, seed: int,
                      search_per_level: int, max_search_levels: int, inert) -> dict:
    """Stage 1: the search, then the design point placed on the loss boundary.

    Parameters
    ----------
    batch : callable
        ``batch(points) -> (n, 1)``, the counted limit state over ``recorder``.
    recorder : LossRecorder
        The limit state that records the search's losses.
    runs : list
        ``batch``'s run counter.
    seed : int
        OpenTURNS' seed of the first attempt.
    search_per_level : int
        Runs of each level.
    max_search_levels : int
        The budget in levels, over every attempt.
    inert : sequence of int
        Coordinates no run depends on.

    Returns
    -------
    dict
        ``centre`` (numpy.ndarray (10,)) and the search's details for the record.
    """
    attempts = _search(batch, recorder, runs, search_per_level, max_search_levels, seed)
    centre = boundary_on_ray(batch, lost_direction(batch, recorder, list(inert)))
    return {"centre": centre, "search_runs": runs[0], "search_per_level": int(search_per_level),
            "search_thresholds": attempts[-1], "search_restarts": len(attempts) - 1,
            "search_abandoned_thresholds": attempts[:-1],
            "search_losses": len(recorder.search_losses)}


def design_point_sampling(limit_state, samples: int = 2000, seed: int = 0,
                          confidence: float = 0.95, progress=None,
                          search_per_level: int = SEARCH_PER_LEVEL,
                          max_search_levels: int = MAX_SEARCH_LEVELS, centre=None) -> dict:
    """P(g(Z) <= 0) for Z standard normal in R^10: the design point, then importance sampling.

    Parameters
    ----------
    limit_state : callable
        ``g(z) -> (n,)`` for points z (n, 10), one batch of runs a call; its
        ``inert_coordinates``, if it has them, change no run.
    samples : int
        N, the runs of the importance sampling around the design point.
    seed : int
        OpenTURNS' random generator seed: the same seed gives the same estimate.
    confidence : float
        Level of the interval.
    progress : callable, optional
        ``progress(runs)`` after every batch.
    search_per_level : int
        Runs of each level of the search.
    max_search_levels : int
        The search's budget in levels.
    centre : array_like (10,), optional
        A design point found before (an earlier repetition's): no search, and the sampling
        seeded with ``seed``. Its estimate is unbiased whatever the centre, and independent of
        every other repetition's given it.

    Returns
    -------
    dict
        ``p``, ``cov``, ``ci`` and ``ci_lognormal``; ``runs`` (the search's and the sampling's),
        ``search_runs`` (with the bisection's; 0 with ``centre``), ``search_thresholds`` (each
        level's, of the attempt that met losses), ``search_restarts`` and
        ``search_abandoned_thresholds`` (the frozen attempts' levels), ``search_losses``,
        ``design_point`` (10 coordinates), ``design_point_distance`` and ``lost_share`` (of the
        N points).

    Raises
    ------
    StalledError
        When the search met no loss within its budget.
    """
    import openturns as ot

    recorder = LossRecorder(limit_state)
    batch, runs = counted(recorder, progress)
    if centre is None:
        search = find_design_point(batch, recorder, runs, seed, search_per_level,
                                   max_search_levels, getattr(limit_state, "inert_coordinates", ()))
        event = event_of(batch, None)
    else:
        search = {"centre": np.asarray(centre, dtype=float), "search_runs": 0}
        event = event_of(batch, seed)
    recorder.searching = False
    point = search.pop("centre")
    density = ot.Normal(ot.Point(point), ot.Point([1.0] * DIMENSION),
                        ot.CorrelationMatrix(DIMENSION))
    algorithm = ot.ProbabilitySimulationAlgorithm(event, ot.ImportanceSamplingExperiment(density))
    algorithm.setMaximumOuterSampling(1)
    algorithm.setBlockSize(int(samples))
    algorithm.run()
    result = algorithm.getResult()
    details = {"method": "importance sampling at the design point", "runs": runs[0], **search,
               "samples_per_level": int(samples), "seed": int(seed),
               "design_point": [float(v) for v in point],
               "design_point_distance": float(math.sqrt(float(point @ point))),
               "lost_share": recorder.sampled_losses / int(samples)}
    return estimate_record(float(result.getProbabilityEstimate()),
                           float(result.getCoefficientOfVariation()), confidence, details)
