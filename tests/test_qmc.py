"""Randomised QMC: the scrambled Sobol' points keep the marginal distributions and the nets'
balance, the noise is the plain study's, the replicate intervals cover, the variance-ratio
interval covers, and an RQMC study is the same for any chunking."""

import numpy as np
import pytest
from scipy import stats

from windshear.analyses.qmc_gain import block_estimates, paired_block_estimates
from windshear.montecarlo.statistics import replicate_ratio_interval, variance_ratio
from windshear.study.config import ConfigError, config_from_dict
from windshear.study.qmc import qmc_uniforms, scrambled_block
from windshear.study.sampling import draw_sample


def _config(samples=1024, scramblings=16, **study):
    return config_from_dict({"study": {"samples": samples, "sampling": "rqmc",
                                       "scramblings": scramblings, **study}})


def test_marginals_are_the_configured_distributions():
    config = _config()
    samples = [draw_sample(config, i) for i in range(config.samples)]
    f_r = np.array([s["microburst"][0] for s in samples])
    diameter = np.array([s["microburst"][2] for s in samples])
    delay = np.array([s["pilot"].reaction_delay_s for s in samples])
    rayleigh = config.microburst["f_r"]
    assert stats.kstest(f_r, rayleigh.cdf).pvalue > 0.01
    assert stats.kstest(diameter, stats.uniform(1000.0, 2000.0).cdf).pvalue > 0.01
    assert stats.kstest(delay, config.pilot["reaction_delay_s"].cdf).pvalue > 0.01


def test_each_scrambling_is_a_balanced_net():
    # base-2 (t, m, s)-net: in every dimension each of the 2^m intervals holds one point
    block = scrambled_block(3, 5, 64)
    for column in block.T:
        counts = np.bincount(np.floor(column * 64).astype(int), minlength=64)
        assert np.all(counts == 1)
    # independent scramblings differ, the same one is reproduced
    assert not np.allclose(scrambled_block(3, 5, 64), scrambled_block(3, 6, 64))
    np.testing.assert_array_equal(qmc_uniforms(3, 5 * 64 + 7, 64), block[7])


def test_the_noise_is_the_plain_studys():
    rqmc, plain = _config(samples=128, scramblings=8), config_from_dict({"study": {"samples": 128}})
    for i in (0, 17, 127):
        a, b = draw_sample(rqmc, i), draw_sample(plain, i)
        np.testing.assert_array_equal(a["noise"], b["noise"])
        assert not np.array_equal(a["microburst"], b["microburst"])


@pytest.mark.parametrize("samples, scramblings, message", [
    (100, 16, "power of two"), (96, 16, "power of two"), (64, 4, "study.scramblings")])
def test_rqmc_sample_counts_are_checked(samples, scramblings, message):
    with pytest.raises(ConfigError, match=message):
        _config(samples=samples, scramblings=scramblings)
    with pytest.raises(ConfigError, match="only with sampling"):
        config_from_dict({"study": {"scramblings": 8}})


def test_replicate_interval_covers_a_known_probability():
    rng = np.random.default_rng(0)
    p, r, per = 0.2, 16, 40
    covered = 0
    for _ in range(400):
        events = rng.random(r * per) < p
        counted = rng.random(r * per) < 0.9
        result = replicate_ratio_interval(events, counted, np.repeat(np.arange(r), per))
        covered += result["ci"][0] <= p <= result["ci"][1]
    assert 0.92 <= covered / 400 <= 0.98


def test_replicate_interval_of_equal_blocks_is_the_t_interval_of_their_means():
    events = np.array([1, 0, 0, 0, 1, 1, 0, 0, 1, 0, 0, 0], float)
    replicate = np.repeat(np.arange(3), 4)
    result = replicate_ratio_interval(events, np.ones(12, bool), replicate)
    means = events.reshape(3, 4).mean(axis=1)
    half = stats.t.ppf(0.975, 2) * means.std(ddof=1) / np.sqrt(3)
    assert result["p"] == pytest.approx(means.mean())
    np.testing.assert_allclose(result["ci"], [max(means.mean() - half, 0), means.mean() + half])


def test_variance_ratio_interval_covers():
    rng = np.random.default_rng(1)
    covered = 0
    for _ in range(400):
        a = rng.normal(0.0, 2.0, 16)
        b = rng.normal(0.0, 1.0, 16)
        low, high = variance_ratio(a, b)["ci"]
        covered += low <= 4.0 <= high
    assert 0.92 <= covered / 400 <= 0.98


def test_block_estimates_by_hand():
    table = {"sample": np.array([0, 1, 2, 3]), "escaped": np.array([True, True, True, False]),
             "status": np.array(["ok"] * 4), "crashed": np.array([True, False, False, False]),
             "loss_of_control": np.array([False] * 4), "h_min_m": np.array([0.0, 30.0, 50.0, 9.0])}
    blocks = block_estimates(table, np.ones(4, bool), 2)
    np.testing.assert_allclose(blocks["p_crash"], [0.5, 0.0])
    np.testing.assert_allclose(blocks["p_h_min_below_40m"], [1.0, 0.0])
    np.testing.assert_allclose(blocks["h_min_median_m"], [0.0, 50.0])


