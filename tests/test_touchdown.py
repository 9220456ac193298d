"""A crash is never a landing: reaching the ground is a landing only on the runway, upright, at a
stabilised descent rate, and only before the alarm (windshear.guidance.touchdown)."""

import math

import casadi as ca
import numpy as np
import pytest
from hypothesis import assume, example, given, settings
from hypothesis import strategies as st

from windshear.base.units import STANDARD_GRAVITY_M_S2
from windshear.guidance.outcome import climb_rate_m_s, lost_without_alarm
from windshear.guidance.settings import GuidanceSettings
from windshear.guidance.simulate import simulate
from windshear.guidance.touchdown import ground_contact, hard_landing_mask, touchdown_checks
from windshear.montecarlo.report import case_summaries
from windshear.symbolic.microburst import ring_outflow_m_s
from windshear.symbolic.trim import TrimError

STRONGEST = (10.0, 10.0, 2000.0, -1500.0, 0.0)


def test_the_strongest_allowed_burst_without_alarm_is_a_crash_short_of_the_runway():
    summary = simulate("pitch", microburst=STRONGEST).summary
    assert not summary["escaped"] and summary["crashed"] and not summary["landed"]
    assert summary["outcome"] == "crashed_without_alarm"
    contact = summary["ground_contact"]
    assert contact["x_m"] < -2000.0 and "past the threshold" in contact["limits_broken"]


def test_a_weak_burst_lands_and_the_runways_width_counts_only_with_the_localizer_loop():
    summary = simulate("pitch", microburst=(0.5, 0.5, 2000.0, -1500.0, 0.0)).summary
    assert summary["outcome"] == "no_alarm" and summary["landed"] and not summary["crashed"]
    assert summary["ground_contact"]["limits_broken"] == []
    # wings level on the approach (the default): the outflow's cross component blows it 30 m
    # sideways, which nothing in the model corrects: not a crash, but not a landing either
    crosswind = (0.3, 1.5, 3000.0, -2500.0, 500.0)
    drift = simulate("pitch", microburst=crosswind).summary
    assert abs(drift["ground_contact"]["y_m"]) > 22.5 and drift["ground_contact"]["limits_broken"] == []
    assert drift["outcome"] == "off_runway" and not drift["landed"] and not drift["crashed"]
    held = simulate("pitch", microburst=crosswind,
                    settings=GuidanceSettings(localizer_frequency_rad_s=0.15)).summary
    assert held["landed"] and abs(held["ground_contact"]["y_m"]) < 2.0
    # with the loop on, a landing off the runway's width is a crash
    wide = GuidanceSettings(localizer_frequency_rad_s=0.15, runway_half_width_m=0.2)
    off = simulate("pitch", microburst=crosswind, settings=wide).summary
    assert off["outcome"] == "crashed_without_alarm"
    assert off["ground_contact"]["limits_broken"] == ["within the runway's width"]


def test_why_the_alarm_is_silent_at_the_strongest_bursts():
    """From f_r of about 8.25 (D = 2 km) the ring's outflow exceeds the approach airspeed: the
    ground speed falls to zero before the core, the aircraft is blown back, and along the reversed
    ground track the airspeed-losing shear reads as a falling tailwind (F < 0.1). Along the air's
    direction (the heading) the same shear gives F > 0.1."""
    assert ring_outflow_m_s(8.25, 2000.0) == pytest.approx(75.0, abs=0.1)
    from scipy import stats

    # docs/model.md: f_r of 8.25 or more has probability 1.6e-6 under the paper's Rayleigh
    assert stats.rayleigh(scale=2.0 / math.sqrt(math.pi / 2.0)).sf(8.25) == pytest.approx(
        1.6e-6, rel=0.05)
    run = simulate("pitch", microburst=STRONGEST, history=True)
    h = run.history
    contact = np.flatnonzero(np.asarray(h["h_m"]) <= 0.0)[0]
    t, x = np.asarray(h["time_s"])[:contact], np.asarray(h["x_m"])[:contact]
    assert np.max(h["f_factor"][:contact]) < run.settings.f_factor_threshold
    assert round(float(np.max(h["f_factor"][:contact])), 3) == 0.074  # docs/model.md
    turn = int(np.argmax(x))
    assert 0 < turn < contact - 100 and x[turn] < STRONGEST[3] - STRONGEST[2] / 2  # never in the core
    wind_x = np.asarray(h["wind_north_m_s"])[:contact]
    along_heading = (np.gradient(wind_x, t) / STANDARD_GRAVITY_M_S2
                     - np.asarray(h["wind_up_m_s"])[:contact] / np.asarray(h["airspeed_m_s"])[:contact])
    assert np.max(along_heading[turn:]) > run.settings.f_factor_threshold
    assert round(float(np.nanmax(along_heading[turn:])), 2) == 0.21  # docs/model.md


