"""The closed-loop simulator: modes, stall prevention, delays, noise and convergence."""

import math

import numpy as np
import pytest

from windshear.guidance.compiled_run import compiled_loop
from windshear.guidance.history import mode_sequence
from windshear.guidance.pilot import PilotParameters
from windshear.guidance.settings import GuidanceSettings
from windshear.guidance.simulate import simulate
from windshear.symbolic.airframe import load_airframe

ENCOUNTER = (2.0, 2.0, 2000.0, -1500.0, 0.0)


@pytest.fixture(scope="module")
def no_pilot_runs():
    return {s: simulate(s, h_c=40.0, microburst=ENCOUNTER, pilot=None, history=True)
            for s in ("pitch", "dive", "altitude")}


def test_no_pilot_escape_starts_near_10_s(no_pilot_runs):
    for result in no_pilot_runs.values():
        assert 8.0 < result.summary["t_escape_s"] < 13.0  # Fig. 4: about 10 s


def test_modes_in_documented_order(no_pilot_runs):
    assert mode_sequence(no_pilot_runs["dive"])[:3] == ["approach", "dive (0 deg)",
                                                         "climb (15 deg)"]
    assert mode_sequence(no_pilot_runs["altitude"])[:4] == ["approach", "rate", "hold",
                                                             "climb (15 deg)"]
    pitch = mode_sequence(no_pilot_runs["pitch"])
    assert pitch[:2] == ["approach", "pitch 15 deg"]
    assert set(pitch) <= {"approach", "pitch 15 deg", "stall prevention"}


def test_dive_switches_at_the_commanded_altitude(no_pilot_runs):
    h = no_pilot_runs["dive"].history
    first_climb = np.argmax(h["mode"] > 1.5)
    assert h["h_m"][first_climb - 1] <= 40.0 + 0.5
    assert h["h_m"][first_climb - 2] > 40.0 - 0.5


def test_stall_prevention_triggers_and_releases_as_specified(no_pilot_runs):
    result = no_pilot_runs["pitch"]
    h = result.history
    assert result.summary["stall_triggered"]
    loop, _, _ = compiled_loop(load_airframe(), GuidanceSettings())
    v_stall, alpha_max = loop.stall_speed_m_s, loop.settings.stall_alpha_rad
    active = h["stall_active"] > 0.5
    rises = np.flatnonzero(np.diff(active.astype(int)) == 1) + 1
    falls = np.flatnonzero(np.diff(active.astype(int)) == -1) + 1
    assert rises.size >= 1 and falls.size >= 1
    for k in rises:  # decided on the state at the start of the step (index k - 1)
        assert h["airspeed_m_s"][k - 1] < v_stall and h["alpha_rad"][k - 1] > alpha_max
    for k in falls:
        assert h["airspeed_m_s"][k - 1] >= v_stall and h["alpha_rad"][k - 1] <= alpha_max
    # while active, the pitch command is 70 % of the pitch at the trigger: pitch falls
    k = rises[0]
    assert h["theta_rad"][falls[0] - 1] < h["theta_rad"][k]


def test_pilot_acts_on_the_stall_flag_after_the_reaction_delay():
    pilot = PilotParameters.mean()
    result = simulate("pitch", microburst=ENCOUNTER, pilot=pilot, history=True)
    h = result.history
    raw = np.argmax(h["stall_latch"] > 0.5)
    acted = np.argmax(h["stall_active"] > 0.5)
    assert raw > 0
    assert acted - raw == round(pilot.reaction_delay_s / GuidanceSettings().time_step_s)


def test_pilot_noise_reaches_the_elevator_with_its_variance():
    quiet = PilotParameters(0.225, 0.15, 9.0, 0.0, 0.0)
    noisy = PilotParameters(0.225, 0.15, 9.0, 0.0, (math.radians(1.0)) ** 2)
    a = simulate("pitch", microburst=(0.0, 0.0, 2000.0, -1500.0, 0.0), pilot=quiet, history=True)
    b = simulate("pitch", microburst=(0.0, 0.0, 2000.0, -1500.0, 0.0), pilot=noisy, history=True)
    assert not a.summary["escaped"]  # calm air: no alarm, a pure approach
    # where both approaches are still airborne and out of ground effect (below 80 ft the two
    # paths part: one lands before the other and freezes)
    airborne = (a.history["h_m"] > 25.0) & (b.history["h_m"] > 25.0)
    jitter = (b.history["elevator_rad"] - a.history["elevator_rad"])[airborne]
    assert airborne.sum() > 1000
    # Noise held for T = 0.1 s through the lag tau_N sampled at T is an AR(1) process with
    # a = exp(-T / tau_N): std = sigma sqrt((1 - a) / (1 + a)) = 0.567 deg for sigma = 1 deg.
    # The pitch loop's reaction to the jitter is small, so 15 % covers it.
    a_coefficient = math.exp(-0.1 / 0.15)
    predicted = math.radians(1.0) * math.sqrt((1 - a_coefficient) / (1 + a_coefficient))
    assert np.std(jitter) == pytest.approx(predicted, rel=0.15)