def test_paired_block_estimates_by_hand():
    # two cases on samples 0-3: A crashes on 0 and 3, B on 1; sample 2 escaped only in A
    crashed = np.array([True, False, False, True, False, True, False, False])
    table = {"sample": np.array([0, 1, 2, 3, 0, 1, 2, 3]),
             "escaped": np.array([True, True, True, True, True, True, False, True]),
             "status": np.array(["ok"] * 8), "crashed": crashed,
             "loss_of_control": np.zeros(8, bool), "h_min_m": np.zeros(8)}
    a, b = np.arange(8) < 4, np.arange(8) >= 4
    # block 0: samples 0, 1 (1 - 0 and 0 - 1: mean 0); block 1: sample 3 only (1 - 0)
    np.testing.assert_allclose(paired_block_estimates(table, a, b, 2), [0.0, 1.0])


@pytest.mark.slow
def test_an_rqmc_study_is_the_same_for_any_chunking(tmp_path):
    from windshear.montecarlo.report import streamed_case_summaries
    from windshear.montecarlo.study import run_study

    config = _config(samples=64, scramblings=8, strategies=["dive"], commanded_altitudes_m=[40.0],
                     pilot=[True])
    meta = run_study(config, tmp_path / "a", chunk_size=8, backend="vm", progress=False)
    run_study(config, tmp_path / "b", chunk_size=32, backend="vm", progress=False, threads=2)
    assert (tmp_path / "a" / "samples.csv").read_text() == (tmp_path / "b" / "samples.csv").read_text()
    assert meta["sampling"] == {"method": "rqmc", "scramblings": 8, "points_per_scrambling": 8}
    (case,) = streamed_case_summaries(tmp_path / "a" / "samples.csv", points_per_scrambling=8)
    assert case["interval"].startswith("student-t") and case["scramblings"] == 8


@pytest.mark.slow
def test_the_variance_ratio_example_runs(tmp_path, load_example):
    module = load_example("qmc_variance_ratio")
    summary = module.main(["--out", str(tmp_path), "--points", "8", "--scramblings", "8",
                           "--cases", "1", "--threads", "1"])
    assert summary["samples"] == 64 and len(summary["cases"]) == 3
    assert (tmp_path / "qmc_gain.json").exists()
    assert {r["quantity"] for r in summary["cases"]} == {"p_crash", "p_h_min_below_40m",
                                                         "h_min_median_m"}


def _pair_table(path, crashed_dive):
    # pitch never crashes, dive at 40 m with the pilot crashes where told, on samples 0-3
    from windshear.montecarlo.results import COLUMN_KINDS, SAMPLE_COLUMNS

    blank = {"float": "0.0", "int": "0", "bool": "false", "str": ""}
    rows = []
    for s in range(4):
        for strategy, h_c, crashed in (("pitch", "", False), ("dive", "40.0", crashed_dive[s])):
            row = {name: blank.get(COLUMN_KINDS[name], "") for name in SAMPLE_COLUMNS}
            row.update(sample=str(s), strategy=strategy, h_c_m=h_c, pilot="true", escaped="true",
                       status="ok", crashed=str(crashed).lower(), h_min_m="50.0")
            rows.append(",".join(row[name] for name in SAMPLE_COLUMNS))
    path.write_text(",".join(SAMPLE_COLUMNS) + "\n" + "\n".join(rows) + "\n")
    return path


def test_robustness_pairs_are_compared_block_by_block(tmp_path):
    from windshear.analyses.qmc_gain import compare_pairs

    mc = _pair_table(tmp_path / "mc.csv", [True, False, True, True])
    rqmc = _pair_table(tmp_path / "rqmc.csv", [True, False, False, True])
    pairs = [(True, 40.0, ("pitch", None), ("dive", 40.0))]
    (row,) = compare_pairs(mc, rqmc, 2, pairs)
    # blocks of 2 samples: pitch - dive is (-0.5, -1.0) for MC and (-0.5, -0.5) for RQMC
    assert (row["a"], row["b"], row["pilot"]) == ("pitch", "dive@40", True)
    assert row["mc"] == pytest.approx(-0.75) and row["rqmc"] == pytest.approx(-0.5)
    assert row["var_mc"] == pytest.approx(np.var([-0.5, -1.0], ddof=1)) and row["var_rqmc"] == 0.0


@pytest.mark.slow
def test_the_robustness_pairs_example_runs(tmp_path, load_example):
    module = load_example("qmc_robustness_pairs")
    summary = module.main(["--out", str(tmp_path), "--points", "4", "--scramblings", "8",
                           "--variants", "dryden_light", "--small", "--threads", "1"])
    (variant,) = summary["variants"]
    assert variant["variant"] == "dryden_light" and len(variant["pairs"]) == 1
    assert (variant["pairs"][0]["a"], variant["pairs"][0]["b"]) == ("pitch", "dive@40")
    assert (tmp_path / "qmc_robustness_pairs.json").exists()
