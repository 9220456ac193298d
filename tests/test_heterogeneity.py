"""windshear.montecarlo.heterogeneity: the homogeneity test of per-seed estimates, against
scipy's Pearson chi-square and, by simulation, its size and power at the study's sizes."""

import numpy as np
import pytest
from scipy import stats

from windshear.montecarlo.heterogeneity import (
    binomial_moments,
    homogeneity_test,
    paired_moments,
)

SEEDS, RUNS, REPETITIONS = 5, 466, 2000
"""Five seeds of the paper study's escapes per case; repetitions of each simulation."""


def _rejections(draw, rng, level=0.05):
    """Share of REPETITIONS simulated studies whose test rejects at ``level``."""
    rejected = 0
    for _ in range(REPETITIONS):
        rejected += homogeneity_test(*zip(*draw(rng)))["p"] < level
    return rejected / REPETITIONS


def _paired_draw(p_only_a, p_only_b, last_only_a=None):
    def draw(rng):
        moments = []
        for seed in range(SEEDS):
            a = last_only_a if last_only_a is not None and seed == SEEDS - 1 else p_only_a
            only_a, only_b, _ = rng.multinomial(RUNS, [a, p_only_b, 1 - a - p_only_b])
            moments.append(paired_moments(only_a, only_b, RUNS))
        return moments
    return draw


def test_zero_one_scores_give_pearsons_chi_square_of_the_seeds_by_outcomes_table():
    events = np.array([120, 131, 108, 140, 117])
    runs = np.array([466, 464, 468, 466, 465])
    result = homogeneity_test(*zip(*[binomial_moments(e, n) for e, n in zip(events, runs)]))
    table = np.vstack([events, runs - events])
    chi2, p, dof, _ = stats.chi2_contingency(table, correction=False)
    assert result["q"] == pytest.approx(chi2, rel=1e-12)
    assert result["p"] == pytest.approx(p, rel=1e-10) and result["df"] == dof == 4


def test_paired_moments_are_those_of_the_minus_one_zero_one_score():
    scores = np.r_[np.ones(7), -np.ones(3), np.zeros(40)]
    n, mean, variance = paired_moments(7, 3, 50)
    assert (n, mean) == (50, pytest.approx(scores.mean()))
    assert variance == pytest.approx(scores.var())


def test_identical_seeds_and_a_single_seed_are_homogeneous():
    assert homogeneity_test([500] * 3, [0.1] * 3, [0.09] * 3)["p"] == pytest.approx(1.0)
    assert homogeneity_test([500], [0.2], [0.16])["p"] == 1.0
    # no discordant pair anywhere: every score is 0, nothing can differ
    assert homogeneity_test([500, 500], [0.0, 0.0], [0.0, 0.0])["p"] == 1.0


@pytest.mark.parametrize("p_only_a, p_only_b", [(0.08, 0.03), (0.02, 0.01), (0.004, 0.002),
                                                (0.15, 0.15)])
def test_the_size_of_the_paired_test_is_its_level(p_only_a, p_only_b):
    rate = _rejections(_paired_draw(p_only_a, p_only_b), np.random.default_rng(7))
    # 0.05 within 3.5 binomial standard errors of 2000 repetitions; never liberal beyond that
    assert rate <= 0.05 + 3.5 * np.sqrt(0.05 * 0.95 / REPETITIONS)
    if p_only_a * RUNS >= 5:
        assert rate >= 0.05 - 3.5 * np.sqrt(0.05 * 0.95 / REPETITIONS)


@pytest.mark.parametrize("p", [0.3, 0.02])
def test_the_size_of_the_binomial_test_is_its_level(p):
    def draw(rng):
        return [binomial_moments(rng.binomial(RUNS, p), RUNS) for _ in range(SEEDS)]
    rate = _rejections(draw, np.random.default_rng(11))
    assert abs(rate - 0.05) <= 3.5 * np.sqrt(0.05 * 0.95 / REPETITIONS)


def test_one_seed_with_another_difference_is_found():
    # four seeds at a difference of 0.05, the fifth at 0.13: found in most studies (power)
    rate = _rejections(_paired_draw(0.08, 0.03, last_only_a=0.16), np.random.default_rng(3))
    assert rate > 0.9
