"""Importance sampling at the design point (issue 36): analytic limit states whose small
probability is known exactly (1e-4 and 1e-6), the search's ranking, reproducibility, and
``mc rare --method design-point``."""

import math

import numpy as np
import pytest
from scipy import stats

pytest.importorskip("openturns")

from windshear.analyses.rare_design_point import (  # noqa: E402
    LossRecorder,
    attempt_seed,
    design_point_sampling,
)
from windshear.analyses.rare_events import frozen  # noqa: E402
from windshear.analyses.rare_importance import StalledError  # noqa: E402

DIRECTION = np.ones(10) / math.sqrt(10.0)


def _linear(p_true):
    beta = stats.norm.isf(p_true)

    def g(z):
        # g = beta - z . DIRECTION: P(g <= 0) = Phi(-beta) exactly, the design point beta DIRECTION
        return beta - np.asarray(z) @ DIRECTION
    return g


@pytest.mark.parametrize("p_true, seeds", [(1e-4, 20), (1e-6, 20)])
def test_the_interval_contains_a_known_small_probability_in_most_seeds(p_true, seeds):
    results = [design_point_sampling(_linear(p_true), 1000, seed=seed) for seed in range(seeds)]
    values = np.array([r["p"] for r in results])
    assert sum(r["ci"][0] <= p_true <= r["ci"][1] for r in results) >= 0.75 * seeds
    assert abs(values.mean() - p_true) < 3 * values.std(ddof=1) / math.sqrt(seeds)
    # the weighted sample's CoV says how far the estimates spread
    spread = values.std(ddof=1) / p_true
    assert 0.5 < np.mean([r["cov"] for r in results]) / spread < 2.0
    assert all(r["runs"] == r["search_runs"] + 1000 for r in results)
    assert all(r["design_point_distance"] >= stats.norm.isf(p_true) for r in results)
    # a CoV under 0.2 in a few thousand runs where plain Monte Carlo needs (1 - p) / (p CoV^2),
    # 2.5e5 at 1e-4 and 2.5e7 at 1e-6
    assert max(r["runs"] for r in results) <= 5000
    assert np.mean([r["cov"] for r in results]) < 0.2


def test_the_design_point_is_a_loss_near_the_likeliest_one():
    beta = stats.norm.isf(1e-4)
    estimate = design_point_sampling(_linear(1e-4), 1000, seed=3)
    point = np.array(estimate["design_point"])
    # a lost point: at least beta from the origin, and along the likeliest loss's direction
    assert estimate["design_point_distance"] >= beta
    assert estimate["design_point_distance"] < beta + 0.25  # on the boundary, near the axis
    assert point @ DIRECTION / np.linalg.norm(point) > 0.95
    assert 0.2 < estimate["lost_share"] < 0.8  # centred on the boundary, about half are lost
    assert estimate["method"] == "importance sampling at the design point"


def test_same_seed_same_estimate():
    a, b = (design_point_sampling(_linear(1e-4), 300, seed=7) for _ in range(2))
    assert a["p"] == b["p"] and a["design_point"] == b["design_point"]
    assert design_point_sampling(_linear(1e-4), 300, seed=8)["p"] != a["p"]


class _WithInertCoordinates:
    """A limit state whose last five coordinates change nothing, as the pilot's without him."""

    inert_coordinates = tuple(range(5, 10))

    def __call__(self, z):
        return stats.norm.isf(1e-4) - np.asarray(z)[:, :5].sum(axis=1) / math.sqrt(5.0)


def test_the_recorder_keeps_the_search_losses_and_counts_the_sampled_ones():
    values = np.array([30.0, -1.0, -3.0, 180.0])
    points = np.diag([1.0, 3.0, 2.0, 0.5]) @ np.ones((4, 10))
    recorder = LossRecorder(lambda z: values)
    assert recorder.nearest_loss() is None
    assert np.array_equal(recorder(points), values)
    assert len(recorder.search_losses) == 2 and np.array_equal(recorder.nearest_loss(), points[2])
    recorder.searching = False  # importance sampling: counted, not recorded
    recorder(points)
    assert len(recorder.search_losses) == 2 and recorder.sampled_losses == 2


def test_the_inert_coordinates_of_the_design_point_are_put_on_their_origin():
    estimate = design_point_sampling(_WithInertCoordinates(), 1000, seed=1)
    assert estimate["design_point"][5:] == [0.0] * 5
    assert estimate["ci"][0] <= 1e-4 <= estimate["ci"][1]


def test_a_search_that_cannot_reach_the_loss_region_stops_and_says_so():
    def floor(z):
        return 19.0 + 1e-3 * (np.asarray(z) ** 2).sum(axis=1)

    with pytest.raises(StalledError, match="the search for the design point flew 1000 runs"):
        design_point_sampling(floor, 500, search_per_level=200, max_search_levels=5)


