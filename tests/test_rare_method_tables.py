"""The rare-event method comparison of docs/precision.md: its statistics on runs made up by hand."""

import math
import statistics

import pytest
from scipy import stats

from windshear.analyses.rare_method_tables import (
    agreement,
    agreement_text,
    noise_share,
    noise_share_text,
    rare_methods_markdown,
    repetition_homogeneity,
    search_text,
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


def test_the_noise_share_is_the_spread_between_repetitions_their_sampling_does_not_explain():
    # no spread beyond the sampling's: no share; a spread 10 times the sampling's: most of it
    assert noise_share(_run([1e-4] * 8, 0.1))["share"] == 0.0
    values = [1e-4 * (1 + 0.5 * k) for k in range(8)]
    found = noise_share(_run(values, 0.01))
    weights = [1 / (v * 0.01) ** 2 for v in values]
    centre = sum(w * v for w, v in zip(weights, values)) / sum(weights)
    q = sum(w * (v - centre) ** 2 for w, v in zip(weights, values))
    assert found["q"] == pytest.approx(q) and found["df"] == 7
    assert found["share"] == pytest.approx((q - 7) / q) and found["p"] < 1e-6
    assert "the noise samples' probabilities differ" in noise_share_text(_run(values, 0.01))
    assert "which is not their absence" in noise_share_text(_run([1e-4] * 8, 0.1))


def test_the_search_text_names_one_shared_search_and_its_restarts():
    run = _run([1e-4, 1.1e-4], 0.1)
    run["repetitions"][0].update(seed=0, search_runs=8009, search_restarts=1,
                                 search_abandoned_thresholds=[[180.0, 22.43, 22.43]],
                                 design_point_distance=3.95)
    run["repetitions"][1].update(seed=1, search_runs=0, design_point_distance=3.95)
    assert search_text(run) == ("One search (seed 0) took 8,009 runs, after 1 restart(s) of "
                                "chains frozen at 22.4 m, and put the design point 3.95 from "
                                "the origin; every repetition sampled around it")


@pytest.mark.parametrize("design_p, verdict", [
    (2e-6, "the two intervals overlap: no loss shown missing"),
    (1e-7, "the interval of importance sampling at the design point lies below it: that "
           "estimate misses losses"),
    (1.7e-6, "the evidence leans toward losses that estimate misses"),
    (5e-5, "lies above it, as it may: the tail leaves out the losses with a smaller f_r")])
def test_the_tail_check_bounds_the_design_point_estimate_from_below(design_p, verdict):
    from windshear.analyses.rare_method_tables import tail_check_text

    tail = {"ci": [1.5e-6, 2.5e-6], "p": 2e-6, "coordinate_name": "f_r", "threshold_z": 3.0,
            "tail_share": 1.35e-3, "runs": 16000, "losses": 24}
    design = {"method": "design-point",
              "mean": {"p": design_p, "ci": [0.9 * design_p, 1.1 * design_p]}}
    assert verdict in tail_check_text(tail, design)


def test_the_tail_losses_are_placed_against_the_design_point():
    from windshear.analyses.rare_method_tables import tail_losses_text

    design = {"repetitions": [{"search_runs": 10, "design_point": [3.0, 4.0] + [0.0] * 8}]}
    # direction (0.6, 0.8): projections 5.0, 3.5 and 6.0; one is more than 1 short of 5
    points = [[3.0, 4.0] + [0.0] * 8, [2.1, 2.8] + [0.0] * 8, [0.0, 7.5] + [0.0] * 8]
    text = tail_losses_text({"lost_points": points}, design)
    assert text == ("The tail check's 3 losses project onto the design point's direction at "
                    "3.50 to 6.00 (the design point at 5.00); 1 of them lie more than 1 short "
                    "of it")