def test_touchdown_checks_on_hand_made_states():
    s = GuidanceSettings(localizer_frequency_rad_s=0.15)
    x = ca.SX.sym("x", 13)
    checks = ca.Function("checks", [x], [ca.vertcat(*touchdown_checks(x, s).values())])

    def state(x_m=300.0, y_m=0.0, sink=3.0, phi_deg=0.0, u=70.0):
        values = np.zeros(13)
        values[0], values[9], values[10], values[6] = u, x_m, y_m, math.radians(phi_deg)
        values[7] = -math.asin(sink / u)  # nose down by the descent angle, w = 0
        return values

    assert np.all(np.asarray(checks(state())).ravel() == 1)
    broken = {"short": (state(x_m=-1.0), "past the threshold"),
              "long": (state(x_m=3001.0), "before the runway's end"),
              "wide": (state(y_m=23.0), "within the runway's width"),
              "backward": (state(u=-5.0, sink=0.0), "moving forward"),
              "banked": (state(phi_deg=11.0), "upright")}
    for label, (values, name) in broken.items():
        assert ground_contact(values, s)["limits_broken"] == [name], label
    # faster than 1000 ft/min on the runway: a hard landing, not a crash
    hard = ground_contact(state(sink=5.2), s)
    assert hard["limits_broken"] == [] and hard["hard"]
    assert not ground_contact(state(sink=5.0), s)["hard"]
    landed, states = np.array([True, True, False]), np.column_stack(
        [state(sink=5.2), state(sink=5.0), state(sink=9.0)])
    sink = -climb_rate_m_s(states)
    assert np.allclose(sink, [5.2, 5.0, 9.0])
    assert list(hard_landing_mask(landed, sink, s.touchdown_sink_rate_max_m_s)) == [
        True, False, False]


ENCOUNTERS = st.tuples(st.floats(0.0, 10.0), st.floats(0.0, 10.0), st.floats(1000.0, 3000.0),
                       st.floats(-2500.0, -500.0), st.floats(-500.0, 500.0))


@pytest.mark.slow
@settings(max_examples=25, deadline=None, derandomize=True)
@given(ENCOUNTERS)
@example(STRONGEST)
@example((9.0, 1.0, 3000.0, -2500.0, -500.0))
@example((0.3, 0.3, 1000.0, -500.0, 500.0))
def test_every_run_reaching_the_ground_off_the_runway_is_a_crash(microburst):
    try:
        summary = simulate("pitch", microburst=microburst).summary
    except TrimError:
        assume(False)  # the start cannot be trimmed: a "no_trim" sample, never flown
    end = summary["end_state"]
    if end["h_m"] > 0.0 and not summary["loss_of_control"]:
        assert not summary["crashed"] and not summary["landed"]
        return
    if summary["loss_of_control"]:
        return  # lost: counted as such (tests/test_outcome.py)
    s = GuidanceSettings()
    on_runway = 0.0 <= end["x_m"] <= s.runway_length_m  # the width counts with the localizer
    hard = summary["outcome"] == "hard_landing"
    beside = summary["outcome"] == "off_runway"
    assert summary["crashed"] != (summary["landed"] or hard or beside)
    if not on_runway or summary["escaped"]:
        assert summary["crashed"]
    if summary["landed"] or hard or beside:
        contact = summary["ground_contact"]
        assert not summary["escaped"] and contact["limits_broken"] == [] and contact["hard"] == hard
        assert beside == (abs(end["y_m"]) > s.runway_half_width_m)


def test_the_report_counts_aircraft_lost_without_alarm_over_every_flown_run():
    n = 10
    table = {"strategy": np.array(["pitch"] * n), "h_c_m": np.full(n, np.nan),
             "pilot": np.zeros(n, bool), "sample": np.arange(n),
             "status": np.array(["ok"] * 9 + ["nan"], dtype=object),
             "escaped": np.array([1, 1, 1, 1, 1, 1, 0, 0, 0, 0], bool),
             "crashed": np.array([1, 0, 0, 0, 0, 0, 1, 1, 0, 0], bool),
             "loss_of_control": np.zeros(n, bool), "stall_triggered": np.zeros(n, bool),
             "h_min_m": np.array([-1, 50, 60, 70, 80, 90] + [np.nan] * 4, float),
             "outcome": np.array(["crashed"] + ["survived"] * 5 + ["crashed_without_alarm"] * 2
                                 + ["no_alarm", ""], dtype=object),
             "extensions": np.zeros(n, int), "alpha_max_deg": np.full(n, 10.0),
             "delay_clipped": np.zeros(n, bool)}
    assert list(lost_without_alarm(table)) == [False] * 6 + [True, True, False, False]
    case = case_summaries(table)[0]
    assert (case["n"], case["crashes"], case["p_crash"]) == (6, 1, pytest.approx(1 / 6))
    assert (case["n_flown"], case["crashes_without_alarm"]) == (9, 2)
    assert case["p_crash_without_alarm"] == pytest.approx(2 / 9)
    assert case["p_lost_per_encounter"] == pytest.approx(3 / 9)
    from scipy import stats
    low, high = case["p_crash_without_alarm_ci"]
    assert low == pytest.approx(stats.beta.ppf(0.025, 2, 8)) and high == pytest.approx(
        stats.beta.ppf(0.975, 3, 7))


