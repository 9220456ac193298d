"""MaxMinAltitudeProblem on problems whose optimum is known in closed form."""

import casadi as ca
import numpy as np
import pytest

from windshear.optimal.homotopy import solve_with_homotopy
from windshear.optimal.problem import MaxMinAltitudeProblem, SolverFailure


def falling_mass(h0=10.0, v0=-5.0, horizon=10.0, intervals=20, threads=2):
    """h'' = u + a, |u| <= 1, a a parameter (0 here): the best is u = +1 throughout, so
    min h = h0 - v0^2 / (2 (1 + a)) at t = -v0 / (1 + a)."""
    x, u, t, a = ca.SX.sym("x", 2), ca.SX.sym("u"), ca.SX.sym("t"), ca.SX.sym("a")
    f = ca.Function("f", [x, u, t, a], [ca.vertcat(x[1], u + a)])
    problem = MaxMinAltitudeProblem(f, intervals, altitude_row=0,
                                    state_scale=(10.0, 5.0), control_scale=(1.0,), substeps=1,
                                    threads=threads)
    problem.set_start([h0, v0], horizon)
    problem.set_parameters([0.0])
    problem.bound_control(0, -1.0, 1.0)
    times = np.linspace(0.0, horizon, intervals + 1)
    problem.set_initial_guess(np.vstack([h0 + v0 * times, v0 + 0 * times]),
                              np.zeros((1, intervals)))
    return problem


def test_max_min_altitude_of_a_falling_mass_is_the_analytic_one():
    solution = falling_mass().solve()
    # RK4 is exact for this polynomial motion, and t = 5 s is a node: h_min = 10 - 25/2
    assert solution.success
    assert solution.min_altitude == pytest.approx(-2.5, abs=1e-6)
    assert np.all(solution.controls[0, :10] > 1.0 - 1e-6)
    check = solution.between_nodes(refine=8, altitude_row=0)
    assert np.max(check["node_error"]) < 1e-9
    assert check["min_altitude"] == pytest.approx(-2.5, abs=1e-6)


def test_one_problem_solves_new_starts_and_parameters_without_a_rebuild():
    problem = falling_mass()
    problem.solve()
    nlp_variables = problem.opti.nx
    # a = 0.25, v0 = -5: t = 4 s (a node), min h = 10 - 25 / 2.5 = 0
    problem.set_parameters([0.25])
    solution = problem.solve()
    assert solution.min_altitude == pytest.approx(0.0, abs=1e-6)
    # a later start and a shorter horizon: the node times follow, the optimum is the same motion
    problem.set_start([10.0, -4.0], 8.0, t0_s=3.0)
    problem.set_parameters([0.0])
    solution = problem.solve()
    assert solution.min_altitude == pytest.approx(10.0 - 8.0, abs=1e-6)
    np.testing.assert_allclose(solution.time_s, 3.0 + np.linspace(0.0, 8.0, 21))
    assert problem.opti.nx == nlp_variables
    check = solution.between_nodes(refine=4, altitude_row=0)
    assert np.max(check["node_error"]) < 1e-9


def test_a_solve_without_start_or_parameters_says_what_is_missing():
    x, u, t, a = ca.SX.sym("x", 2), ca.SX.sym("u"), ca.SX.sym("t"), ca.SX.sym("a")
    f = ca.Function("f", [x, u, t, a], [ca.vertcat(x[1], u + a)])
    problem = MaxMinAltitudeProblem(f, 10, altitude_row=0, state_scale=(1.0, 1.0),
                                    control_scale=(1.0,))
    with pytest.raises(ValueError, match="set_start"):
        problem.solve()
    problem.set_start([0.0, 0.0], 1.0)
    with pytest.raises(ValueError, match="set_parameters"):
        problem.solve()


def test_parameters_of_the_wrong_size_are_refused():
    with pytest.raises(ValueError, match="parameter values"):
        falling_mass().set_parameters([0.0, 1.0])


def test_min_between_nodes_can_be_lower_than_at_the_nodes():
    # with 0.3 s nodes the true minimum (t = 5 s) falls between two nodes
    solution = falling_mass(horizon=9.9, intervals=33).solve()
    check = solution.between_nodes(refine=30, altitude_row=0)
    assert check["min_altitude"] <= solution.min_altitude + 1e-9
    assert check["min_altitude"] == pytest.approx(-2.5, abs=1e-3)


def test_infeasible_problem_raises_with_ipopt_status():
    problem = falling_mass()
    problem.bound_state(0, low=1e4, nodes=-1)   # cannot climb 10 km in 10 s with |u| <= 1
    with pytest.raises(SolverFailure) as info:
        problem.solve(max_iter=200)
    assert info.value.status in ("Infeasible_Problem_Detected", "Maximum_Iterations_Exceeded",
                                 "Restoration_Failed", "Local_Infeasibility")
    assert info.value.last_iterate is not None and not info.value.last_iterate.success


def test_homotopy_walks_up_from_the_start_intensity():
    class Solution:
        def __init__(self, k):
            self.states, self.controls, self.status = k, k, "Solve_Succeeded"
            self.iterations, self.solve_time_s = 1, 0.0

    def solve(k, guess):
        if guess is None and k > 0.6:          # cold starts fail above 0.6
            raise SolverFailure("Restoration_Failed", 5, 0.0, None)
        if guess is not None and k - guess[0] > 0.2:   # warm starts reach 0.2 further
            raise SolverFailure("Restoration_Failed", 5, 0.0, None)
        return Solution(k)

    solution, path = solve_with_homotopy(solve, 1.25, 0.5)
    assert solution.states == 1.25
    levels = [p["intensity"] for p in path if p["status"] == "Solve_Succeeded"]
    assert levels[0] == 0.5 and levels[-1] == 1.25 and levels == sorted(levels)
    assert path[0] == {"intensity": 1.25, "status": "Restoration_Failed", "iterations": 5,
                       "solve_time_s": 0.0, "warm": False}


def test_homotopy_that_stalls_is_a_failure():
    def solve(k, guess):
        if k > 0.5:
            raise SolverFailure("Restoration_Failed", 1, 0.0, None)
        return type("S", (), {"states": 0, "controls": 0, "status": "ok", "iterations": 1,
                              "solve_time_s": 0.0})()

    with pytest.raises(SolverFailure, match="stalled"):
        solve_with_homotopy(solve, 1.0, 0.5, max_halvings=2)


def test_the_threaded_step_gives_the_same_iterates_bit_for_bit():
    one, two = falling_mass(threads=1).solve(), falling_mass(threads=2).solve()
    assert one.iterations == two.iterations
    assert np.array_equal(one.states, two.states) and np.array_equal(one.controls, two.controls)
