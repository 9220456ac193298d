"""The paper's conclusions as hypotheses (windshear.analyses): synthetic studies where a
conclusion holds, where it fails and where it depends on the study, and each test's verdicts."""

import json

import numpy as np
import pandas as pd
import pytest

from windshear.analyses.conclusion_report import check_folders, text_report
from windshear.analyses.conclusions import check_study
from windshear.analyses.fig11 import fig11_conclusion
from windshear.analyses.hypotheses import (
    StudyCases,
    equivalent,
    larger_effect,
    less_likely,
    matches_published,
)

HEIGHTS = (10.0, 20.0, 30.0, 40.0, 100.0)


def synthetic_study(p_crash, n=500, seed=0, p_stall=None, below_40=None):
    """A study frame whose case (strategy, h_c, pilot) crashes with probability p_crash(case).

    Every case reads the same uniform per sample (common random numbers), so a case with a
    smaller probability crashes on a subset of the samples of one with a larger.
    """
    rng = np.random.default_rng(seed)
    u, v, w = rng.random(n), rng.random(n), rng.random(n)
    rows = []
    cases = [("pitch", None, pilot) for pilot in (True, False)] + [
        (strategy, h, pilot) for strategy in ("dive", "altitude") for h in HEIGHTS
        for pilot in (True, False)]
    for case in cases:
        crash = u < p_crash(case)
        stall = v < (p_stall(case) if p_stall else 0.3)
        low = w < (below_40(case) if below_40 else 0.5)
        rows.append(pd.DataFrame({
            "sample": np.arange(n), "strategy": case[0],
            "h_c_m": np.nan if case[1] is None else case[1], "pilot": case[2],
            "escaped": True, "status": "ok", "crashed": crash, "loss_of_control": False,
            "stall_triggered": stall, "h_min_m": np.where(crash, -0.1, np.where(low, 20.0, 60.0))}))
    frame = pd.concat(rows, ignore_index=True)
    frame.attrs["windshear"] = {"seed": seed}
    return frame


def altitude_worst(case):
    strategy, h, pilot = case
    return {"pitch": 0.2, "dive": 0.1, "altitude": 0.6}[strategy]


def altitude_best(case):
    return {"pitch": 0.4, "dive": 0.3, "altitude": 0.05}[case[0]]


def _by_id(results):
    return {r["id"]: r for r in results}


def test_conclusion_a_reproduced_when_altitude_guidance_crashes_most():
    results = _by_id(check_study(StudyCases(synthetic_study(altitude_worst))))
    assert results["a"]["verdict"] == "reproduced"
    cells = [c for part in results["a"]["parts"] for c in part["cells"]]
    assert len(cells) == 2 * len(HEIGHTS) and all(c["verdict"] == "holds" for c in cells)
    # simultaneous over the part's five commanded altitudes (Bonferroni)
    assert cells[0]["confidence"] == pytest.approx(1 - 0.05 / len(HEIGHTS))


def test_conclusion_a_not_reproduced_when_altitude_guidance_crashes_least():
    results = _by_id(check_study(StudyCases(synthetic_study(altitude_best))))
    assert results["a"]["verdict"] == "not reproduced"
    assert all(c["verdict"] == "contradicted" for part in results["a"]["parts"]
               for c in part["cells"])


def test_a_conclusion_that_differs_between_studies_is_not_stable():
    result = check_folders({"seed1": synthetic_study(altitude_worst, seed=1),
                            "seed2": synthetic_study(altitude_best, seed=2),
                            "seed3": synthetic_study(altitude_worst, seed=3)})
    a = next(c for c in result["conclusions"] if c["id"] == "a")
    # the seeds disagree far beyond sampling: heterogeneity rejects, whatever the pooled verdict
    assert not a["stable"] and a["heterogeneity"]["p"] < 1e-6
    assert not a["per_seed_verdicts_agree"]
    assert [row["verdict"] for row in a["per_study"]] == ["reproduced", "not reproduced",
                                                          "reproduced"]
    assert [row["seed"] for row in a["per_study"]] == [1, 2, 3]
    json.dumps(result)  # the JSON of mc conclusions
    assert "NOT stable" in text_report(result)