def test_a_pilot_who_reaches_the_runway_too_fast_lands_hard_and_is_counted(tmp_path):
    """Sample 488 of the paper study on seed 12345: the pilot's noise brings the unflared approach
    onto the runway at 5.3 m/s, above 1000 ft/min: a hard landing, not a crash, not landed."""
    from windshear.guidance.compiled_run import compiled_loop
    from windshear.guidance.strategies import PITCH
    from windshear.montecarlo.batch import BatchRunner
    from windshear.study.config import load_config
    from windshear.study.sampling import draw_sample

    config = load_config("examples/paper.toml").replace(seed=12345)
    loop, _, run = compiled_loop(config.airframe, config.settings)
    runner = BatchRunner(loop, run, threads=1)
    samples = [draw_sample(config, 488)]
    columns = runner.evaluate(PITCH, math.nan, True, samples, runner.prepare(samples))
    assert columns["outcome"][0] == "hard_landing"
    assert not columns["landed"][0] and not columns["crashed"][0] and not columns["escaped"][0]
    table = {**columns, "strategy": np.array(["pitch"]), "h_c_m": np.array([np.nan]),
             "pilot": np.array([True]), "sample": np.array([488])}
    case = case_summaries(table)[0]
    assert case["hard_landings"] == 1 and case["crashes_without_alarm"] == 0


def test_the_paper_studys_wings_level_approaches_that_drift_off_the_runways_width():
    """docs/model.md: on seed 987654 two samples' approaches with the pilot touch down 24 and 35 m
    off the centreline (the runway is 45 m wide); without the localizer loop no touchdown limit
    is broken, and the one 35 m off is a touchdown off the runway, its own outcome."""
    from windshear.guidance.compiled_run import compiled_loop
    from windshear.guidance.run_setup import initial_conditions, run_parameters
    from windshear.guidance.strategies import PITCH
    from windshear.study.config import load_config
    from windshear.study.sampling import draw_sample

    config = load_config("examples/paper.toml").replace(seed=987654)
    loop, _, run = compiled_loop(config.airframe, config.settings)
    offsets = []
    for index in (74, 467):
        sample = draw_sample(config, index)
        z0, trim = initial_conditions(loop, sample["microburst"], sample["pilot"])
        p, _ = run_parameters(PITCH, 1.0, sample["microburst"], sample["pilot"],
                              config.settings, trim.throttle)
        z = loop.layout.split(np.array(run(z0, sample["noise"], p)).ravel())
        contact = ground_contact(z["aircraft"], config.settings)
        assert z["landed"] == 1.0 and z["escaped"] == 0.0 and contact["limits_broken"] == []
        offsets.append(abs(contact["y_m"]))
    assert [round(y) for y in offsets] == [24, 35], offsets


def test_a_touchdown_beside_the_runway_is_its_own_outcome_counted_by_the_report():
    """Sample 467 of the paper study on seed 987654 comes down 35 m off the centreline: its own
    outcome, neither landed nor lost, counted per case; with a wider runway it lands."""
    from windshear.guidance.compiled_run import compiled_loop
    from windshear.guidance.strategies import PITCH
    from windshear.montecarlo.batch import BatchRunner
    from windshear.study.config import load_config
    from windshear.study.sampling import draw_sample

    config = load_config("examples/paper.toml").replace(seed=987654)
    loop, _, run = compiled_loop(config.airframe, config.settings)
    runner = BatchRunner(loop, run, threads=1)
    samples = [draw_sample(config, 74), draw_sample(config, 467)]
    columns = runner.evaluate(PITCH, math.nan, True, samples, runner.prepare(samples))
    assert list(columns["outcome"]) == ["off_runway", "off_runway"]
    assert not columns["landed"].any() and not columns["crashed"].any()
    table = {**columns, "strategy": np.array(["pitch"] * 2), "h_c_m": np.full(2, np.nan),
             "pilot": np.array([True, True]), "sample": np.array([74, 467])}
    case = case_summaries(table)[0]
    assert case["off_runway_touchdowns"] == 2 and case["crashes_without_alarm"] == 0
    assert case["n_no_alarm"] == 2
    from windshear.guidance.outcome import summaries_from_states
    from windshear.guidance.touchdown import off_runway_mask

    assert list(off_runway_mask([True, True, False], [24.0, -35.0, 40.0], 30.0)) == \
        [False, True, False]
    assert summaries_from_states.__defaults__[-1] == math.inf  # no width given: no such outcome
