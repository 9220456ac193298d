"""A check of a small probability that needs no search and no weights: plain Monte Carlo on the
tail of its dominant parameter.

Where the importance factors put most of a loss's weight on one coordinate c of the standard
space (f_r for dive guidance in weak microbursts, docs/precision.md), the losses with Z_c above a
threshold t are a known share Phi(-t) of the encounters times a conditional probability that
plain Monte Carlo reaches: draw Z_c from the standard normal truncated to (t, inf) and the other
coordinates from the standard normal, fly them, and count the losses,

    P(lost and Z_c > t) = Phi(-t) P(lost | Z_c > t),

with Clopper-Pearson's exact interval scaled by Phi(-t). It bounds P(lost) from below, by
the losses with Z_c <= t that it leaves out. An importance-sampling estimate well below this
bound missed losses; one above it is consistent with it. The limit state is
:class:`~windshear.analyses.rare_events.CrashLimitState`'s, and the points are independent.
"""

from __future__ import annotations

import numpy as np
from scipy import stats

from windshear.analyses.rare_events import DIMENSION
from windshear.montecarlo.statistics import clopper_pearson

__all__ = ["BATCH_RUNS", "tail_probability"]

BATCH_RUNS = 2000
"""Runs flown per batch (one progress report each)."""


def tail_probability(limit_state, coordinate: int, threshold_z: float, runs: int, seed: int = 0,
                     confidence: float = 0.95, progress=None) -> dict:
    """P(g(Z) <= 0 and Z_c > t) for Z standard normal in R^10, by plain Monte Carlo on the tail.

    Parameters
    ----------
    limit_state : callable
        ``g(z) -> (n,)`` for points z (n, 10), one batch of runs a call.
    coordinate : int
        c, the coordinate whose tail is sampled (0 to 9).
    threshold_z : float
        t, in standard deviations.
    runs : int
        Runs in all.
    seed : int
        Seed of numpy's generator.
    confidence : float
        Level of the interval.
    progress : callable, optional
        ``progress(runs)`` after every batch.

    Returns
    -------
    dict
        ``p`` (the estimate), ``ci``, ``losses``, ``lost_points`` (their standard-space
        coordinates), ``runs``, ``coordinate``, ``threshold_z`` and ``tail_share`` (Phi(-t)).
    """
    if not 0 <= int(coordinate) < DIMENSION:
        raise ValueError(f"coordinate = {coordinate}; allowed: 0 to {DIMENSION - 1}")
    if int(runs) < 1:
        raise ValueError(f"runs = {runs}; allowed: at least 1")
    rng = np.random.default_rng(int(seed))
    share = float(stats.norm.sf(threshold_z))
    lost_points = []
    for start in range(0, int(runs), BATCH_RUNS):
        n = min(BATCH_RUNS, int(runs) - start)
        z = rng.standard_normal((n, DIMENSION))
        z[:, coordinate] = stats.truncnorm.rvs(threshold_z, np.inf, size=n, random_state=rng)
        lost_points.extend(z[np.asarray(limit_state(z)) <= 0.0].tolist())
        if progress is not None:
            progress(start + n)
    losses = len(lost_points)
    low, high = clopper_pearson(losses, int(runs), confidence)
    return {"p": share * losses / int(runs), "ci": [share * low, share * high],
            "losses": losses, "lost_points": lost_points, "runs": int(runs),
            "coordinate": int(coordinate),
            "threshold_z": float(threshold_z), "tail_share": share, "seed": int(seed),
            "confidence": confidence}
