"""Stop at a precision (``mc run --target-ci``): the rule stops where the interval first meets
the target, the folder is then the plain study of that many samples, whatever the chunking, and
resume gives the same table."""

import csv
import json

import numpy as np
import pytest
from scipy import stats

from windshear.cli.main import main
from windshear.montecarlo.precision import PrecisionTarget
from windshear.montecarlo.study import run_precision_study, run_study
from windshear.study.config import config_from_dict

CONFIG = config_from_dict({"study": {"samples": 160, "seed": 9, "strategies": ["pitch", "dive"],
                                     "commanded_altitudes_m": [40.0], "pilot": [True]}})


def _widest_half_width(rows, samples):
    """Widest 95 % Clopper-Pearson half-width over the cases, from scipy, over samples < N."""
    widest = 0.0
    for case in {(r["strategy"], r["h_c_m"]) for r in rows}:
        mine = [r for r in rows if (r["strategy"], r["h_c_m"]) == case and int(r["sample"]) < samples
                and r["escaped"] == "true" and r["status"] == "ok"]
        lost = sum(r["crashed"] == "true" or r["loss_of_control"] == "true" for r in mine)
        interval = stats.binomtest(lost, len(mine)).proportion_ci(0.95, method="exact")
        widest = max(widest, 0.5 * (interval.high - interval.low))
    return widest


def _rows(folder):
    with open(folder / "samples.csv") as f:
        return list(csv.DictReader(f))


@pytest.mark.slow
def test_stops_at_the_first_stage_that_meets_the_target_and_is_the_plain_study(tmp_path):
    target = PrecisionTarget(0.17, step=10)
    metadata = run_precision_study(CONFIG, target, tmp_path / "t", chunk_size=5, backend="vm",
                                   progress=False)
    n = metadata["samples"]
    assert metadata["target"]["met"] and 10 < n < 160 and n % 10 == 0
    rows = _rows(tmp_path / "t")
    assert _widest_half_width(rows, n) <= 0.17 < _widest_half_width(rows, n - 10)
    assert [s["samples"] for s in metadata["target"]["stages"]] == list(range(10, n + 1, 10))
    # the folder at its stop is the plain study of n samples, and another chunking stops at the
    # same n with the same table
    run_study(CONFIG.replace(samples=n), tmp_path / "plain", chunk_size=10, backend="vm",
              progress=False)
    other = run_precision_study(CONFIG, target, tmp_path / "t10", chunk_size=10, backend="vm",
                                progress=False)
    text = (tmp_path / "t" / "samples.csv").read_text()
    assert text == (tmp_path / "plain" / "samples.csv").read_text()
    assert other["samples"] == n and text == (tmp_path / "t10" / "samples.csv").read_text()
    # resume recomputes nothing and gives the same table
    again = run_precision_study(CONFIG, target, tmp_path / "t", chunk_size=5, backend="vm",
                                progress=False, resume=True)
    assert again["samples"] == n and (tmp_path / "t" / "samples.csv").read_text() == text


def test_an_unreachable_target_stops_at_the_cap_and_says_so(tmp_path, capsys):
    config = tmp_path / "c.toml"
    config.write_text('[study]\nsamples = 20\nseed = 1\nstrategies = ["pitch"]\npilot = [true]\n')
    assert main(["mc", "run", str(config), "--out", str(tmp_path / "o"), "--target-ci", "0.01",
                 "--target-step", "10", "--chunk", "10", "--backend", "vm", "--json"]) == 0
    payload = json.loads(capsys.readouterr().out)
    assert payload["samples"] == 20 and payload["target"]["met"] is False
    assert [s["samples"] for s in payload["target"]["stages"]] == [10, 20]
    assert payload["estimator"] == "plain Monte Carlo"
    assert payload["cases"][0]["p_crash_half_width"] > 0.01


@pytest.mark.parametrize("argv, text", [
    (["--target-ci", "0.6"], "target half-width"),
    (["--target-ci", "0.05", "--target-step", "30", "--chunk", "20"], "multiple of the chunk"),
])
def test_bad_targets_are_refused_before_anything_runs(tmp_path, capsys, argv, text):
    assert main(["mc", "run", "examples/paper.toml", "--out", str(tmp_path / "o"), *argv]) == 2
    assert text in capsys.readouterr().err
    assert not (tmp_path / "o").exists()


def test_stage_sizes():
    assert PrecisionTarget(0.05, 100).stages(450, 50) == [100, 200, 300, 400, 450]
    assert PrecisionTarget(0.05, 100).stages(100, 100) == [100]
    with pytest.raises(ValueError, match="multiple"):
        PrecisionTarget(0.05, 100).stages(450, 30)


@pytest.mark.parametrize("p, target", [(0.25, 0.03), (0.05, 0.02)])
def test_the_interval_at_the_stop_still_covers(p, target):
    # the production rule (PrecisionTarget's stages, unmet_cases on the case's Clopper-Pearson
    # interval, as case_summaries gives it) on Bernoulli draws: the conservative interval at the
    # stop keeps ~95 %
    from windshear.montecarlo.precision import PrecisionTarget, unmet_cases
    from windshear.montecarlo.statistics import clopper_pearson

    rule = PrecisionTarget(target, step=100)
    rng = np.random.default_rng(5)
    covered, repetitions = 0, 400
    for _ in range(repetitions):
        draws = rng.random(20_000) < p
        for n in rule.stages(draws.size, chunk_size=100):
            case = {"p_crash_ci": clopper_pearson(int(draws[:n].sum()), n)}
            if not unmet_cases([case], rule):
                break
        low, high = case["p_crash_ci"]
        covered += low <= p <= high
    assert covered / repetitions >= 0.93


