"""The hold-gain identification: its likelihood terms, the posterior, pooling of seeds, and the
command that reproduces it."""

import json
import math

import numpy as np
import pytest
from scipy import stats

from windshear.analyses.calibration import Candidate, identify
from windshear.analyses.hold_gain_likelihood import (
    PAPER_RUNS,
    ROUNDING_VARIANCE,
    credible_set,
    fig6_deviance,
    fig10_deviance,
    fig11_deviance,
    moments,
    pool,
    posterior,
    slope_weights,
)
from windshear.cli.main import main


def test_fig6_deviance_by_hand_with_correlated_estimates():
    rng = np.random.default_rng(1)
    u = rng.random(400)
    events = np.array([u < 0.9, u < 0.5])  # nested: strongly correlated (common random numbers)
    ours = events.mean(axis=1)
    covariance = np.cov(events.astype(float), ddof=1) / 400
    targets = [1.0, 0.45]
    smoothed = (np.round(np.array(targets) * PAPER_RUNS) + 0.5) / (PAPER_RUNS + 1)
    total = covariance + np.diag(smoothed * (1 - smoothed) / PAPER_RUNS + ROUNDING_VARIANCE)
    residual = ours - targets
    expected = residual @ np.linalg.inv(total) @ residual
    assert fig6_deviance(moments(events), targets) == pytest.approx(expected, rel=1e-10)
    # the correlation matters: treating the two estimates as independent gives another value
    independent = residual @ np.linalg.inv(np.diag(np.diag(total))) @ residual
    assert abs(independent - expected) > 0.05 * expected
    assert fig6_deviance(moments(events), ours) == pytest.approx(0.0, abs=1e-12)


def test_fig10_deviance_is_the_probit_of_the_slope():
    altitudes = [10.0, 50.0, 100.0]
    rng = np.random.default_rng(2)
    u = rng.random(300)
    crashes = np.array([u < 0.05, u < 0.1, u < 0.2])  # P(crash) rises with h_c
    w = slope_weights(altitudes)
    per_sample = w @ crashes.astype(float)
    trend = {"slope": moments(per_sample[np.newaxis, :]), "crashes": moments(crashes)}
    result = fig10_deviance(trend, altitudes)
    p = crashes.mean(axis=1)
    se = math.sqrt(per_sample.var(ddof=1) / 300 + np.sum(w ** 2 * p * (1 - p)) / PAPER_RUNS)
    assert result["slope_per_m"] == pytest.approx(np.polyfit(altitudes, p, 1)[0])
    assert result["se"] == pytest.approx(se)
    assert result["deviance"] == pytest.approx(-2 * stats.norm.logcdf(result["slope_per_m"] / se))
    falling = {"slope": moments(-per_sample[np.newaxis, :]), "crashes": trend["crashes"]}
    assert fig10_deviance(falling, altitudes)["deviance"] > 4.0


def test_fig11_deviance_is_bernoulli():
    # 19 of 20 crashes where the paper crashes, 0 of 20 where it recovers
    value = fig11_deviance([0, 19, 19], 20, [0, 1, 1])
    q = np.array([0.5, 19.5, 19.5]) / 21
    assert value == pytest.approx(-2 * (math.log(1 - q[0]) + 2 * math.log(q[1])))
    assert fig11_deviance([20, 0, 0], 20, [0, 1, 1]) > value + 15


def test_pooled_moments_equal_those_of_the_concatenated_samples():
    rng = np.random.default_rng(3)
    a, b = rng.random((2, 50)) < 0.3, rng.random((2, 70)) < 0.6
    pooled = pool({"fig6": moments(a), "fig11": {"runs": 5, "pilot": [1, 2, 3]}},
                  {"fig6": moments(b), "fig11": {"runs": 4, "pilot": [0, 1, 1]}})
    assert pooled["fig6"] == moments(np.concatenate([a, b], axis=1))
    assert pooled["fig11"] == {"runs": 9, "pilot": [1, 3, 4]}


def test_posterior_and_credible_set():
    weights = posterior([0.0, 2.0, 10.0, 30.0])
    assert weights.sum() == pytest.approx(1.0)
    assert weights[0] / weights[1] == pytest.approx(math.e)
    assert credible_set(weights) == [0, 1]  # 0.72 + 0.27 > 0.95
    assert credible_set(weights, 0.5) == [0]


def _statistics(fig6_p100, pilot_crashes, n=200):
    u = np.random.default_rng(4).random(n)
    below = np.array([u < 0.99, u < fig6_p100])
    crashes = np.array([u < 0.05 + 0.001 * h for h in (10.0, 20.0, 30.0, 40.0, 50.0, 60.0, 70.0,
                                                       80.0, 90.0, 100.0)])
    w = slope_weights([10.0 * k for k in range(1, 11)])
    return {"fig6": moments(below),
            "fig10": {"slope": moments((w @ crashes.astype(float))[np.newaxis, :]),
                      "crashes": moments(crashes)},
            "fig11": {"runs": 20, "pilot": pilot_crashes, "no_pilot": [0, 0, 0]}}


