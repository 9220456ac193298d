"""windshear.analyses.design and `mc design`: the optimiser's wiring on an objective with a known
optimum, the [design] table's checks, and an out-of-sample check that flies other encounters."""

import json
import math

import numpy as np
import pytest

from windshear.analyses.design import best, candidate_folder, optimise, run_design
from windshear.study.config import ConfigError, config_from_dict
from windshear.study.run_options import RunOptions

PARAMETERS = {"escape_pitch_deg": [10.0, 20.0], "stall_alpha_deg": [12.0, 16.0]}


def test_the_optimiser_finds_a_known_optimum_within_its_budget():
    bowl = {"a": (8.0, 22.0), "b": (10.0, 16.0)}
    evaluations = optimise(lambda v: {"values": v, "p": (v["a"] - 12.5) ** 2 + (v["b"] - 14.0) ** 2},
                           bowl, budget=80, seed=1)
    assert len(evaluations) <= 80
    chosen = best(evaluations)
    assert chosen["values"]["a"] == pytest.approx(12.5, abs=0.6)
    assert chosen["values"]["b"] == pytest.approx(14.0, abs=0.6)
    # seeded: the same candidates again
    again = optimise(lambda v: {"values": v, "p": (v["a"] - 12.5) ** 2 + (v["b"] - 14.0) ** 2},
                     bowl, budget=80, seed=1)
    assert [e["values"] for e in again] == [e["values"] for e in evaluations]


def test_a_nan_objective_is_never_chosen():
    evaluations = [{"values": {"a": 1}, "p": math.nan}, {"values": {"a": 2}, "p": 0.3}]
    assert best(evaluations)["values"] == {"a": 2}


@pytest.mark.parametrize("design, field", [
    ({"parameters": {"escape_pitch_deg": [10, 20]}}, "design.parameters"),
    ({"parameters": {**PARAMETERS, "wing_span": [1, 2]}}, "design.parameters.wing_span"),
    ({"parameters": {"escape_pitch_deg": [20, 10], "stall_alpha_deg": [12, 16]}},
     "design.parameters.escape_pitch_deg"),
    ({"parameters": {"escape_pitch_deg": [10, 95], "stall_alpha_deg": [12, 16]}},
     "design.parameters.escape_pitch_deg"),
    ({"parameters": PARAMETERS, "objective": "speed"}, "design.objective"),
    ({"parameters": PARAMETERS, "budget": 2}, "design.budget"),
    ({"parameters": PARAMETERS, "strategy": "loop"}, "design.strategy"),
])
def test_a_bad_design_table_names_its_field(design, field):
    with pytest.raises(ConfigError, match=field.replace(".", r"\.")):
        config_from_dict({"design": design})


def test_candidates_are_found_again_by_their_values(tmp_path):
    a = candidate_folder(tmp_path, {"x": 1.0, "y": 2.0})
    assert a == candidate_folder(tmp_path, {"y": 2.0, "x": 1.0})
    assert a != candidate_folder(tmp_path, {"x": 1.0, "y": 2.5})


@pytest.mark.slow
def test_a_design_is_checked_on_encounters_it_never_saw(tmp_path):
    config = config_from_dict({
        "study": {"samples": 4, "seed": 3, "strategies": ["pitch", "dive"],
                  "commanded_altitudes_m": [40], "pilot": [True]},
        "design": {"budget": 4, "validation_seed": 8, "validation_samples": 5,
                   "parameters": PARAMETERS}})
    result = run_design(config, tmp_path, options=RunOptions(backend="vm", progress=False))
    assert len(result["evaluations"]) <= 4 and set(result["design"]) == set(PARAMETERS)
    inside, outside = result["in_sample"], result["out_of_sample"]
    assert (inside["seed"], inside["samples"]) == (3, 4)
    assert (outside["seed"], outside["samples"]) == (8, 5)
    stored = json.loads((tmp_path / "out_of_sample" / "design" / "metadata.json").read_text())
    assert stored["seed"] == 8   # other encounters, pilots and noise, flown
    assert set(outside["vs"]) == {"pitch", "dive 40 m"}
    assert result["optimism"] == pytest.approx(inside["design"]["p"] - outside["design"]["p"])
    assert (tmp_path / "design.png").stat().st_size > 10_000
    assert set(outside["trade"]) == {"design", "pitch", "dive 40 m"}
    # a rerun without --resume is refused; with it every candidate is reused
    from windshear.study.plan import StudyFolderError

    with pytest.raises(StudyFolderError, match="add --resume"):
        run_design(config, tmp_path, options=RunOptions(backend="vm", progress=False))
    (tmp_path / "design.json").unlink()
    again = run_design(config, tmp_path, options=RunOptions(resume=True, backend="vm",
                                                              progress=False))
    assert again["design"] == result["design"] and again["evaluations"] == result["evaluations"]