def _scrambled_events(rng, points, threshold):
    """One scrambling's 0/1 events u0 + u1 < threshold on scrambled Sobol' points of the unit
    square: P = threshold^2 / 2 exactly (threshold <= 1)."""
    from scipy.stats import qmc

    u = qmc.Sobol(2, scramble=True, seed=rng).random_base2(int(np.log2(points)))
    return (u[:, 0] + u[:, 1] < threshold).astype(float)


def _rqmc_case(events: list, points: int) -> dict:
    from windshear.montecarlo.statistics import replicate_ratio_interval

    flat = np.concatenate(events)
    found = replicate_ratio_interval(flat, np.ones(flat.size, bool),
                                     np.repeat(np.arange(len(events)), points))
    return {"p_crash_ci": found["ci"], "p": found["p"]}


@pytest.mark.parametrize("p, target", [(0.05, 0.005), (0.02, 0.002)])
def test_steins_rule_under_rqmc_covers(p, target):
    # the production rule (first stage, stein_scramblings on the case's t interval) on scrambled
    # Sobol' points with a known probability: [p - H, p + H] covers at least ~95 %
    from windshear.montecarlo.precision import (
        FIRST_STAGE_SCRAMBLINGS,
        PrecisionTarget,
        stein_scramblings,
    )

    rule, points, rng = PrecisionTarget(target), 64, np.random.default_rng(11)
    threshold = np.sqrt(2 * p)
    covered, repetitions = 0, 300
    for _ in range(repetitions):
        events = [_scrambled_events(rng, points, threshold) for _ in range(FIRST_STAGE_SCRAMBLINGS)]
        needed = stein_scramblings([_rqmc_case(events, points)], rule, len(events), 1024)
        events += [_scrambled_events(rng, points, threshold) for _ in range(needed - len(events))]
        covered += abs(_rqmc_case(events, points)["p"] - p) <= target
    assert covered / repetitions >= 0.93


def test_steins_scramblings_by_hand():
    from windshear.montecarlo.precision import PrecisionTarget, stein_scramblings

    rule = PrecisionTarget(0.01)
    cases = [{"p_crash_ci": [0.10, 0.14]}, {"p_crash_ci": [0.2, 0.21]}]
    # the widest half-width 0.02 needs (0.02 / 0.01)^2 = 4 times the first stage's 16
    assert stein_scramblings(cases, rule, 16, 1024) == 64
    assert stein_scramblings(cases, rule, 16, 40) == 40
    assert stein_scramblings(cases, rule, 16, float("inf")) == 64  # the demand, uncapped
    assert stein_scramblings([{"p_crash_ci": [0.2, 0.21]}], rule, 16, 1024) == 16
    with pytest.raises(ValueError, match="must divide the 32 points of a scrambling"):
        rule.rqmc_first_stage(512, 24, 32)


@pytest.mark.slow
def test_an_rqmc_study_stops_by_steins_rule_and_is_the_rqmc_study_of_its_size(tmp_path):
    config = config_from_dict({"study": {"samples": 64, "seed": 9, "sampling": "rqmc",
                                         "scramblings": 32, "strategies": ["pitch"],
                                         "commanded_altitudes_m": [40.0], "pilot": [True]}})
    first_stage = run_precision_study(config, PrecisionTarget(0.3), tmp_path / "probe",
                                      chunk_size=2, backend="auto", progress=False)
    reached = first_stage["target"]["stages"][0]["widest_half_width"]
    # a target 0.8 times the first stage's half-width asks for about 1.6 times its scramblings
    target = PrecisionTarget(0.8 * reached)
    metadata = run_precision_study(config, target, tmp_path / "t", chunk_size=2, backend="auto",
                                   progress=False)
    first, *second = metadata["target"]["stages"]
    assert first["scramblings"] == 16 and first["samples"] == 32
    scramblings = metadata["sampling"]["scramblings"]
    assert scramblings == first["scramblings_needed"] == metadata["samples"] // 2
    assert len(second) == 1 and 16 < scramblings <= 32 and metadata["target"]["met"]
    assert metadata["sampling"]["points_per_scrambling"] == 2
    plain = config.replace(samples=metadata["samples"], scramblings=scramblings)
    run_study(plain, tmp_path / "plain", chunk_size=4, backend="auto", progress=False)
    assert (tmp_path / "t" / "samples.csv").read_text() == \
        (tmp_path / "plain" / "samples.csv").read_text()


def test_an_rqmc_target_whose_chunk_does_not_divide_a_scrambling_is_refused(tmp_path, capsys):
    config = tmp_path / "q.toml"
    config.write_text('[study]\nsamples = 512\nseed = 1\nsampling = "rqmc"\nscramblings = 16\n'
                      'strategies = ["pitch"]\npilot = [true]\n')
    assert main(["mc", "run", str(config), "--out", str(tmp_path / "o"), "--target-ci", "0.05",
                 "--chunk", "24"]) == 2
    assert "must divide the 32 points of a scrambling" in capsys.readouterr().err
    assert not (tmp_path / "o").exists()
