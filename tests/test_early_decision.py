"""windshear.analyses.early_decision: the recording, the last change, the rules and the tally."""

import json
from pathlib import Path

import casadi as ca
import numpy as np
import pytest

from windshear.analyses.early_decision import (
    DEFAULT_RULES,
    Rule,
    case_tally,
    last_change,
    merge_tallies,
    period_trajectories,
    rule_mask,
)
from windshear.analyses.validation_tables import early_decision_table
from windshear.guidance.closed_loop import PARAMETER_LAYOUT
from windshear.guidance.compiled_run import compiled_loop, period_unless_decided
from windshear.guidance.settings import GuidanceSettings
from windshear.symbolic.airframe import load_airframe
from windshear.symbolic.microburst_models import MicroburstModel

DATA = Path(__file__).parent.parent / "docs" / "data" / "early_decision"
START = 180.0


@pytest.fixture(scope="module")
def layout():
    return compiled_loop(load_airframe(), GuidanceSettings())[0].layout


def _climb_out(layout, periods=6, runs=1):
    """States of runs that escape at period 1 and climb at 5 m/s from 170 m, level, at 75 m/s,
    far beyond a microburst at x_c = -1500 m (x from 5 km on)."""
    states = np.zeros((periods + 1, layout.size, runs))
    aircraft = layout.slices["aircraft"]
    for m in range(periods + 1):
        x = np.zeros(13)
        x[0], x[7] = 75.0, np.arcsin(5.0 / 75.0)  # u, theta: climb rate u sin(theta) = 5 m/s
        x[9], x[11] = 5000.0 + 75.0 * m, 170.0 + 5.0 * m
        states[m, aircraft, :] = x[:, None]
        states[m, layout.slices["escaped"], :] = 1.0 if m >= 1 else 0.0
        states[m, layout.slices["h_min_m"], :] = 170.0
    return states


def _microbursts(runs=1):
    return np.tile(np.array([[2.0], [2.0], [2000.0], [-1500.0], [0.0]]), (1, runs))


def _parameters(runs=1):
    p = np.zeros((PARAMETER_LAYOUT.size, runs))
    p[PARAMETER_LAYOUT.slices["microburst"], :] = _microbursts(runs)
    return p


def test_last_change_is_the_period_after_which_no_summary_block_moves(layout):
    states = _climb_out(layout, runs=3)
    states[4:, layout.slices["v_min_m_s"], 1] = 60.0     # v_min falls at period 4
    states[2:, layout.slices["crashed"], 2] = 1.0        # crash at period 2
    assert last_change(layout, states).tolist() == [0, 4, 2]


def test_a_rule_holds_only_escaped_above_the_start_height_and_climbing(layout):
    states = _climb_out(layout)
    holds = rule_mask(layout, states, _microbursts(), Rule("r"), START, MicroburstModel())
    # 170, 175, 180 (not above), 185, ...: escaped from period 1
    assert holds[:, 0].tolist() == [False, False, False, True, True, True, True]
    states[:, layout.slices["aircraft"].start + 7, :] *= -1.0  # descending at the same heights
    assert not rule_mask(layout, states, _microbursts(), Rule("r"), START,
                         MicroburstModel()).any()


def test_the_wind_condition_uses_the_model_wind_at_the_aircraft(layout):
    states = _climb_out(layout)
    strong = _microbursts()
    strong[3] = 6000.0  # the aircraft now flies toward the core, in the ring's headwind
    near = rule_mask(layout, states, strong, Rule("w", wind_limit_m_s=1.0), START,
                     MicroburstModel())
    far = rule_mask(layout, states, _microbursts(), Rule("w", wind_limit_m_s=1.0), START,
                    MicroburstModel())
    assert not near.any() and far[3:, 0].all()
    assert not rule_mask(layout, states, strong, Rule("c", past_centre=True), START,
                         MicroburstModel()).any()


def test_a_run_frozen_before_a_later_crash_is_counted_as_changing_its_outcome(layout):
    states = _climb_out(layout, runs=2)
    states[5:, layout.slices["crashed"], 1] = 1.0  # run 1 crashes after the rule held (3)
    tally = case_tally(layout, states, _parameters(2), [Rule("r")], START, MicroburstModel())["r"]
    assert tally["escapes"] == 2 and tally["decided_early"] == 2
    assert tally["frozen_too_early"] == 1 and tally["outcome_changed"] == 1
    assert tally["changed_blocks"]["crashed"] == 1 and tally["changed_blocks"]["h_min_m"] == 0
    assert tally["periods_saved"] == 2 * (6 - 3)
    merged = merge_tallies([{"r": tally}, {"r": tally}])["r"]
    assert merged["frozen_too_early"] == 2 and merged["periods_after_alarm"] == 2 * 11
    assert merged["saved_fraction_after_alarm"] == pytest.approx(12 / 22)


@pytest.mark.slow
def test_the_recording_is_the_summary_run_and_a_wrong_one_is_refused(load_example):
    from windshear.montecarlo.chunks import process_runner
    from windshear.study.config import load_config
    from windshear.study.sampling import draw_sample

    config = load_config(Path(__file__).parent.parent / "examples" / "paper.toml")
    runner, _ = process_runner(config.airframe, config.settings, "vm", 1)
    loop, step, _ = compiled_loop(config.airframe, config.settings)
    sample = draw_sample(config, 0)
    z0, noise, p, _ = runner.case_inputs(config.cases()[0][0], float("nan"), True, [sample],
                                         runner.prepare([sample]))
    states = period_trajectories(runner, period_unless_decided(loop, step), (z0, noise, p))
    assert states.shape == (config.settings.noise_samples + 1, loop.layout.size, 1)
    z, w, q = (ca.MX.sym(name, n) for name, n in
               (("z", loop.layout.size), ("w", noise.shape[0]), ("p", PARAMETER_LAYOUT.size)))
    frozen = ca.Function("frozen", [z, w, q], [z])
    with pytest.raises(RuntimeError, match="differs from the summary run"):
        period_trajectories(runner, frozen, (z0, noise, p))


def test_the_validation_table_is_the_stored_study(load_example):
    results = [json.loads(path.read_text()) for path in sorted(DATA.glob("*.json"))]
    assert len({r["seed"] for r in results}) >= 2
    table = early_decision_table(
        sorted(results, key=lambda r: r["seed"]))
    assert table in (Path(__file__).parent.parent / "docs" / "validation.md").read_text()


@pytest.mark.slow
def test_the_example_runs_and_writes_a_record_per_seed(tmp_path, load_example, capsys):
    result = load_example("early_decision_study").main(
        ["--out", str(tmp_path), "--samples", "1", "--seed", "3", "--threads", "1",
         "--backend", "vm"])
    (record,) = result["results"]
    stored = json.loads((tmp_path / "early_decision_seed3.json").read_text())
    assert stored["seed"] == 3 and stored["samples"] == 1 and "configuration_sha256" in stored
    assert set(stored["rules"]) == {rule.name for rule in DEFAULT_RULES}
    for row in stored["rules"].values():
        assert 0 <= row["frozen_too_early"] <= row["decided_early"] <= row["escapes"] <= 42
    assert "| above the start height, climbing |" in capsys.readouterr().out
