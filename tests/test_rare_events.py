"""Subset simulation (OpenTURNS): an analytic limit state with a known small probability, the
windshear limit state against the simulator, reproducibility, and the command."""

import json
import math

import numpy as np
import pytest
from scipy import stats

pytest.importorskip("openturns")

from windshear.analyses.rare_events import (  # noqa: E402
    PLATEAU_TIE_BREAK_M_PER_S,
    CrashLimitState,
    subset_simulation,
)
from windshear.cli.main import main  # noqa: E402
from windshear.guidance.simulate import simulate  # noqa: E402
from windshear.montecarlo.statistics import mean_interval  # noqa: E402
from windshear.study.config import config_from_dict  # noqa: E402

P_TRUE = 1e-4
BETA = stats.norm.isf(P_TRUE)


def _linear(z):
    # g = beta - sum(z) / sqrt(10): P(g <= 0) = Phi(-beta) = 1e-4 exactly
    return BETA - np.asarray(z).sum(axis=1) / math.sqrt(10.0)


def test_the_interval_contains_a_known_small_probability_in_most_seeds():
    # "most": OpenTURNS' CoV leaves out part of the chains' correlation (on this problem it is
    # 0.27 where the estimates spread by 0.34), so the nominal 95 % covers about 88 %
    results = [subset_simulation(_linear, 1000, seed=seed) for seed in range(20)]
    for name in ("ci", "ci_lognormal"):
        assert sum(r[name][0] <= P_TRUE <= r[name][1] for r in results) >= 14
    # unbiased: the mean of 20 estimates within 3 of its standard errors
    values = np.array([r["p"] for r in results])
    assert abs(values.mean() - P_TRUE) < 3 * values.std(ddof=1) / math.sqrt(20)
    assert all(r["levels"] in (4, 5) and r["runs"] == 1000 * r["levels"] for r in results)


def test_same_seed_same_estimate():
    a, b = subset_simulation(_linear, 300, seed=7), subset_simulation(_linear, 300, seed=7)
    assert a["p"] == b["p"] and a["thresholds"] == b["thresholds"]
    assert subset_simulation(_linear, 300, seed=8)["p"] != a["p"]


def test_the_limit_state_is_the_simulators_h_min():
    config = config_from_dict({})
    g = CrashLimitState(config, "dive", 40.0, False, threads=1)
    z = np.random.default_rng(4).standard_normal((6, 10))
    values = g(z)
    for value, sample in zip(values, g.samples(z)):
        run = simulate("dive", h_c=40.0, microburst=sample["microburst"], pilot=None)
        s = run.summary
        if s["outcome"] in ("crashed", "loss_of_control", "crashed_without_alarm"):
            assert value <= 0.0  # lost, alarm or not
        elif not s["escaped"]:  # safe: the start height, its plateau's ties broken
            assert value == pytest.approx(config.settings.start_altitude_m
                                          + PLATEAU_TIE_BREAK_M_PER_S * s["t_end_s"], abs=1e-9)
            assert 0 < value - config.settings.start_altitude_m < 0.2
        else:
            assert value == pytest.approx(s["h_min_m"], abs=1e-9) and value > 0.0
    assert g.runs == 6


@pytest.mark.slow
def test_threads_do_not_change_the_estimate():
    config = config_from_dict({})
    estimates = [subset_simulation(CrashLimitState(config, "dive", 40.0, False, threads=t), 50,
                                   seed=3) for t in (1, 2)]
    assert estimates[0]["p"] == estimates[1]["p"]
    assert estimates[0]["thresholds"] == estimates[1]["thresholds"]


def test_the_command(tmp_path, capsys):
    out = tmp_path / "rare" / "rare.json"
    assert main(["mc", "rare", "examples/paper.toml", "--strategy", "dive", "--hc", "40",
                 "--samples-per-level", "100", "--repeat", "2", "--out", str(out.parent),
                 "--json", "--backend", "vm"]) == 0
    payload = json.loads(capsys.readouterr().out)
    assert payload["strategy"] == "dive" and payload["pilot"] is False
    assert len(payload["repetitions"]) == 2 and payload["runs"] >= 400
    assert payload["usable"] is True and payload["unusable_because"] == []
    nearest = payload["likeliest_loss"]  # the lost encounter nearest the origin, over both
    assert nearest["distance"] == min(r["likeliest_loss"]["distance"]
                                      for r in payload["repetitions"])
    assert set(nearest["microburst"]) == {"f_r", "f_h", "D_m", "x_c_m", "y_c_m"}
    assert json.loads(out.read_text())["mean"]["p"] == payload["mean"]["p"]
    assert main(["mc", "rare", "examples/paper.toml", "--strategy", "dive", "--hc", "0"]) == 2
    assert "--hc" in capsys.readouterr().err