class _LinearCase:
    """A stand-in for CrashLimitState: the linear limit state at 1e-4, flown in this process."""

    def __init__(self, *args, noise_sample=0, **kwargs):
        self.noise_sample, self.runs, self.counts, self.executor = noise_sample, 0, {}, "here"

    def __call__(self, z):
        self.runs += len(z)
        return _linear(1e-4)(z)


def test_rare_crash_probability_takes_the_method(monkeypatch):
    from windshear.analyses import rare_events
    from windshear.study.config import config_from_dict

    monkeypatch.setattr(rare_events, "CrashLimitState", _LinearCase)
    result = rare_events.rare_crash_probability(config_from_dict({}), "dive", 40.0, False, 1000,
                                                repeat=4, method="design-point")
    assert result["method"] == "design-point" and "design point" in result["estimator"]
    assert result["usable"] and len(result["repetitions"]) == 4
    low, high = result["mean"]["ci"]
    assert low < 1e-4 < high and result["runs"] == sum(r["runs"] for r in result["repetitions"])


def test_the_command_takes_the_method_and_says_what_it_did(monkeypatch, tmp_path, capsys):
    import json

    from windshear.analyses import rare_events
    from windshear.cli.main import main

    monkeypatch.setattr(rare_events, "CrashLimitState", _LinearCase)
    command = ["mc", "rare", "examples/paper.toml", "--strategy", "dive", "--repeat", "2",
               "--samples-per-level", "1000", "--method", "design-point"]
    assert main([*command, "--out", str(tmp_path / "a")]) == 0
    captured = capsys.readouterr()
    assert "runs to find the design point at distance" in captured.out
    assert "runs per level (design-point): 3,009 to 22,009 runs in all" in captured.err
    assert "seed 1: " in captured.out and "the design point of seed 0 at distance" in captured.out
    assert main([*command, "--json", "--quiet"]) == 0
    payload = json.loads(capsys.readouterr().out)
    assert payload["method"] == "design-point" and payload["usable"]
    assert all("design_point" in r for r in payload["repetitions"])
    first, second = payload["repetitions"]
    assert second["design_point"] == first["design_point"] and second["search_runs"] == 0
    assert second["runs"] == 1000 and second["design_point_from_seed"] == 0


def test_chains_are_frozen_when_a_level_repeats_its_threshold_above_the_boundary():
    assert frozen([180.0, 22.43, 22.43]) and not frozen([180.0, 22.43, 22.4])
    assert not frozen([22.43]) and not frozen([5.0, 0.0, 0.0])


def test_a_restart_has_its_own_seed_and_the_first_attempt_the_repetitions():
    assert attempt_seed(3, 0) == 3 and attempt_seed(3, 1) == attempt_seed(3, 1)
    seeds = {attempt_seed(seed, attempt) for seed in range(4) for attempt in range(3)}
    assert len(seeds) == 12


class _TrapThenLinear:
    """A plateau that freezes every chain for the first 1,000 runs, then the linear limit state
    at 1e-4: the first attempt freezes, the restart finds the design point."""

    def __init__(self):
        self.runs = 0

    def __call__(self, z):
        self.runs += len(z)
        return np.full(len(z), 5.0) if self.runs <= 1000 else _linear(1e-4)(z)


def test_a_search_whose_chains_freeze_restarts_and_finds_the_design_point():
    estimate = design_point_sampling(_TrapThenLinear(), 1000, seed=2, search_per_level=200)
    assert estimate["search_restarts"] >= 1
    assert all(frozen(levels) for levels in estimate["search_abandoned_thresholds"])
    assert estimate["design_point_distance"] < stats.norm.isf(1e-4) + 0.25
    assert estimate["ci"][0] <= 1e-4 <= estimate["ci"][1]


def test_repetitions_around_one_design_point_have_an_honest_t_interval():
    # one search per study, then K independent samplings at its centre: their t interval must
    # cover the true p as often as it says, over searches of different seeds
    p_true, repeat, covered = 1e-4, 4, 0
    for search_seed in range(20):
        centre = design_point_sampling(_linear(p_true), 200, seed=100 + search_seed)["design_point"]
        values = [design_point_sampling(_linear(p_true), 500, seed=1000 * search_seed + k,
                                        centre=centre)["p"] for k in range(repeat)]
        half = stats.t.ppf(0.975, repeat - 1) * np.std(values, ddof=1) / math.sqrt(repeat)
        covered += abs(np.mean(values) - p_true) <= half
    assert covered >= 17  # 95 % expected; 17 of 20 or more in 98 % of such tests