@pytest.mark.parametrize("strategy", ["pitch", "dive", "altitude"])
def test_h_min_converges_when_dt_is_halved(strategy):
    """Converges as dt halves from 0.01 s (the default) to 0.005 s (within 0.1 m), and 0.02 s is
    within 0.3 m of the 0.005 s result. The bound is the discrete logic's: pitch guidance's
    stall-prevention release comes as the airspeed crosses the trigger speed at a shallow slope,
    and its time is quantised to dt (docs/validation.md)."""
    h_min = {dt: simulate(strategy, h_c=40.0, microburst=ENCOUNTER, pilot=None,
                          settings=GuidanceSettings(time_step_s=dt)).summary["h_min_m"]
             for dt in (0.02, 0.01, 0.005)}
    assert abs(h_min[0.01] - h_min[0.005]) < 0.1
    assert abs(h_min[0.02] - h_min[0.005]) < 0.3


@pytest.mark.parametrize("strategy", ["pitch", "dive", "altitude"])
def test_pilot_summaries_stable_when_dt_is_halved_with_noise_period_fixed(strategy):
    """Stated tolerance 0.5 m on h_min, 0.1 s on the escape time: the reaction delay is
    rounded to whole steps, so halving dt moves it by up to dt/2."""
    coarse = simulate(strategy, h_c=40.0, microburst=ENCOUNTER, pilot="mean", pilot_seed=7)
    fine = simulate(strategy, h_c=40.0, microburst=ENCOUNTER, pilot="mean", pilot_seed=7,
                    settings=GuidanceSettings(time_step_s=0.01))
    assert abs(coarse.summary["h_min_m"] - fine.summary["h_min_m"]) < 0.5
    assert abs(coarse.summary["t_escape_s"] - fine.summary["t_escape_s"]) < 0.1


def test_summary_only_equals_the_end_of_the_history(no_pilot_runs):
    summary = simulate("altitude", h_c=40.0, microburst=ENCOUNTER, pilot=None).summary
    assert summary["h_min_m"] == pytest.approx(no_pilot_runs["altitude"].summary["h_min_m"],
                                               abs=1e-9)
    assert summary["h_min_m"] == pytest.approx(
        np.min(no_pilot_runs["altitude"].history["h_m"][
            no_pilot_runs["altitude"].history["escaped"] > 0.5]), abs=1e-9)


def test_weak_microburst_never_alarms_and_lands():
    result = simulate("pitch", microburst=(0.3, 0.2, 2000.0, -1500.0, 0.0), pilot=None)
    assert not result.summary["escaped"] and result.summary["landed"]
    assert not result.summary["crashed"] and math.isnan(result.summary["h_min_m"])


def test_three_strategies_differ(no_pilot_runs):
    values = [r.summary["h_min_m"] for r in no_pilot_runs.values()]
    assert min(abs(a - b) for a, b in [(values[0], values[1]), (values[0], values[2]),
                                       (values[1], values[2])]) > 0.5


@pytest.mark.parametrize("bad, message", [({"strategy": "loop"}, "unknown strategy"),
                                          ({"h_c": -5.0}, "h_c"),
                                          ({"microburst": (2, 2, -100, 0, 0)}, "D")])
def test_bad_input_is_refused(bad, message):
    arguments = {"strategy": "dive", "h_c": 40.0, "microburst": ENCOUNTER, **bad}
    with pytest.raises(ValueError, match=message):
        simulate(**arguments)