@pytest.mark.slow
def test_the_interval_over_repetitions_covers():
    # what --repeat K reports: a t interval over K independent repetitions, which does not rely
    # on OpenTURNS' CoV
    covered, groups, k = 0, 20, 4
    for j in range(groups):
        values = np.array([subset_simulation(_linear, 500, seed=1000 + k * j + i)["p"]
                           for i in range(k)])
        low, high = mean_interval(values)["ci"]
        covered += low <= P_TRUE <= high
    assert covered >= 17


@pytest.mark.slow
def test_the_validation_example_runs(tmp_path, load_example):
    module = load_example("rare_event_validation")
    summary = module.main(["--out", str(tmp_path), "--samples", "100", "--repeat", "2",
                           "--per-level", "50", "--threads", "1"])
    assert summary["plain_monte_carlo"]["runs"] == 100 and summary["repetitions"] == 2
    assert 0 <= summary["covered"] <= 2 and (tmp_path / "rare_validation.json").exists()


def test_settings_that_cannot_support_an_estimate_are_refused_before_any_run(capsys):
    with pytest.raises(SystemExit) as exit_status:
        main(["mc", "rare", "examples/paper.toml", "--strategy", "dive",
              "--samples-per-level", "10"])
    assert exit_status.value.code == 2 and "--samples-per-level" in capsys.readouterr().err
    from windshear.analyses.rare_events import rare_crash_probability

    with pytest.raises(ValueError, match="samples_per_level = 50 is too small: at least 100"):
        rare_crash_probability(config_from_dict({}), "dive", 40.0, False, 50)


def test_a_degenerate_or_failed_repetition_makes_the_estimate_unusable(monkeypatch, tmp_path,
                                                                       capsys):
    from windshear.analyses import rare_events

    # by seed, not by call: each repetition is flown in a child process of its own
    def fake(limit_state, samples_per_level, seed, **kwargs):
        if seed == 1:
            raise RuntimeError("variance estimate must be >= 0")
        return {"p": 7.2e-7, "cov": 0.0, "ci": [7.2e-7, 7.2e-7], "ci_lognormal": [0, 0],
                "levels": 6, "runs": 600, "seed": seed}

    monkeypatch.setattr(rare_events, "subset_simulation", fake)
    monkeypatch.setattr(rare_events, "CrashLimitState", _fake_limit_state)
    out = tmp_path / "rare.json"
    assert main(["mc", "rare", "examples/paper.toml", "--strategy", "dive", "--repeat", "2",
                 "--out", str(tmp_path)]) == 1
    captured = capsys.readouterr()
    assert "NOT USABLE" in captured.out and "no interval (degenerate)" in captured.out
    assert "plain Monte Carlo would need" not in captured.out
    assert "variance estimate must be >= 0" in captured.err
    saved = json.loads(out.read_text())
    assert saved["usable"] is False and saved["failed_repetitions"][0]["seed"] == 1
    assert len(saved["unusable_because"]) == 2


def _fake_limit_state(*args, noise_sample=0, **kwargs):
    return type("G", (), {"runs": 0, "counts": {}, "executor": None,
                          "noise_sample": noise_sample})()


def _fake_subset(flown: list):
    """A subset simulation that records the seeds it flies (in this process: the fake limit
    state's executor makes the call stay here) and returns an estimate per seed."""
    def fake(limit_state, samples_per_level, seed, **kwargs):
        flown.append(seed)
        return {"p": 1e-4 * (1 + seed), "cov": 0.2, "ci": [0.0, 1.0], "ci_lognormal": [0, 1],
                "levels": 4, "runs": 4 * samples_per_level, "seed": seed}
    return fake


def test_resume_keeps_the_finished_repetitions_and_flies_only_the_rest(monkeypatch, tmp_path,
                                                                        capsys):
    """Issue 33: mc rare takes --resume. A folder with a result is refused without it, and a
    folder of another plan is refused naming the field."""
    from windshear.analyses import rare_events

    flown = []
    monkeypatch.setattr(rare_events, "subset_simulation", _fake_subset(flown))
    monkeypatch.setattr(rare_events, "CrashLimitState", lambda *a, noise_sample=0, **k: type(
        "G", (), {"runs": 0, "counts": {}, "executor": "here", "noise_sample": noise_sample})())
    def command(per_level="200"):
        return ["mc", "rare", "examples/paper.toml", "--strategy", "dive", "--hc", "40",
                "--samples-per-level", per_level, "--out", str(tmp_path), "--json"]

    assert main([*command(), "--repeat", "2"]) == 0
    first = json.loads(capsys.readouterr().out)
    assert flown == [0, 1]
    assert main([*command(), "--repeat", "3"]) == 2
    assert "already holds an mc rare result" in capsys.readouterr().err
    assert main([*command("300"), "--repeat", "3", "--resume"]) == 2
    err = capsys.readouterr().err
    assert "different plan" in err and "samples_per_level: saved 200, now 300" in err
    assert main([*command(), "--repeat", "3", "--resume"]) == 0
    captured = capsys.readouterr()
    resumed = json.loads(captured.out)
    assert flown == [0, 1, 2], "the kept repetitions are not flown again"
    assert "2 kept in" in captured.err and "1 repetition(s) to fly" in captured.err
    assert resumed["repetitions"][:2] == first["repetitions"]
    assert [r["seed"] for r in resumed["repetitions"]] == [0, 1, 2]
    assert resumed["runs"] == 3 * 800
    assert main(["mc", "rare", "examples/paper.toml", "--strategy", "dive", "--resume"]) == 2
    assert "--resume needs --out" in capsys.readouterr().err


