"""docs/precision.md's tables (windshear.analyses.precision_tables) on results built by hand."""

import numpy as np
import pytest
from scipy import stats

from windshear.analyses.precision_tables import (
    group_coverage,
    qmc_markdown,
    rare_markdown,
    ratio_summary,
)


def _qmc(ratios, cis):
    cases = [{"quantity": q, "ratio": r, "ci": c}
             for q in ("p_crash", "p_h_min_below_40m", "h_min_median_m") for r, c in zip(ratios, cis)]
    return {"samples": 512, "cases": cases}


def test_the_ratio_summary_counts_intervals_wholly_above_and_below_one():
    result = _qmc([4.0, 2.0, 0.5, float("nan")], [[1.5, 9.0], [0.8, 5.0], [0.2, 0.9], [0, 1]])
    s = ratio_summary(result, "p_crash")
    assert s["cases"] == 3 and s["above"] == 1 and s["below"] == 1
    assert s["median"] == pytest.approx(2.0)
    assert "| P(crash) | 2.00 (1.25-3.00) | 1 of 3 |" in qmc_markdown(result)


def test_group_coverage_is_the_t_interval_of_each_group_of_four():
    p = np.array([1.0, 2.0, 3.0, 4.0, 10.0, 10.1, 10.2, 10.3])
    half = stats.t.ppf(0.975, 3) * np.std([1, 2, 3, 4], ddof=1) / 2
    assert group_coverage(p, 2.5 + 0.99 * half) == (1, 2)
    assert group_coverage(p, 2.5 + 1.01 * half) == (0, 2)


def test_the_rare_table_keeps_a_failed_repetition_in_its_place():
    result = {"repetitions": [{"seed": 0, "p": 2e-4, "cov": 0.17, "levels": 4, "runs": 20000},
                              {"seed": 2, "p": 1e-4, "cov": 0.18, "levels": 5, "runs": 25000}],
              "failed_repetitions": [{"seed": 1, "error": "variance", "runs": 35000}],
              "mean": {"p": 1.5e-4, "ci": [1e-4, 2e-4], "cov": 0.3}, "runs": 45000}
    rows = rare_markdown(result).splitlines()
    assert [row.split("|")[1].strip() for row in rows[2:5]] == ["0", "1", "2"]
    assert "failed inside OpenTURNS (variance)" in rows[3]
    assert rows[-1].startswith("| **mean of 2** | **1.50e-04, 95 % [1.00e-04, 2.00e-04]**")
