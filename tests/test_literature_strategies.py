"""The two escapes from the literature (windshear.guidance.literature_strategies): their laws
term by term, their angle-of-attack ceilings in closed loop, and the comparison example."""

import json
import math

import casadi as ca
import numpy as np
import pytest

from windshear.analyses.literature_tables import counterfactual_table, pairs_table
from windshear.guidance.escape_api import PilotView
from windshear.guidance.settings import GuidanceSettings
from windshear.guidance.strategies import parse_strategy

SETTINGS = GuidanceSettings()
FLIGHT_PATH = parse_strategy("flight-path")
TRAINING_AID = parse_strategy("training-aid")


def view(airspeed=75.0, alpha_deg=5.0, pitch_deg=5.0, gamma_deg=0.0, climb_rate=0.0, time=1.0):
    return PilotView(
        altitude_m=100.0, climb_rate_m_s=climb_rate, airspeed_m_s=airspeed,
        alpha_rad=math.radians(alpha_deg), pitch_rad=math.radians(pitch_deg),
        flight_path_rad=math.radians(gamma_deg), f_factor=0.2, time_since_alarm_s=time,
        commanded_altitude_m=40.0, stall_prevention_active=0, stall_prevention_released=0,
        climb_rate_pitch_rad=None, altitude_hold_pitch_rad=None, rate_to_h_c_pitch_rad=None,
        settings=SETTINGS)


def degrees(expression) -> float:
    return math.degrees(float(ca.evalf(ca.SX(expression))))


@pytest.mark.parametrize("airspeed, gamma_deg", [(75.0, 3.0), (80.0, 3.0), (70.0, 1.5),
                                                 (65.0, 0.0), (50.0, 0.0)])
def test_the_flight_path_schedule_falls_with_airspeed(airspeed, gamma_deg):
    assert degrees(FLIGHT_PATH.commanded_flight_path_rad(view(airspeed))) == pytest.approx(
        gamma_deg)


def test_the_flight_path_law_closes_the_error_under_its_alpha_ceiling():
    # at the approach airspeed, 2 deg below the 3 deg schedule: pitch up by the error (gain 1)
    assert degrees(FLIGHT_PATH.pitch_command_rad(1.0, view(gamma_deg=1.0))) == pytest.approx(7.0)
    # alpha already at 13 deg: the ceiling (14 deg) allows 1 deg more pitch, not 2
    capped = FLIGHT_PATH.pitch_command_rad(1.0, view(alpha_deg=13.0, gamma_deg=1.0))
    assert degrees(capped) == pytest.approx(6.0)


def test_the_training_aid_rotates_then_recovers_at_the_stall_warning():
    # 2 deg/s: 4 deg after 2 s of rotation, 15 deg target reached after 7.5 s
    assert degrees(TRAINING_AID.pitch_command_rad(1.0, view(time=2.0))) == pytest.approx(4.0)
    assert float(ca.evalf(ca.SX(TRAINING_AID.next_mode(1.0, view(time=7.4))))) == 1.0
    assert float(ca.evalf(ca.SX(TRAINING_AID.next_mode(1.0, view(time=7.6))))) == 2.0
    # climbing: the 15 deg target; descending: up to the stall warning (14 deg alpha)
    climbing = view(pitch_deg=15.0, alpha_deg=8.0, climb_rate=1.0)
    descending = view(pitch_deg=15.0, alpha_deg=8.0, climb_rate=-1.0)
    assert degrees(TRAINING_AID.pitch_command_rad(2.0, climbing)) == pytest.approx(15.0)
    assert degrees(TRAINING_AID.pitch_command_rad(2.0, descending)) == pytest.approx(21.0)
    # never past the warning, even below the target
    near_warning = view(pitch_deg=12.0, alpha_deg=13.0, climb_rate=1.0)
    assert degrees(TRAINING_AID.pitch_command_rad(2.0, near_warning)) == pytest.approx(13.0)


@pytest.mark.parametrize("name, limit_deg", [("flight-path", 14.0), ("training-aid", 14.0)])
def test_alpha_stays_near_its_ceiling_until_stall_prevention_takes_over(name, limit_deg):
    from windshear.guidance.simulate import simulate

    result = simulate(name, history=True)
    history = result.history
    escaped = np.asarray(history["escaped"]) > 0.5
    stall = np.cumsum(np.asarray(history["stall_active"]) > 0.5) > 0
    flown = escaped & ~stall
    assert flown.sum() > 500   # more than 5 s of the law itself
    # the NDI pitch loop follows the capped command with a small overshoot
    assert np.max(np.asarray(history["alpha_deg"])[flown]) < limit_deg + 1.5


def test_the_literature_escapes_are_named_with_their_sources():
    assert "Hinton" in FLIGHT_PATH.reference and "TP-2886" in FLIGHT_PATH.reference
    assert "Windshear Training Aid" in TRAINING_AID.reference
    assert FLIGHT_PATH.observes == TRAINING_AID.observes == "pitch"
    assert not FLIGHT_PATH.needs_commanded_altitude


def test_the_comparison_example_pairs_each_escape_with_the_papers_cases(tmp_path,
                                                                        load_example):
    example = load_example("literature_escapes")
    (result,) = example.main(["--out", str(tmp_path), "--samples", "2", "--seeds", "3",
                              "--threads", "1", "--backend", "vm", "--counterfactual"])
    pairs = result["pilot"]["with"]["pairs"]
    assert set(pairs) == {f"{a} - {b}" for a in ("flight-path", "training-aid")
                          for b in ("pitch", "dive 20 m", "dive 40 m", "altitude 20 m",
                                    "altitude 40 m")}
    assert all(p["n"] <= 2 for p in pairs.values())
    assert "flight-path - pitch" in pairs_table([result])
    assert (tmp_path / "literature_seed3.json").exists()
    effect = json.loads((tmp_path / "stall_prevention_seed3.json").read_text())
    assert "flight-path, with pilot" in effect["off_minus_on"]
    assert "flight-path, with pilot" in counterfactual_table([effect])


@pytest.mark.slow
def test_mc_design_chooses_a_literature_escapes_own_parameters(tmp_path, capsys):
    from windshear.cli.main import main

    config = tmp_path / "design.toml"
    config.write_text(
        '[study]\nsamples = 3\nseed = 3\nstrategies = ["pitch"]\npilot = [true]\n'
        '[design]\nstrategy = "flight-path"\nbudget = 4\nvalidation_seed = 5\n'
        'validation_samples = 3\n[design.parameters]\n'
        '"flight-path.flight_path_deg" = [0.0, 6.0]\n"flight-path.alpha_limit_deg" = [10.0, 16.0]\n')
    assert main(["mc", "design", str(config), "--out", str(tmp_path / "out"), "--backend", "vm",
                 "--quiet", "--json"]) == 0
    result = json.loads(capsys.readouterr().out)
    assert 0.0 <= result["design"]["flight-path.flight_path_deg"] <= 6.0
    assert 10.0 <= result["design"]["flight-path.alpha_limit_deg"] <= 16.0
    assert result["out_of_sample"]["seed"] == 5 and "pitch" in result["out_of_sample"]["vs"]
