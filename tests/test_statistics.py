"""Confidence limits against scipy's exact binomial limits, and their coverage."""

import numpy as np
import pytest
from scipy import stats

from windshear.montecarlo.statistics import (
    anderson_burstein,
    clopper_pearson,
    empirical_cdf,
    paired_difference,
)


@pytest.mark.parametrize("k, n", [(0, 20), (3, 50), (17, 500), (250, 500), (500, 500)])
def test_clopper_pearson_matches_scipy_exact_interval(k, n):
    exact = stats.binomtest(k, n).proportion_ci(confidence_level=0.95, method="exact")
    assert clopper_pearson(k, n) == pytest.approx((exact.low, exact.high), abs=1e-12)


def test_anderson_burstein_close_to_exact_where_it_applies():
    worst_lower, worst_upper = 0.0, 0.0
    for n in (16, 40, 100, 500, 2000):
        for k in range(0, n // 8 + 1):
            exact = stats.binomtest(k, n).proportion_ci(0.95, method="exact")
            lower, upper = anderson_burstein(k, n)
            worst_upper = max(worst_upper, abs(upper / exact.high - 1))
            if k > 0:
                worst_lower = max(worst_lower, abs(lower / exact.low - 1))
    assert worst_lower < 1e-3  # the authors' 0.1 % claim
    assert worst_upper < 1.3e-2


@pytest.mark.parametrize("method", [clopper_pearson, anderson_burstein])
@pytest.mark.parametrize("p", [0.02, 0.1])
def test_95_percent_limits_cover(method, p):
    rng = np.random.default_rng(4)
    n, trials = 500, 2000
    counts = rng.binomial(n, p, size=trials)
    covered = np.mean([lo <= p <= hi for lo, hi in (method(int(k), n) for k in counts)])
    # 2000 trials: the 99 % band of a 95 % coverage estimate is about +- 1.3 %
    assert covered >= 0.95 - 0.013


def test_empirical_cdf_counts_and_limits():
    values = np.array([-1.0, 0.0, 5.0, 10.0, np.nan])
    cdf = empirical_cdf(values, [0.0, 7.0, 20.0])
    assert cdf["n"] == 4
    np.testing.assert_allclose(cdf["cdf"], [0.5, 0.75, 1.0])
    assert np.all(cdf["lower"] <= cdf["cdf"]) and np.all(cdf["cdf"] <= cdf["upper"])


def test_paired_difference_uses_discordant_pairs():
    a = np.array([1, 1, 0, 0, 1, 0, 0, 0, 1, 1], dtype=bool)
    b = np.array([1, 0, 0, 0, 1, 0, 1, 0, 1, 0], dtype=bool)
    result = paired_difference(a, b)
    assert result["only_a"] == 2 and result["only_b"] == 1
    assert result["difference"] == pytest.approx(0.1)
    assert result["ci"][0] < 0.1 < result["ci"][1]


def test_case_masks_select_exactly_each_case_in_first_appearance_order():
    from windshear.montecarlo.report import case_masks

    rng = np.random.default_rng(5)
    n = 2000
    strategy = rng.choice(["pitch", "dive", "altitude"], n).astype(object)
    h_c = np.where(strategy == "pitch", np.nan, rng.choice([10.0, 40.0, 100.0], n))
    pilot = rng.random(n) < 0.5
    table = {"strategy": strategy, "h_c_m": h_c, "pilot": pilot}
    found = list(case_masks(table))
    seen = []  # the definition, row by row
    for s, h, p in zip(strategy, h_c, pilot):
        key = (s, None if np.isnan(h) else float(h), bool(p))
        if key not in seen:
            seen.append(key)
    assert [(s, h, p) for s, h, p, _ in found] == seen
    for s, h, p, mask in found:
        expected = (strategy == s) & (np.isnan(h_c) if h is None else h_c == h) & (pilot == p)
        assert np.array_equal(mask, expected)
    assert sum(int(m.sum()) for *_, m in found) == n