def test_partly_when_a_claim_holds_at_some_commanded_altitudes_only():
    def mixed(case):
        strategy, h, pilot = case
        if strategy == "altitude":
            return 0.6 if h is not None and h <= 20.0 else 0.2
        return {"pitch": 0.2, "dive": 0.1}[strategy]
    results = _by_id(check_study(StudyCases(synthetic_study(mixed))))
    assert results["a"]["verdict"] == "partly"
    versus_pitch = results["a"]["parts"][0]
    assert [c["verdict"] for c in versus_pitch["cells"]] == ["holds", "holds", "inconclusive",
                                                             "inconclusive", "inconclusive"]
    assert versus_pitch["verdict"] == "partly"


@pytest.mark.parametrize("without_pilot, expected", [(0.25, "holds"), (0.45, "contradicted"),
                                                    (0.30, "inconclusive")])
def test_equivalence_holds_contradicts_or_is_inconclusive(without_pilot, expected):
    # margin 0.05: a true difference of 0, 0.20 and exactly the margin
    cases = StudyCases(synthetic_study(lambda case: 0.25 if case[2] else without_pilot))
    cell = equivalent(cases, ("pitch", None, True), ("pitch", None, False), "crash", 0.95, 0.05)
    assert cell["verdict"] == expected, cell


def test_less_likely_and_larger_effect_on_common_random_numbers():
    def with_pilot_worse_low(case):
        strategy, h, pilot = case
        if strategy != "altitude":
            return 0.2
        return 0.1 + (0.4 if pilot and h == 10.0 else 0.05 if pilot else 0.0)
    cases = StudyCases(synthetic_study(with_pilot_worse_low))
    cell = less_likely(cases, ("altitude", 10.0, False), ("altitude", 10.0, True), "crash", 0.95)
    assert cell["verdict"] == "holds" and cell["difference"] == pytest.approx(-0.4, abs=0.06)
    effect = larger_effect(cases, (("altitude", 10.0, True), ("altitude", 10.0, False)),
                           (("altitude", 100.0, True), ("altitude", 100.0, False)), "crash", 0.95)
    assert effect["verdict"] == "holds" and effect["difference"] == pytest.approx(0.35, abs=0.06)
    reverse = larger_effect(cases, (("altitude", 100.0, True), ("altitude", 100.0, False)),
                            (("altitude", 10.0, True), ("altitude", 10.0, False)), "crash", 0.95)
    assert reverse["verdict"] == "contradicted"


def test_an_order_claim_needs_the_exact_test_too():
    # 4 of 10 samples crash in one case only: Tango's interval excludes 0, exact McNemar p = 0.125
    def four_more(case):
        return 0.4 if case[0] == "dive" else 0.0
    frame = synthetic_study(four_more, n=10, seed=15)  # seed 15: exactly 4 of the 10 crash
    cases = StudyCases(frame)
    dive = frame[(frame.strategy == "dive") & (frame.h_c_m == 10.0) & frame.pilot]
    assert int(dive.crashed.sum()) == 4
    cell = less_likely(cases, ("pitch", None, True), ("dive", 10.0, True), "crash", 0.95)
    assert cell["ci"][1] < 0 and cell["mcnemar_p"] == pytest.approx(0.125)
    assert cell["verdict"] == "inconclusive"


def test_published_value_compared_with_both_sampling_errors():
    cases = StudyCases(synthetic_study(altitude_worst, below_40=lambda case: 0.0))
    # pitch: P(h_min < 40) = P(crash) = 0.2 here
    same = matches_published(cases, ("pitch", None, True), "below_40", 0.2, 500, 0.005, 0.95,
                             0.1)
    other = matches_published(cases, ("pitch", None, True), "below_40", 0.33, 500, 0.005, 0.95,
                              0.1)
    assert same["verdict"] == "holds" and other["verdict"] == "contradicted"
    assert same["ci"][0] < 0 < same["ci"][1]
    # an interval that contains 0 but not inside the margin is no agreement
    loose = matches_published(cases, ("pitch", None, True), "below_40", 0.2, 500, 0.005, 0.95,
                              0.02)
    assert loose["verdict"] == "inconclusive"


def test_a_study_too_small_to_test_anything_is_not_decided_rather_than_not_reproduced():
    """Issue 33: three samples gave "not reproduced" for (a)-(f) and "reproduced" for Fig. 6."""
    cases = StudyCases(synthetic_study(altitude_worst, n=3, below_40=lambda case: 0.33))
    results = _by_id(check_study(cases))
    verdicts = {identifier: r["verdict"] for identifier, r in results.items()}
    assert all(verdicts[c] == "not decided" for c in "abcdef"), verdicts
    assert verdicts["fig6"] != "reproduced"
    fig6_at_20 = _by_id(check_study(StudyCases(synthetic_study(
        altitude_worst, n=20, below_40=lambda case: 0.33))))["fig6"]
    assert fig6_at_20["verdict"] != "reproduced"


