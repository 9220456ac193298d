"""Cross-entropy importance sampling (issue 36): analytic limit states whose small probability is
known exactly (1e-4 and 1e-6), its reproducibility, and ``mc rare --method importance``."""

import json
import math

import numpy as np
import pytest
from scipy import stats

pytest.importorskip("openturns")

from windshear.analyses.rare_importance import importance_sampling  # noqa: E402
from windshear.cli.main import main  # noqa: E402


def _linear(p_true):
    beta = stats.norm.isf(p_true)

    def g(z):
        # g = beta - sum(z) / sqrt(10): P(g <= 0) = Phi(-beta) exactly
        return beta - np.asarray(z).sum(axis=1) / math.sqrt(10.0)
    return g


def test_the_interval_contains_a_known_small_probability_in_most_seeds():
    results = [importance_sampling(_linear(1e-4), 1000, seed=seed) for seed in range(20)]
    assert sum(r["ci"][0] <= 1e-4 <= r["ci"][1] for r in results) >= 15
    values = np.array([r["p"] for r in results])
    assert abs(values.mean() - 1e-4) < 3 * values.std(ddof=1) / math.sqrt(len(values))
    # its CoV says how far the estimates spread (no chains whose correlation it leaves out)
    spread = values.std(ddof=1) / 1e-4
    assert 0.5 < np.mean([r["cov"] for r in results]) / spread < 2.0
    assert all(r["runs"] == 1000 * r["steps"] for r in results)
    # docs/precision.md: 3,000 runs per estimate, a CoV near 0.1, where subset simulation on
    # the same seeds takes more runs for a wider spread
    from windshear.analyses.rare_events import subset_simulation

    assert {r["runs"] for r in results} == {3000}
    assert 0.05 < np.mean([r["cov"] for r in results]) < 0.15
    subset = [subset_simulation(_linear(1e-4), 1000, seed=seed) for seed in range(20)]
    assert min(s["runs"] for s in subset) > 3000
    assert np.std([s["p"] for s in subset]) > 2 * np.std(values)


def test_one_in_a_million_in_a_few_thousand_runs():
    """Plain Monte Carlo needs (1 - p) / (p CoV^2) = 1e8 runs for a CoV of 0.1 at p = 1e-6."""
    results = [importance_sampling(_linear(1e-6), 1000, seed=seed) for seed in range(10)]
    values = np.array([r["p"] for r in results])
    assert all(r["runs"] == 4000 and r["cov"] < 0.2 for r in results)
    assert abs(values.mean() - 1e-6) < 3 * values.std(ddof=1) / math.sqrt(len(values))


def test_the_auxiliary_density_points_at_the_likeliest_loss():
    estimate = importance_sampling(_linear(1e-4), 1000, seed=3)
    direction = np.ones(10) / math.sqrt(10.0)  # the design point of the linear limit state
    mean = np.array(estimate["auxiliary_mean"])
    assert mean @ direction / np.linalg.norm(mean) > 0.95
    assert estimate["auxiliary_distance"] == pytest.approx(np.linalg.norm(mean))
    assert estimate["method"] == "cross-entropy importance sampling"


def test_same_seed_same_estimate():
    a, b = (importance_sampling(_linear(1e-4), 300, seed=7) for _ in range(2))
    assert a["p"] == b["p"] and a["auxiliary_mean"] == b["auxiliary_mean"]
    assert importance_sampling(_linear(1e-4), 300, seed=8)["p"] != a["p"]


class _AnalyticCase:
    """A stand-in for CrashLimitState: the linear limit state at 1e-4, flown in this process."""

    def __init__(self, *args, noise_sample=0, **kwargs):
        self.noise_sample, self.runs, self.counts, self.executor = noise_sample, 0, {}, "here"
        self.g = _linear(1e-4)

    def __call__(self, z):
        self.runs += len(z)
        return self.g(z)


