"""The optimal 6-DOF escape: a valid trajectory of the simulator's model, within the limits, and
an upper bound on what the strategies achieve."""

import math

import numpy as np
import pytest

from windshear.guidance.lateral import aileron_command, rudder_command
from windshear.guidance.settings import GuidanceSettings
from windshear.optimal.escape import ALTITUDE_ROW, alpha_function, solve_optimal_escape
from windshear.optimal.strategy_benchmark import (
    NoEscape,
    escape_benchmark,
    escape_start_and_guess,
)
from windshear.symbolic.aircraft import Aircraft
from windshear.symbolic.airframe import load_airframe
from windshear.symbolic.integrators import rk4_step_function
from windshear.symbolic.states import N_STATES

# one optimal solve (about 10 s) is shared by the module through its fixture
pytestmark = pytest.mark.slow

MICROBURST = (2.0, 2.0, 2000.0, -1500.0, 0.0)


@pytest.fixture(scope="module")
def benchmark():
    return escape_benchmark(MICROBURST, intervals=50)


@pytest.mark.slow
def test_optimum_is_an_upper_bound_of_the_strategies(benchmark):
    assert benchmark["status"] == "Solve_Succeeded"
    for name, entry in benchmark["strategies"].items():
        assert entry["regret_m"] > 0.0, name
        assert entry["regret_mean_pilot_m"] > 0.0, name
    assert benchmark["h_min_opt_m"] <= benchmark["optimal"].optimal.states[ALTITUDE_ROW, 0]


def test_optimal_trajectory_respects_the_limits(benchmark):
    airframe = load_airframe()
    states = benchmark["optimal"].optimal.states
    rates = benchmark["optimal"].optimal.controls
    assert np.all(states[N_STATES] <= airframe.elevator_max_rad + 1e-8)
    assert np.all(states[N_STATES] >= airframe.elevator_min_rad - 1e-8)
    assert rates.shape[0] == 1 and np.all(np.abs(rates[0]) <= airframe.elevator_rate_rad_s + 1e-8)
    alpha = np.array(alpha_function(Aircraft(airframe)).map(states.shape[1])(states, MICROBURST))
    assert alpha.max() <= GuidanceSettings().stall_alpha_rad + 1e-6
    assert benchmark["alpha_limit_deg"] == pytest.approx(15.0)


def test_optimal_controls_fly_the_same_in_the_simulators_integrator(benchmark):
    """Re-fly the optimal elevator with the simulator's 13-state RK4 at its 0.02 s step, the
    aileron and rudder from the strategies' lateral loops sampled at each step (as the loop does)."""
    settings = GuidanceSettings()
    optimal = benchmark["optimal"].optimal
    aircraft = Aircraft()
    outputs = aircraft.output_function()
    interval = optimal.time_s[1] - optimal.time_s[0]
    per_interval = int(round(interval / 0.02))
    h = interval / per_interval
    step = rk4_step_function(aircraft.dynamics_function(), h)
    x = optimal.states[:N_STATES, 0]
    elevator = optimal.states[N_STATES, 0]
    lowest = x[ALTITUDE_ROW]
    for i in range(optimal.controls.shape[1]):
        for _ in range(per_interval):
            beta = float(outputs(x, [elevator, 0.0, 0.0, 1.0], MICROBURST)[2])
            u = [elevator + 0.5 * h * optimal.controls[0, i],
                 aileron_command(x[6], x[3], settings), rudder_command(x[5], beta, settings), 1.0]
            x = np.array(step(x, u, MICROBURST)).ravel()
            elevator += h * optimal.controls[0, i]
            lowest = min(lowest, x[ALTITUDE_ROW])
    assert lowest == pytest.approx(benchmark["h_min_opt_m"], abs=0.3)
    assert x[ALTITUDE_ROW] == pytest.approx(optimal.states[ALTITUDE_ROW, -1], abs=0.5)


def test_the_optimum_flies_wings_level_like_the_strategies(benchmark):
    states = benchmark["optimal"].optimal.states
    assert np.abs(states[6]).max() < math.radians(1.0)     # bank
    assert np.abs(states[10]).max() < 1.0                  # lateral position, m


def test_between_node_check_is_reported(benchmark):
    assert benchmark["node_error_m"] < 0.05
    assert benchmark["h_min_between_nodes_m"] == pytest.approx(benchmark["h_min_opt_m"], abs=0.3)


def test_no_alarm_means_no_escape():
    with pytest.raises(NoEscape):
        escape_start_and_guess((0.0, 0.0, 2000.0, -1500.0, 0.0), 20, GuidanceSettings(),
                               load_airframe())


def test_bad_guess_and_alpha_limit_are_refused():
    start, horizon, (states, rates), _ = escape_start_and_guess(MICROBURST, 20, GuidanceSettings(),
                                                                load_airframe())
    with pytest.raises(ValueError, match="guess"):
        solve_optimal_escape(start, MICROBURST, horizon, (states[:, :-1], rates), intervals=20)
    with pytest.raises(ValueError, match="alpha_max"):
        solve_optimal_escape(start, MICROBURST, horizon, (states, rates), intervals=20,
                             alpha_max_rad=math.radians(30.0))


def test_the_benchmark_optimum_flies_the_strategies_microburst_model():
    from windshear.optimal.strategy_benchmark import benchmark_escape_problem
    from windshear.symbolic.airframe import load_airframe

    settings = GuidanceSettings(microburst_model="vicroy", microburst_match="downdraft")
    problem = benchmark_escape_problem(4, settings, load_airframe())
    assert problem.aircraft.microburst_model == settings.microburst
    with pytest.raises(ValueError, match="deterministic"):
        benchmark_escape_problem(4, GuidanceSettings(turbulence_w20_m_s=7.7), load_airframe())