def test_fig6_leaves_calibration_targets_out_of_the_verdict():
    fig6 = _by_id(check_study(StudyCases(synthetic_study(altitude_worst))))["fig6"]
    part = fig6["parts"][0]
    assert {c["a"] for c in part["calibration_targets"]} == {"altitude 100 m, pilot"}
    assert "altitude 100 m, pilot" not in {c["a"] for c in part["cells"]}


def test_fig11_outcomes_as_binomial_hypotheses():
    as_paper = {"2,2": {"runs": 20, "pilot_crashes": 0, "no_pilot_crashes": 0},
                "2,3": {"runs": 20, "pilot_crashes": 20, "no_pilot_crashes": 0},
                "3,2": {"runs": 20, "pilot_crashes": 19, "no_pilot_crashes": 0}}
    assert fig11_conclusion(as_paper)["verdict"] == "reproduced"
    # one crash in twenty for (3, 2): the paper's crash is contradicted, the rest holds
    one_seed = {**as_paper, "3,2": {"runs": 20, "pilot_crashes": 1, "no_pilot_crashes": 0}}
    result = fig11_conclusion(one_seed)
    assert result["verdict"] == "partly"
    assert [c["verdict"] for c in result["parts"][0]["cells"]] == ["holds", "holds",
                                                                  "contradicted"]
    # half the seeds: neither side can be claimed
    coin = {**as_paper, "2,3": {"runs": 20, "pilot_crashes": 10, "no_pilot_crashes": 0}}
    assert fig11_conclusion(coin)["parts"][0]["cells"][1]["verdict"] == "inconclusive"


def test_study_cases_refuse_cases_on_different_samples():
    frame = synthetic_study(altitude_worst, n=20)
    frame = frame.drop(frame.index[(frame.strategy == "pitch") & (frame["sample"] == 3)])
    with pytest.raises(ValueError, match="same samples"):
        StudyCases(frame)


@pytest.mark.slow
def test_mc_conclusions_on_two_study_folders(tmp_path, capsys, small_studies):
    from windshear.cli.main import main

    folders = small_studies(6, (10, 40, 100), (3, 4))
    capsys.readouterr()
    assert main(["mc", "conclusions", *folders, "--json", "--fig11-seeds", "2",
                 "--backend", "vm"]) == 0
    payload = json.loads(capsys.readouterr().out)
    assert [c["id"] for c in payload["conclusions"]] == ["a", "b", "c", "d", "e", "f", "fig6",
                                                        "fig11"]
    for conclusion in payload["conclusions"]:
        assert [row["seed"] for row in conclusion["per_study"]] == [3, 4]
        assert conclusion["stable"] == (conclusion["heterogeneity"]["p"] >= 0.05)
        assert conclusion["pooled"]["verdict"] == conclusion["verdict"]
        pooled_n = [c["n"] for c in conclusion["pooled"]["cells"] if conclusion["id"] != "fig11"]
        seed_n = [[c["n"] for part in row["parts"] for c in part["cells"]]
                  for row in conclusion["per_study"]]
        assert pooled_n == [sum(ns) for ns in zip(*seed_n)] or conclusion["id"] == "fig11"
    assert payload["seeds"] == [3, 4] and payload["model_fingerprint"]
    # Fig. 11 flown on two Dask workers, one folder each, gives the same conclusions
    assert main(["mc", "conclusions", *folders, "--json", "--fig11-noise-count", "2",
                 "--backend", "vm", "--workers", "2", "--quiet"]) == 0
    assert json.loads(capsys.readouterr().out)["conclusions"] == payload["conclusions"]
    # one seed twice (here through a symlink) is one folder, not two seeds
    (tmp_path / "again").symlink_to(folders[0])
    assert main(["mc", "conclusions", folders[0], str(tmp_path / "again")]) == 2
    assert "same folder" in capsys.readouterr().err
    assert main(["mc", "conclusions", str(tmp_path / "nothing")]) == 2
    assert "not a finished study folder" in capsys.readouterr().err
