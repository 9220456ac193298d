"""The approach flown once per sample: every case's table bit for bit that of flying it from the
start (windshear.guidance.shared_approach, windshear.montecarlo.approach_sharing)."""

import casadi as ca
import numpy as np
import pytest

from windshear.guidance.closed_loop import PARAMETER_LAYOUT
from windshear.guidance.compiled_run import compiled_loop
from windshear.guidance.escape_api import EscapeStrategy, StrategyParameter
from windshear.guidance.shared_approach import (
    approach_prefix_function,
    branch_states,
    prefix_initial_state,
    prefix_loop,
    replay_periods,
    run_from_function,
)
from windshear.guidance.strategies import ALTITUDE, parse_strategy
from windshear.montecarlo.approach_sharing import evaluate_cases, shared_approach_functions
from windshear.montecarlo.batch import BatchRunner
from windshear.study.config import config_from_dict, load_config
from windshear.study.sampling import draw_sample


def _same(a: dict, b: dict) -> bool:
    for name in a:
        x, y = np.asarray(a[name]), np.asarray(b[name])
        equal = np.array_equal(x, y, equal_nan=True) if x.dtype.kind == "f" else np.array_equal(x, y)
        if not equal:
            return False
    return True


@pytest.mark.slow
def test_every_case_from_the_shared_approach_is_the_case_from_the_start():
    config = config_from_dict({"study": {"samples": 6, "seed": 20070301,
                                         "strategies": ["pitch", "dive", "altitude"],
                                         "commanded_altitudes_m": [10, 40], "pilot": [True, False]}})
    loop, _, run = compiled_loop(config.airframe, config.settings)
    runner = BatchRunner(loop, run, threads=2)
    samples = [draw_sample(config, i) for i in range(6)]
    trims = runner.prepare(samples)
    cases = config.cases()
    shared = shared_approach_functions(loop, "vm")
    for case, columns in zip(cases, evaluate_cases(runner, shared, cases, samples, trims)):
        assert _same(runner.evaluate(*case, samples, trims), columns), case


def test_an_alarm_that_engages_the_hold_at_once_still_branches_exactly():
    """Sample 367 of the paper study (seed 20070301), altitude guidance at 70 m with the pilot:
    the hold engages right at the alarm, reading the hold filter's state; branching at the start
    of the alarm's own period (the first version) crashed it, the run from the start survives."""
    config = load_config("examples/paper.toml")
    loop, _, run = compiled_loop(config.airframe, config.settings)
    runner = BatchRunner(loop, run, threads=1)
    samples = [draw_sample(config, 367)]
    z0, noise, p70, _ = runner.case_inputs(ALTITUDE, 70.0, True, samples,
                                           runner.prepare(samples))
    _, _, p10, _ = runner.case_inputs(ALTITUDE, 10.0, True, samples,
                                      runner.prepare(samples))
    prefix = prefix_loop(loop)
    z_branch, periods = approach_prefix_function(prefix)(
        prefix_initial_state(z0, config.settings.register_length), noise, p10)
    h_c_row = PARAMETER_LAYOUT.slices["h_c_m"].start
    states = branch_states(prefix, loop, np.array(z_branch), p70[h_c_row])
    from_branch = np.array(run_from_function(loop)(states, noise, p70, periods)).ravel()
    assert np.array_equal(from_branch, np.array(run(z0, noise, p70)).ravel())
    assert 0 < float(periods) < config.settings.noise_samples


class _LowAndSlow(EscapeStrategy):
    """A plug-in whose delayed condition reads h_c, the airspeed and its own parameter: climb
    at its pitch target until the aircraft is noticed above h_c and faster than the margin."""

    name = "low-and-slow"
    modes = ("climb", "level")
    needs_commanded_altitude = True
    parameters = (StrategyParameter("speed_margin_m_s", 60.0, 0.0, 200.0,
                                    "airspeed above which the climb ends at h_c"),)

    def conditions(self, view):
        return {"high_and_fast": ca.logic_and(view.altitude_m > view.commanded_altitude_m,
                                              view.airspeed_m_s > self.value("speed_margin_m_s"))}

    def next_mode(self, mode, view):
        return ca.if_else(ca.logic_and(mode == 1, view.delayed["high_and_fast"]), 2.0, mode)

    def pitch_command_rad(self, mode, view):
        return ca.if_else(mode == 1, 0.26, view.climb_rate_pitch_rad(0.0))


