"""windshear.analyses.design_pooling: replicates of a design (design seed, validation seed)
pooled: paired differences add their discordant counts, the objective its escapes, and the
optimism and chosen values get a t interval over the replicates."""

import pytest
from scipy import stats

from windshear.analyses.design_pooling import (
    pooled_design,
    pooled_design_markdown,
    pooled_trade_markdown,
)
from windshear.montecarlo.statistics import exact_mcnemar_p, mean_interval


def _replicate(seed, only_a, only_b, p_out, pitch_deg):
    paired = {"difference": (only_a - only_b) / 460, "ci": [-0.1, 0.1], "n": 460,
              "only_a": only_a, "only_b": only_b, "mcnemar_p": exact_mcnemar_p(only_a, only_b)}
    return {"seed": seed, "design": {"escape_pitch_deg": pitch_deg, "stall_alpha_deg": 15.0},
            "problem": {"parameters": {"escape_pitch_deg": [8.0, 22.0],
                                       "stall_alpha_deg": [12.0, 17.0]}},
            "out_of_sample": {"seed": seed + 100, "design": {"p": p_out, "ci": [0, 1], "n": 460},
                              "vs": {"pitch": paired}},
            "optimism": 0.01 * (seed % 3 - 1)}


def test_replicates_pool_their_pairs_escapes_and_choices():
    results = [_replicate(s, 10, 70 + s, 0.15, 10.0 + s) for s in range(5)]
    pooled = pooled_design(results)
    vs = pooled["vs"]["pitch"]
    assert (vs["only_a"], vs["only_b"], vs["n"]) == (50, 5 * 70 + 10, 2300)
    assert vs["mcnemar_p"] == pytest.approx(exact_mcnemar_p(50, 360))
    assert pooled["out_of_sample"]["n"] == 2300
    assert pooled["out_of_sample"]["p"] == pytest.approx(round(0.15 * 460) / 460)
    assert pooled["parameters"]["escape_pitch_deg"] == mean_interval([10, 11, 12, 13, 14])
    assert pooled["design_seeds"] == [0, 1, 2, 3, 4]
    table = pooled_design_markdown(results)
    assert "| design - pitch | -0.135" in table and "chosen escape_pitch_deg" in table


def test_replicates_whose_designs_differ_in_effect_are_heterogeneous():
    same = pooled_design([_replicate(s, 10, 70, 0.15, 11.0) for s in range(5)])
    assert same["vs"]["pitch"]["heterogeneity"]["p"] == pytest.approx(1.0)
    apart = pooled_design([_replicate(s, 10, 70 if s < 4 else 10, 0.15, 11.0) for s in range(5)])
    assert apart["vs"]["pitch"]["heterogeneity"]["p"] < 1e-4


def test_the_trade_pools_crashes_and_stalls_and_lists_the_medians():
    results = []
    for s, median in enumerate((50.0, 52.0, 54.0, 56.0, 58.0)):
        r = _replicate(s, 10, 70, 0.15, 11.0)
        r["out_of_sample"]["trade"] = {
            name: {"p_crash": 0.2, "p_stall": 0.5, "h_min_median_m": median, "n": 100}
            for name in ("design", "pitch", "dive 40 m", "altitude 100 m")}
        results.append(r)
    table = pooled_trade_markdown(results)
    # scipy's exact (Clopper-Pearson) limits of 100 and 250 events in the 500 pooled escapes
    crash = stats.binomtest(100, 500).proportion_ci(method="exact")
    stall = stats.binomtest(250, 500).proportion_ci(method="exact")
    assert (f"| design | 0.200 [{crash.low:.3f}, {crash.high:.3f}] | 0.500 [{stall.low:.3f}, "
            f"{stall.high:.3f}] | 50.0, 52.0, 54.0, 56.0, 58.0 |") in table


def test_replicates_that_share_a_seed_are_refused():
    results = [_replicate(s, 10, 70, 0.15, 11.0) for s in (0, 2)]
    results[1]["out_of_sample"]["seed"] = 100  # the first replicate's validation seed
    with pytest.raises(ValueError, match="distinct design and validation seeds"):
        pooled_design(results)


def test_the_statements_say_when_every_choice_sits_at_a_bound():
    from windshear.analyses.design_pooling import pooled_design_statements

    inside = pooled_design_statements([_replicate(s, 10, 70, 0.15, 11.0 + s) for s in range(5)])
    assert "edge of the search" not in inside and "design minus pitch" in inside
    edge = pooled_design_statements([_replicate(s, 10, 70, 0.15, 8.1 + 0.1 * s) for s in range(5)])
    assert "every chosen escape_pitch_deg lies within 1.4 of its lower bound 8" in edge