def test_rare_crash_probability_estimates_with_either_method(monkeypatch):
    from windshear.analyses import rare_events
    from windshear.study.config import config_from_dict

    monkeypatch.setattr(rare_events, "CrashLimitState", _AnalyticCase)
    config = config_from_dict({})
    result = rare_events.rare_crash_probability(config, "dive", 40.0, False, 500, repeat=4,
                                                method="importance")
    assert result["method"] == "importance" and "cross-entropy" in result["estimator"]
    assert result["usable"] and len(result["repetitions"]) == 4
    low, high = result["mean"]["ci"]
    assert low < 1e-4 < high and result["runs"] == sum(r["runs"] for r in result["repetitions"])
    subset = rare_events.rare_crash_probability(config, "dive", 40.0, False, 500, repeat=2)
    assert subset["method"] == "subset" and "levels" in subset["repetitions"][0]
    with pytest.raises(ValueError, match="allowed: subset, importance"):
        rare_events.rare_crash_probability(config, "dive", 40.0, False, 500, method="form")


def test_the_command_takes_the_method_and_resumes_only_the_same_one(monkeypatch, tmp_path,
                                                                   capsys):
    from windshear.analyses import rare_events

    monkeypatch.setattr(rare_events, "CrashLimitState", _AnalyticCase)
    command = ["mc", "rare", "examples/paper.toml", "--strategy", "dive", "--repeat", "2",
               "--samples-per-level", "500", "--out", str(tmp_path)]
    assert main([*command, "--method", "importance", "--json", "--quiet"]) == 0
    payload = json.loads(capsys.readouterr().out)
    assert payload["method"] == "importance" and payload["plan"]["method"] == "importance"
    assert main([*command, "--method", "importance"]) == 2  # the folder holds a result
    capsys.readouterr()
    assert main([*command, "--resume", "--quiet"]) == 2  # another method, another plan
    assert "different plan" in capsys.readouterr().err
    assert main([*command, "--method", "importance", "--resume", "--quiet"]) == 0
    text = capsys.readouterr().out
    assert "steps, toward the loss at distance" in text and "P(aircraft lost)" in text


def _floor(z):
    """A limit state with a floor at 19 m and its losses beyond it, as dive guidance in weak
    microbursts has (docs/precision.md): g = 19 + |z|^2 / 1000 nearly everywhere."""
    z = np.asarray(z)
    return 19.0 + 1e-3 * (z**2).sum(axis=1)


def test_a_run_that_cannot_reach_the_loss_region_stops_and_says_so(monkeypatch):
    from windshear.analyses import rare_events
    from windshear.analyses.rare_importance import StalledError
    from windshear.study.config import config_from_dict

    with pytest.raises(StalledError, match="after 1000 runs the worst 10% of g still lies above"):
        importance_sampling(_floor, 200, max_steps=5)

    class Floor(_AnalyticCase):
        def __init__(self, *args, **kwargs):
            super().__init__(*args, **kwargs)
            self.g = _floor

    monkeypatch.setattr(rare_events, "CrashLimitState", Floor)
    result = rare_events.rare_crash_probability(config_from_dict({}), "dive", 40.0, False, 200,
                                                repeat=2, method="importance")
    assert not result["usable"] and len(result["failed_repetitions"]) == 2
    assert "stalled" in result["failed_repetitions"][0]["error"]


def test_the_command_draws_the_likeliest_loss_flown_again(monkeypatch, tmp_path, capsys):
    from pathlib import Path

    from windshear.analyses import rare_events

    stored = json.loads((Path(__file__).parent.parent / "docs" / "data" / "rare" /
                         "rare_dive.json").read_text())

    def estimated(*args, **kwargs):
        return {**stored, "failed_repetitions": []}

    monkeypatch.setattr(rare_events, "rare_crash_probability", estimated)
    figure = tmp_path / "loss.png"
    assert main(["mc", "rare", "examples/rare_microbursts.toml", "--strategy", "dive", "--hc",
                 "40", "--plot", str(figure), "--quiet"]) == 0
    captured = capsys.readouterr()
    assert figure.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert "the likeliest loss met, flown again: crashed" in captured.err
    # beside it the optimal escape of the same encounter, whose h_min the message gives
    assert "the optimal escape of the same encounter: h_min" in captured.err
    assert "likeliest loss met: f_r 1.17" in captured.out
    assert main(["mc", "rare", "examples/rare_microbursts.toml", "--strategy", "dive",
                 "--pilot", "sample", "--plot", str(figure)]) == 2
    assert "--plot replays the likeliest loss exactly only without" in capsys.readouterr().err
