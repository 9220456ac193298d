"""Paired comparisons (montecarlo/pairing.py) under randomised QMC (issue 36, item 4): each
scrambling gives its own paired difference and the interval is Student's t over them; its
coverage is checked by simulation on scrambled Sobol' points whose true difference is known."""

import numpy as np
import pytest
from scipy.stats import qmc

from windshear.analyses.robustness import verdict
from windshear.montecarlo.pairing import paired_crash_difference

SCRAMBLINGS, POINTS = 16, 64


def _table(crashed: np.ndarray) -> dict:
    n = crashed.size
    return {"sample": np.arange(n), "status": np.full(n, "ok", dtype=object),
            "escaped": np.ones(n, bool), "crashed": crashed, "loss_of_control": np.zeros(n, bool)}


def _rqmc_points(seed: int) -> np.ndarray:
    """R independent scramblings of 2^6 Sobol' points in [0, 1)^2, scrambling r at rows
    r * POINTS .. (r + 1) * POINTS - 1 (the study's layout)."""
    return np.vstack([qmc.Sobol(2, scramble=True,
                                seed=np.random.default_rng(np.random.SeedSequence([seed, r])))
                      .random(POINTS) for r in range(SCRAMBLINGS)])


# (crash of A, crash of B, true P(A) - P(B)) on the same point (u, v) of the unit square
CASES = {
    "large difference": (lambda u, v: u < 0.4, lambda u, v: u < 0.2, 0.2),
    "small difference": (lambda u, v: u < 0.3, lambda u, v: u + 0.1 * v < 0.33, 0.3 - 0.28),
    "no difference": (lambda u, v: u < 0.3, lambda u, v: v < 0.3, 0.0),
}
"""P(u + 0.1 v < 0.33) = 0.28 exactly for u, v uniform (the area under the line)."""


@pytest.mark.parametrize("name", sorted(CASES))
def test_the_t_interval_over_scramblings_covers_the_true_difference(name):
    crash_a, crash_b, truth = CASES[name]
    covered, widths = 0, []
    repetitions = 400
    for seed in range(repetitions):
        u, v = _rqmc_points(seed).T
        paired = paired_crash_difference(_table(crash_a(u, v)), _table(crash_b(u, v)), 0.95,
                                         points_per_scrambling=POINTS)
        low, high = paired["ci"]
        covered += low <= truth <= high
        widths.append(high - low)
    # 95 % nominal: the binomial spread of 400 repetitions is about +-2.2 %
    assert 0.91 <= covered / repetitions <= 0.99, covered / repetitions
    assert np.median(widths) > 0.0


def test_rqmc_pairs_are_narrower_than_plain_pairs_on_a_smooth_difference():
    crash_a, crash_b, _ = CASES["large difference"]
    u, v = _rqmc_points(7).T
    a, b = _table(crash_a(u, v)), _table(crash_b(u, v))
    rqmc = paired_crash_difference(a, b, points_per_scrambling=POINTS)
    plain = paired_crash_difference(a, b)  # as if the points were independent
    assert rqmc["ci"][1] - rqmc["ci"][0] < plain["ci"][1] - plain["ci"][0]
    assert rqmc["mcnemar_p"] is None and rqmc["scramblings"] == SCRAMBLINGS
    assert rqmc["difference"] == plain["difference"]  # the same estimate, another interval


def test_under_rqmc_the_interval_alone_decides_a_verdict():
    assert verdict(-0.1, (-0.15, -0.05), "dive", "pitch", None) == "dive safer"
    assert verdict(-0.1, (-0.15, 0.01), "dive", "pitch", None) == "no difference"
    # plain Monte Carlo keeps the exact McNemar test beside the interval
    assert verdict(-0.1, (-0.15, -0.05), "dive", "pitch", 0.2) == "no difference"