def test_identify_chooses_the_most_probable_candidate_and_its_credible_set():
    candidates = [Candidate(1.0, 1.0), Candidate(1.5, 1.0), Candidate(2.0, 1.0)]
    statistics = [_statistics(0.45, [0, 18, 17]), _statistics(0.50, [0, 15, 12]),
                  _statistics(0.80, [20, 20, 20])]
    result = identify(candidates, statistics)
    totals = [row["deviance"]["total"] for row in result["candidates"]]
    assert result["chosen"]["scale_pi"] == candidates[int(np.argmin(totals))].scale_pi
    consistent = [c["scale_pi"] for c in result["consistent"]]
    assert consistent == [candidates[i].scale_pi for i in credible_set(posterior(totals))]
    # the candidate that crashes every Fig. 11 encounter and misses Fig. 6 by 0.35 is excluded
    assert 2.0 not in consistent and 1.0 in consistent
    assert sum(row["posterior"] for row in result["candidates"]) == pytest.approx(1.0)
    assert result["consistent_gain_ranges"]["hold_kp_rad_m"][0] == 0.01


@pytest.mark.slow
def test_the_command_reproduces_its_identification_in_process_and_on_a_cluster(tmp_path, capsys,
                                                                                monkeypatch):
    arguments = ["calibrate", "hold-gains", "--samples", "3", "--seeds", "5", "6",
                 "--grid-pi", "1,1.5", "--grid-d", "1", "--noise-count", "2", "--backend", "vm"]
    assert main([*arguments, "--threads", "1", "--out", str(tmp_path / "a"), "--json"]) == 0
    first = json.loads(capsys.readouterr().out)
    # the same command again, its chunks on a local Dask cluster: the same numbers
    assert main([*arguments, "--workers", "2", "--out", str(tmp_path / "b"), "--json"]) == 0
    second = json.loads(capsys.readouterr().out)
    assert first["pooled"] == second["pooled"] and first["per_seed"] == second["per_seed"]
    assert second["executor"] != first["executor"]
    assert [entry["seed"] for entry in first["per_seed"]] == [5, 6] and first["margins"]
    saved = json.loads((tmp_path / "a" / "calibration.json").read_text())
    assert saved["pooled"] == first["pooled"]
    assert (tmp_path / "a" / "hold_gain_posterior.png").exists()
    # the seeds differ, and the pooled Fig. 11 counts are the sums of the seeds'
    per_seed = [entry["identification"]["candidates"][0] for entry in first["per_seed"]]
    pooled = first["pooled"]["candidates"][0]
    assert pooled["fig11_runs"] == 4
    assert pooled["pilot_cases"] == {}  # estimates do not pool; each seed keeps its own
    assert per_seed[0]["pilot_cases"]["30"]["n"] > 0
    assert pooled["fig11_pilot_crashes"] == [a + b for a, b in zip(
        per_seed[0]["fig11_pilot_crashes"], per_seed[1]["fig11_pilot_crashes"])]
    # every finished task was kept: --resume flies none and gives the same identification, and
    # without --resume the folder is refused
    assert len(list((tmp_path / "a" / "tasks").glob("*.json"))) == 2 * 3
    assert main([*arguments, "--out", str(tmp_path / "a")]) == 2
    assert "add --resume" in capsys.readouterr().err
    from windshear.analyses import calibration_study

    def must_not_fly(task):
        raise AssertionError(f"a kept task was flown again: {task}")

    monkeypatch.setattr(calibration_study, "run_task", must_not_fly)
    assert main([*arguments, "--threads", "1", "--out", str(tmp_path / "a"), "--resume",
                 "--json"]) == 0
    resumed = json.loads(capsys.readouterr().out)
    assert resumed["pooled"] == first["pooled"] and resumed["per_seed"] == first["per_seed"]
    # a configuration naming the same study (its samples the 3 of --samples) is the same
    # plan: its kept tasks are read back; another airframe is another plan, named
    config = tmp_path / "three.toml"
    config.write_text("[study]\nsamples = 3\n")
    without_samples = [arguments[0], arguments[1], str(config), *arguments[4:]]
    assert main([*without_samples, "--out", str(tmp_path / "a"), "--resume", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["pooled"] == first["pooled"]
    assert main([*without_samples, "--airframe", "cv880m", "--out", str(tmp_path / "a"),
                 "--resume"]) == 2
    assert "configuration_sha256 was" in capsys.readouterr().err
    # a kept task of another plan is refused, naming the field
    assert main([*arguments[:3], "4", *arguments[4:], "--out", str(tmp_path / "a"),
                 "--resume"]) == 2
    assert "samples was 3, now 4" in capsys.readouterr().err
    # a damaged task file is one clear line, not a traceback
    for kept in (tmp_path / "a" / "tasks").glob("*.json"):
        kept.write_text("{not json")
    assert main([*arguments, "--threads", "1", "--out", str(tmp_path / "a"), "--resume"]) == 2
    err = capsys.readouterr().err
    assert "is not a readable calibration task" in err and "Traceback" not in err


def test_bad_grids_are_refused_before_any_work(capsys):
    for grid in ("0", "1,x", "1,1"):
        with pytest.raises(SystemExit):
            main(["calibrate", "hold-gains", "--grid-pi", grid])
        assert "--grid-pi" in capsys.readouterr().err
