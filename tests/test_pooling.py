"""windshear.analyses.pooling: conclusions from the pooled runs of independent seeds, with their
heterogeneity; the refusals of folders that are not seeds of one study; the pooled interval's
coverage by simulation."""

import copy

import numpy as np
import pandas as pd
import pytest

from tests.test_conclusions import HEIGHTS
from windshear.analyses.conclusion_report import check_folders, markdown_summary, text_report
from windshear.analyses.hypotheses import StudyCases, equivalent, less_likely
from windshear.analyses.pooling import PoolingError, check_poolable, pooled_frame
from windshear.montecarlo.statistics import exact_mcnemar_p, paired_table_interval

SEEDS = (11, 12, 13, 14, 15)


def independent_study(p_crash, n=500, seed=0):
    """A study whose cases crash independently of each other (their own uniforms), so two
    cases of close probability have discordant pairs both ways, as real escapes do."""
    rng = np.random.default_rng(seed)
    cases = [("pitch", None, pilot) for pilot in (True, False)] + [
        (strategy, h, pilot) for strategy in ("dive", "altitude") for h in HEIGHTS
        for pilot in (True, False)]
    rows = []
    for case in cases:
        crash = rng.random(n) < p_crash(case)
        rows.append(pd.DataFrame({
            "sample": np.arange(n), "strategy": case[0],
            "h_c_m": np.nan if case[1] is None else case[1], "pilot": case[2],
            "escaped": True, "status": "ok", "crashed": crash, "loss_of_control": False,
            "stall_triggered": rng.random(n) < 0.3,
            "h_min_m": np.where(crash, -0.1, np.where(rng.random(n) < 0.5, 20.0, 60.0))}))
    frame = pd.concat(rows, ignore_index=True)
    frame.attrs["windshear"] = {"seed": seed, "configuration": {"study": {"seed": seed}},
                                "model_fingerprint": "f" * 16, "windshear_version": "0.11.0"}
    return frame


def _seeds(p_crash, seeds=SEEDS, n=500):
    return {f"seed{s}": independent_study(p_crash, n, s) for s in seeds}


def test_the_pooled_cell_is_the_test_on_the_summed_discordant_counts():
    frames = _seeds(lambda case: 0.3 if case[0] == "altitude" else 0.25)
    pair = (("dive", 40.0, True), ("altitude", 40.0, True))
    cells = [less_likely(StudyCases(f), *pair, "crash", 0.99) for f in frames.values()]
    pooled = less_likely(StudyCases(pooled_frame(frames)), *pair, "crash", 0.99)
    only_a, only_b = sum(c["only_a"] for c in cells), sum(c["only_b"] for c in cells)
    assert (pooled["only_a"], pooled["only_b"], pooled["n"]) == (only_a, only_b, 5 * 500)
    assert pooled["mcnemar_p"] == pytest.approx(exact_mcnemar_p(only_a, only_b))
    assert pooled["ci"] == pytest.approx(list(paired_table_interval(only_a, only_b, 2500, 0.99)))


def test_a_difference_no_single_seed_decides_is_decided_by_the_pooled_runs():
    # dive 0.06 below altitude at every h_c above 20 m: one seed's Bonferroni test is too weak
    def dive_a_little_safer(case):
        return {"pitch": 0.45, "dive": 0.20, "altitude": 0.26}[case[0]]
    result = check_folders(_seeds(dive_a_little_safer))
    b = next(c for c in result["conclusions"] if c["id"] == "b")
    assert b["verdict"] == "reproduced" and b["stable"]
    assert any(row["verdict"] != "reproduced" for row in b["per_study"])
    assert all(cell["heterogeneity"]["df"] == 4 for cell in b["pooled"]["cells"])
    assert "stable" in text_report(result) and "(b) | " in markdown_summary(result)


@pytest.mark.parametrize("without_pilot, expected", [(0.22, "holds"), (0.28, "contradicted")])
def test_equivalence_on_the_pooled_runs_holds_inside_the_margin_and_fails_outside(
        without_pilot, expected):
    # pitch guidance with the pilot at 0.20: a true difference of 0.02 (inside the 0.05
    # margin) and of 0.08 (outside); the pooled interval is narrow enough to say which
    frames = _seeds(lambda case: 0.20 if case[2] else without_pilot)
    pair = (("pitch", None, True), ("pitch", None, False))
    pooled = equivalent(StudyCases(pooled_frame(frames)), *pair, "crash", 0.95, 0.05)
    assert pooled["verdict"] == expected, pooled
    c = next(c for c in check_folders(frames)["conclusions"] if c["id"] == "c")
    assert c["pooled"]["parts"][0]["verdict"] == ("holds" if expected == "holds" else "fails")