def test_commanded_altitude_is_checked_where_the_parameters_are_built():
    from windshear.guidance.run_setup import UNUSED_COMMANDED_ALTITUDE_M, run_parameters
    from windshear.guidance.strategies import DIVE, PITCH

    settings = GuidanceSettings()
    p, _ = run_parameters(PITCH, math.nan, ENCOUNTER, None, settings, 0.3)
    assert np.all(np.isfinite(p)) and UNUSED_COMMANDED_ALTITUDE_M in p
    with pytest.raises(ValueError, match="h_c"):
        run_parameters(DIVE, math.nan, ENCOUNTER, None, settings, 0.3)


@pytest.mark.parametrize("strategy", ["pitch", "altitude"])
def test_merging_common_subexpressions_changes_no_bit(strategy):
    # the step is built with CasADi's cse; the same step without it must give the same states,
    # bit for bit, over a whole escape with the pilot (noise, delays, stall flag, modes)
    from windshear.guidance.run_setup import initial_conditions, run_parameters
    from windshear.guidance.strategies import parse_strategy

    loop, _, _ = compiled_loop(load_airframe(), GuidanceSettings())
    pilot = PilotParameters.mean()
    z0, trim = initial_conditions(loop, ENCOUNTER, pilot)
    p, _ = run_parameters(parse_strategy(strategy), 40.0, ENCOUNTER, pilot, loop.settings,
                          trim.throttle)
    steps = int(round(30.0 / loop.settings.time_step_s))  # approach, alarm, escape, minimum
    noise = np.random.default_rng(7).standard_normal((2, steps))
    merged, plain = loop.step_function(), loop.step_function(cse=False)
    # the delay register's shift (one copy per step of the longest delay) has nothing to merge,
    # so the share saved falls as the step shrinks: 32 % at 0.02 s, 19 % at 0.01 s
    assert merged.n_instructions() < 0.85 * plain.n_instructions()
    runs = [np.array(f.mapaccum(steps)(z0, noise, np.tile(p[:, None], steps)))
            for f in (merged, plain)]
    assert np.array_equal(runs[0], runs[1])
    escaped = loop.layout.slices["escaped"].start
    assert runs[0][escaped, -1] == 1.0  # the comparison covers the escape, not just the approach


def test_turbulence_of_vanishing_intensity_leaves_the_run_unchanged():
    # the five filter states and the gust path are added only with turbulence; as its intensity
    # goes to 0 the run must tend to the run without it
    plain = simulate("dive", h_c=40.0, microburst=ENCOUNTER, pilot="mean", pilot_seed=3)
    faint = simulate("dive", h_c=40.0, microburst=ENCOUNTER, pilot="mean", pilot_seed=3,
                     settings=GuidanceSettings(turbulence_w20_m_s=1e-9))
    assert faint.summary["t_escape_s"] == plain.summary["t_escape_s"]
    assert faint.summary["h_min_m"] == pytest.approx(plain.summary["h_min_m"], abs=1e-6)
    rough = simulate("dive", h_c=40.0, microburst=ENCOUNTER, pilot="mean", pilot_seed=3,
                     settings=GuidanceSettings(turbulence_w20_m_s=15.4))
    assert abs(rough.summary["h_min_m"] - plain.summary["h_min_m"]) > 0.1
    loop, _, _ = compiled_loop(load_airframe(), GuidanceSettings(turbulence_w20_m_s=15.4))
    assert loop.noise_size == 5 and loop.layout.sizes["turbulence"] == 5


def test_the_microburst_model_reaches_the_loop_and_must_match_its_aircraft():
    from windshear.guidance.closed_loop import ClosedLoop
    from windshear.symbolic.aircraft import Aircraft

    runs = {name: simulate("pitch", microburst=ENCOUNTER,
                           settings=GuidanceSettings(microburst_model=name))
            for name in ("paper", "oseguera-bowles", "vicroy")}
    alarms = {name: run.summary["t_escape_s"] for name, run in runs.items()}
    assert len(set(alarms.values())) == 3
    with pytest.raises(ValueError, match="settings select"):
        ClosedLoop(Aircraft(), GuidanceSettings(microburst_model="vicroy"))
    with pytest.raises(ValueError, match="microburst_model.*allowed: paper"):
        GuidanceSettings(microburst_model="jaws")


def test_the_readmes_escape_start_is_todays_model(no_pilot_runs):
    from pathlib import Path

    readme = " ".join((Path(__file__).parent.parent / "README.md").read_text().split())
    start = no_pilot_runs["pitch"].summary["t_escape_s"]
    assert f"The escape starts at {start:.1f} s (the paper: about 10 s)" in readme