@pytest.mark.slow
def test_a_plug_in_and_the_other_built_ins_branch_from_the_shared_approach_bit_for_bit():
    # a plug-in delays a condition on any field of the pilot's view: each case refills its
    # register by flying the periods before the branch again (no rebuild of the paper's kind).
    # h_c = 20 m and 600 m lie either side of every alarm, so that the condition differs between
    # the cases at the branch (with a register left as the prefix's, the test fails)
    plug_in = _LowAndSlow()
    strategies = ("pitch", "flight-path", plug_in)
    config = config_from_dict({"study": {"samples": 4, "seed": 20070301,
                                         "strategies": ["pitch", "flight-path", "altitude"],
                                         "commanded_altitudes_m": [20, 600], "pilot": [True, False]}})
    loop, _, run = compiled_loop(config.airframe, config.settings,
                                 tuple(parse_strategy(s) for s in strategies))
    runner = BatchRunner(loop, run, threads=2)
    samples = [draw_sample(config, i) for i in range(4)]
    trims = runner.prepare(samples)
    cases = [(strategy, h_c, pilot) for strategy in (parse_strategy("flight-path"), plug_in)
             for h_c in (20.0, 600.0) for pilot in (True, False)]
    shared = shared_approach_functions(loop, "vm")
    assert not shared.rebuild
    for case, columns in zip(cases, evaluate_cases(runner, shared, cases, samples, trims)):
        assert _same(runner.evaluate(*case, samples, trims), columns), case
    assert replay_periods(config.settings) * config.settings.substeps >= \
        config.settings.register_length


def test_only_the_paper_strategies_have_their_register_rebuilt():
    config = config_from_dict({})
    # docs/model.md: "1 + ceil(register length / steps per period) periods earlier (12 periods,
    # 1.2 s of flight, at the default settings)"
    periods = 1 + replay_periods(config.settings)
    assert (periods, periods * config.settings.noise_period_s) == (12, pytest.approx(1.2))
    loop = compiled_loop(config.airframe, config.settings, (_LowAndSlow(),))[0]
    with pytest.raises(ValueError, match="rebuild = True needs the paper's strategies"):
        shared_approach_functions(loop, "vm", rebuild=True)


def test_the_calibrations_gain_scales_branch_from_the_shared_approach_bit_for_bit():
    # the calibration flies altitude guidance with candidate hold gains: they act only once the
    # hold engages, after the alarm, so every candidate shares the approach
    config = config_from_dict({"study": {"samples": 4, "seed": 20070301}})
    loop, _, run = compiled_loop(config.airframe, config.settings)
    runner = BatchRunner(loop, run, threads=2)
    samples = [draw_sample(config, i) for i in range(4)]
    trims = runner.prepare(samples)
    cases = [(ALTITUDE, 30.0, True, (2.0, 0.5)), (ALTITUDE, 100.0, True, (0.25, 4.0)),
             (ALTITUDE, 30.0, False, (4.0, 0.25))]
    flown = evaluate_cases(runner, shared_approach_functions(loop, "vm"), cases, samples, trims)
    for (strategy, h_c, pilot, scale), columns in zip(cases, flown):
        from_start = runner.evaluate(strategy, h_c, pilot, samples, trims, scale)
        assert _same(from_start, columns), (h_c, pilot, scale)
    # the scales matter: a test of cases they do not change could not fail
    assert not _same(flown[0], runner.evaluate(ALTITUDE, 30.0, True, samples, trims))