def test_a_plugin_is_designed_by_its_own_parameters():
    from windshear.analyses.design import candidate_config

    ramp = "examples/strategies/pitch_ramp.py:PitchRamp"
    config = config_from_dict({"design": {
        "strategy": ramp, "parameters": {"pitch-ramp.target_pitch_deg": [8, 20],
                                         "pitch-ramp.ramp_rate_deg_s": [1, 6]}}})
    candidate = candidate_config(config, {"pitch-ramp.target_pitch_deg": 11.0,
                                          "pitch-ramp.ramp_rate_deg_s": 2.5})
    (strategy,) = candidate.strategies
    assert strategy.label == "pitch-ramp"
    assert strategy.values == {"target_pitch_deg": 11.0, "ramp_rate_deg_s": 2.5}
    assert candidate.settings == config.settings
    with pytest.raises(ConfigError, match=r"design.parameters.pitch-ramp.ramp_rate_deg_s = 0"):
        config_from_dict({"design": {"strategy": ramp, "parameters": {
            "pitch-ramp.target_pitch_deg": [8, 20], "pitch-ramp.ramp_rate_deg_s": [0, 6]}}})


def _rqmc_design(**design) -> dict:
    return {"study": {"samples": 16, "seed": 3, "strategies": ["pitch"], "pilot": [True],
                      "sampling": "rqmc", "scramblings": 8},
            "design": {"strategy": "pitch", "budget": 4, "validation_seed": 8,
                       "validation_samples": 16, **design,
                       "parameters": {"escape_pitch_deg": [8.0, 20.0],
                                      "stall_alpha_deg": [12.0, 17.0]}}}


def test_an_rqmc_design_whose_validation_does_not_split_into_scramblings_is_refused(tmp_path):
    config = config_from_dict(_rqmc_design(validation_samples=20))
    with pytest.raises(ConfigError, match="study.samples = 20 is not allowed with sampling"):
        run_design(config, tmp_path / "d", options=RunOptions(progress=False))
    assert not (tmp_path / "d").exists()


@pytest.mark.slow
def test_an_rqmc_design_has_intervals_over_its_scramblings(tmp_path):
    from windshear.analyses.design_pooling import pooled_design

    config = config_from_dict(_rqmc_design())
    result = run_design(config, tmp_path / "d", options=RunOptions(progress=False, backend="vm"))
    content = result.content if hasattr(result, "content") else result
    assert content["sampling"] == {"method": "rqmc", "scramblings": 8, "points_per_scrambling": 2}
    for block in ("in_sample", "out_of_sample"):
        assert content[block]["design"]["scramblings"] == 8
        (pair,) = content[block]["vs"].values()
        assert pair["mcnemar_p"] is None and pair["scramblings"] == 8
    assert all(e["scramblings"] == 8 for e in content["evaluations"])
    with pytest.raises(ValueError, match="are not pooled"):
        pooled_design([content])


def test_the_objective_under_rqmc_is_the_t_interval_over_scramblings():
    from windshear.analyses.design import risk
    from windshear.montecarlo.statistics import replicate_ratio_interval

    # 4 scramblings of 2 points; the crashes 1, 0, 1, 1 of 2, 2, 2, 2 escapes
    crashed = np.array([True, False, False, False, True, False, True, False])
    table = {"sample": np.arange(8), "escaped": np.ones(8, bool), "status": np.array(["ok"] * 8),
             "crashed": crashed, "loss_of_control": np.zeros(8, bool), "h_min_m": np.ones(8)}
    found = risk(table, "p_crash", points_per_scrambling=2)
    by_hand = replicate_ratio_interval(crashed.astype(float), np.ones(8, bool), np.arange(8) // 2)
    assert found["p"] == pytest.approx(3 / 8) and found["ci"] == pytest.approx(by_hand["ci"])
    assert found["scramblings"] == 4 and found["n"] == 8
    assert risk(table, "p_crash")["ci"] != found["ci"]  # plain Monte Carlo's Clopper-Pearson