def test_runs_without_an_outcome_make_the_estimate_unusable_under_the_reports_rule():
    from windshear.analyses.rare_events import unusable_because
    from windshear.guidance.outcome import without_outcome

    columns = {"status": np.array(["ok", "nan", "no_trim", "ok"], dtype=object)}
    assert without_outcome(columns).tolist() == [False, True, True, False]
    clean = {"seed": 3, "p": 1e-3, "cov": 0.3, "n_failed": 0, "n_no_trim": 0}
    assert unusable_because([clean], []) == []
    # an untrimmable start is an encounter no approach flies into: counted, not a defect
    assert unusable_because([{**clean, "n_no_trim": 2}], []) == []
    problems = unusable_because([clean, {**clean, "n_failed": 2}], [])
    assert len(problems) == 1 and "seed 3 met 2 runs whose numerics failed" in problems[0]


def _rounded_linear(z):
    """A linear limit state on a 0.1 grid: P(g <= 0) = P(N(0, 1) > 3.45), with ties that let a
    level's chains all sit in the failure region (issue 33's OpenTURNS variance failure)."""
    z = np.asarray(z)
    return np.round(3.5 - (z[:, 1] + z[:, 2]) / np.sqrt(2), 1)


def test_a_last_level_that_fails_in_every_sample_is_an_estimate_not_a_failure():
    estimates = [subset_simulation(_rounded_linear, 200, seed=seed) for seed in range(60)]
    degenerate = [e for e in estimates if e["degenerate_last_level"]]
    assert degenerate, "no seed reached the case OpenTURNS refuses"
    for estimate in degenerate:
        assert estimate["thresholds"][-1] == 0.0 and 0 < estimate["p"] < 1e-2
        assert math.isfinite(estimate["cov"]) and estimate["cov"] > 0
    p = np.array([e["p"] for e in estimates])
    half = stats.t.ppf(0.975, len(p) - 1) * p.std(ddof=1) / np.sqrt(len(p))
    assert abs(p.mean() - stats.norm.sf(3.45)) < half  # the estimator stays unbiased


def test_another_openturns_failure_is_raised_as_before():
    from windshear.analyses.rare_events import last_level_all_failures

    class Algorithm:
        def getProbabilityEstimatePerStep(self):
            return [0.1, 0.01]

        def getCoefficientOfVariationPerStep(self):
            return [0.0, 0.3]

        def getThresholdPerStep(self):
            return [1.0, 0.0]

    with pytest.raises(TypeError, match="something else"):
        last_level_all_failures(Algorithm(), TypeError("something else"))
    with pytest.raises(TypeError, match="variance"):  # the last level was no certain failure
        last_level_all_failures(Algorithm(), TypeError("The variance estimate must be >= 0"))


def test_the_limit_state_keeps_the_likeliest_loss_it_met():
    config = config_from_dict({})
    g = CrashLimitState(config, "dive", 40.0, False, threads=1, backend="vm")
    assert g.likeliest_loss() is None
    z = np.random.default_rng(11).standard_normal((8, 10))
    z[:5, :2] = np.array([[3.0, 3.0], [3.5, 3.0], [3.0, 4.0], [4.0, 4.0], [2.5, 3.5]])
    values = g(z)
    losses = np.flatnonzero(values <= 0.0)
    assert losses.size, "strong microbursts should lose some aircraft"
    nearest = losses[np.argmin(np.linalg.norm(z[losses], axis=1))]
    found = g.likeliest_loss()
    assert found["z"] == list(z[nearest]) and found["distance"] == pytest.approx(
        np.linalg.norm(z[nearest]))
    assert list(found["microburst"].values()) == list(g.samples(z[nearest:nearest + 1])[0]
                                                      ["microburst"])
    farther = losses[np.argmax(np.linalg.norm(z[losses], axis=1))]
    assert farther != nearest  # a later batch's loss farther out does not replace it
    assert g(z[farther:farther + 1])[0] <= 0.0
    assert g.likeliest_loss()["z"] == list(z[nearest])
