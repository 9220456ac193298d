"""The rare-event method comparison of docs/precision.md: its statistics on runs made up by hand."""

import math
import statistics

import pytest
from scipy import stats

from windshear.analyses.rare_method_tables import (
    agreement,
    agreement_text,
    rare_methods_markdown,
    repetition_homogeneity,
)


def _run(estimates, cov, method="design-point", samples=2000):
    repetitions = [{"p": p, "cov": cov, "samples_per_level": samples} for p in estimates]
    mean = sum(estimates) / len(estimates)
    spread = statistics.stdev(estimates) / mean / len(estimates) ** 0.5
    return {"method": method, "repetitions": repetitions, "runs": 1000 * len(estimates),
            "mean": {"p": mean, "ci": [0.5 * mean, 1.5 * mean], "cov": spread},
            "plain_mc_runs_same_cov": (1 - mean) / (mean * spread**2) if spread else math.inf}


def test_two_runs_are_compared_by_welchs_t_on_their_repetitions():
    low, high = _run([1.0e-4, 1.2e-4, 0.9e-4, 1.1e-4], 0.1), _run([2.0e-4, 2.4e-4, 1.9e-4], 0.1,
                                                                  "subset")
    found = agreement(low, high)
    exact = stats.ttest_ind([1.0e-4, 1.2e-4, 0.9e-4, 1.1e-4], [2.0e-4, 2.4e-4, 1.9e-4],
                            equal_var=False)
    assert found["t"] == pytest.approx(exact.statistic) and found["p_value"] < 0.05
    assert found["ratio"] == pytest.approx(1.05e-4 / 2.1e-4)
    assert found["difference_ci"][1] < 0.0
    assert "they differ at the 5 % level" in agreement_text(low, high)
    same = agreement(low, low)
    assert same["t"] == 0.0 and same["p_value"] == pytest.approx(1.0)
    assert "no difference shown at the 5 % level, which is not equivalence" in agreement_text(low, low)


def test_repetitions_far_apart_for_their_own_cov_are_heterogeneous():
    assert repetition_homogeneity(_run([1e-4] * 4, 0.1))["p"] == pytest.approx(1.0)
    assert repetition_homogeneity(_run([1e-4, 3e-4, 1e-4, 3e-4], 0.05))["p"] < 1e-6
    assert repetition_homogeneity(_run([1.0e-4, 1.1e-4, 0.95e-4, 1.05e-4], 0.15))["p"] > 0.05


def test_the_table_gives_plain_monte_carlos_runs_for_the_same_cov():
    run = _run([1.0e-4, 1.2e-4, 0.9e-4, 1.1e-4], 0.1)
    table = rare_methods_markdown([("a case", run)])
    fewer = run["plain_mc_runs_same_cov"] / run["runs"]
    assert f"| {run['runs']:,} | {run['plain_mc_runs_same_cov']:,.0f} | {fewer:.0f}x |" in table
    assert "importance sampling at the design point (4 repetitions)" in table