def test_seeds_that_agree_are_stable_and_one_that_differs_is_not():
    frames = _seeds(lambda case: 0.3 if case[0] == "altitude" else 0.1)
    assert all(c["stable"] for c in check_folders(frames)["conclusions"])
    frames["seed15"] = independent_study(lambda case: 0.05 if case[0] == "altitude" else 0.3,
                                         seed=15)
    a = next(c for c in check_folders(frames)["conclusions"] if c["id"] == "a")
    assert not a["stable"] and a["heterogeneity"]["significant"]


def _metadata(seed, **changes):
    record = {"seed": seed, "samples": 500, "model_fingerprint": "a" * 16,
              "windshear_version": "0.11.0",
              "configuration": {"study": {"seed": seed, "samples": 500},
                                "microburst": {"f_r": {"distribution": "rayleigh", "mean": 2.0}}}}
    for key, value in changes.items():
        record[key] = value
    return record


def test_folders_that_are_not_seeds_of_one_study_are_refused_naming_the_field():
    check_poolable({"a": _metadata(1), "b": _metadata(2)})
    with pytest.raises(PoolingError, match="same seed"):
        check_poolable({"a": _metadata(1), "b": _metadata(1)})
    other = _metadata(2)
    other["configuration"] = copy.deepcopy(other["configuration"])
    other["configuration"]["microburst"]["f_r"]["mean"] = 2.5
    with pytest.raises(PoolingError, match="'microburst' .configuration field 'microburst.f_r.mean'"):
        check_poolable({"a": _metadata(1), "b": other})
    # the same distributions, written out in one folder and left to the defaults in the other
    defaults = _metadata(2)
    defaults["configuration"] = {"study": {"seed": 2, "samples": 500}}
    check_poolable({"a": _metadata(1), "b": defaults})
    with pytest.raises(PoolingError, match="model_fingerprint"):
        check_poolable({"a": _metadata(1), "b": _metadata(2, model_fingerprint="b" * 16)})
    with pytest.raises(PoolingError, match="sensitivity-design"):
        check_poolable({"a": _metadata(1), "b": _metadata(2, design={"rows": 64})})
    with pytest.raises(PoolingError, match="rqmc"):
        check_poolable({"a": _metadata(1, sampling={"method": "rqmc"}), "b": _metadata(2)})
    # the number of samples may differ between seeds, and so may a release's version when the
    # fingerprint says the model is the same; without fingerprints the version decides
    check_poolable({"a": _metadata(1), "b": _metadata(2, samples=1000)})
    check_poolable({"a": _metadata(1), "b": _metadata(2, windshear_version="0.11.1")})
    with pytest.raises(PoolingError, match="windshear_version"):
        check_poolable({"a": _metadata(1, model_fingerprint=None),
                        "b": _metadata(2, model_fingerprint=None, windshear_version="0.10.0")})


def test_the_pooled_interval_covers_the_true_difference():
    # five seeds of 100 pairs, P(a only) = 0.10, P(b only) = 0.05: the pooled Tango interval
    rng = np.random.default_rng(5)
    covered, repetitions = 0, 1000
    for _ in range(repetitions):
        counts = rng.multinomial(100, [0.10, 0.05, 0.85], size=5).sum(axis=0)
        low, high = paired_table_interval(int(counts[0]), int(counts[1]), 500, 0.95)
        covered += low <= 0.05 <= high
    # 95 % nominal; 3.5 standard errors of 1000 repetitions below it at most
    assert covered / repetitions >= 0.95 - 3.5 * np.sqrt(0.05 * 0.95 / repetitions)


def test_pooled_paired_differences_are_the_paired_test_on_every_seeds_pairs():
    from windshear.montecarlo.pairing import pooled_paired, pooled_text
    from windshear.montecarlo.statistics import paired_difference

    rng = np.random.default_rng(9)
    seeds = [(rng.random(300) < 0.3, rng.random(300) < 0.25) for _ in range(5)]
    per_seed = [paired_difference(a, b) for a, b in seeds]
    pooled = pooled_paired(per_seed)
    together = paired_difference(np.concatenate([a for a, _ in seeds]),
                                 np.concatenate([b for _, b in seeds]))
    assert pooled["difference"] == pytest.approx(together["difference"])
    assert pooled["ci"] == pytest.approx(list(together["ci"]))
    assert pooled["mcnemar_p"] == pytest.approx(together["mcnemar_p"])
    assert pooled["heterogeneity"]["df"] == 4 and 0 <= pooled["heterogeneity"]["p"] <= 1
    assert pooled_text(pooled).endswith(f"(het. p {pooled['heterogeneity']['p']:.2f})")


def test_one_seed_gives_its_verdicts_and_says_stability_is_not_tested():
    result = check_folders({"seed11": independent_study(lambda case: 0.2, seed=11)})
    assert all(c["stable"] is None and c["heterogeneity"]["p"] is None
               for c in result["conclusions"])
    assert "stability not tested" in text_report(result)
    assert "| not tested |" in markdown_summary(result)
