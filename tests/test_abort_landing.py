"""The abort-landing benchmark: wind shapes C1 at the joins, IPOPT convergence, mesh check."""

import math

import casadi as ca
import pytest

from windshear.optimal.abort_landing import solve_abort_landing, wind_a, wind_b


@pytest.mark.parametrize("shape", [wind_a, wind_b])
@pytest.mark.parametrize("join", [500.0, 4100.0, 4600.0])
def test_wind_shapes_are_continuously_differentiable_at_the_joins(shape, join):
    x = ca.SX.sym("x")
    f = ca.Function("f", [x], [shape(x), ca.jacobian(shape(x), x)])
    left = [float(v) for v in f(join - 1e-7)]
    right = [float(v) for v in f(join + 1e-7)]
    assert left[0] == pytest.approx(right[0], abs=1e-4)
    assert left[1] == pytest.approx(right[1], abs=1e-5)


def test_solves_and_refines_consistently():
    coarse = solve_abort_landing(1.0, intervals=50)
    fine = solve_abort_landing(1.0, intervals=100)
    assert coarse.success and fine.success and fine.status == "Solve_Succeeded"
    assert abs(coarse.h_min_ft - fine.h_min_ft) < 10.0
    # the epigraph bound is attained: h_low equals the lowest node altitude
    assert fine.h_min_ft == pytest.approx(fine.states[1].min(), abs=1e-4)
    assert fine.states[4].max() <= math.radians(17.2) + 1e-8
    assert fine.states[3, -1] == pytest.approx(math.radians(7.431), abs=1e-8)
