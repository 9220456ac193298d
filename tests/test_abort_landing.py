"""The abort-landing benchmark: wind shapes C1 at the joins, IPOPT convergence, mesh check."""

import math

import casadi as ca
import pytest

from windshear.optimal.abort_landing import solve_abort_landing, wind_a, wind_b
from windshear.optimal.abort_landing_pitch_law import simulate_pitch_attitude_law


@pytest.mark.parametrize("shape", [wind_a, wind_b])
@pytest.mark.parametrize("join", [500.0, 4100.0, 4600.0])
def test_wind_shapes_are_continuously_differentiable_at_the_joins(shape, join):
    x = ca.SX.sym("x")
    f = ca.Function("f", [x], [shape(x), ca.jacobian(shape(x), x)])
    left = [float(v) for v in f(join - 1e-7)]
    right = [float(v) for v in f(join + 1e-7)]
    assert left[0] == pytest.approx(right[0], abs=1e-4)
    assert left[1] == pytest.approx(right[1], abs=1e-5)


@pytest.mark.slow
def test_solves_and_refines_consistently():
    coarse = solve_abort_landing(1.0, intervals=50)
    fine = solve_abort_landing(1.0, intervals=100)
    assert coarse.status == fine.status == "Solve_Succeeded"
    # halving the mesh moves h_min by about 0.1 ft (docs/optimal.md); 0.5 ft leaves room for
    # IPOPT's tolerance, while a formulation error would move it by tens of feet
    assert abs(coarse.h_min_ft - fine.h_min_ft) < 0.5
    # the epigraph bound is attained: h_low equals the lowest node altitude
    assert fine.h_min_ft == pytest.approx(fine.states[1].min(), abs=1e-4)
    assert fine.states[4].max() <= math.radians(17.2) + 1e-8
    assert fine.states[3, -1] == pytest.approx(math.radians(7.431), abs=1e-8)
    # the continuous trajectory of the same controls, 10x finer, matches at and between nodes
    assert fine.node_error_ft < 0.1
    assert fine.h_min_between_nodes_ft == pytest.approx(fine.h_min_ft, abs=0.5)


@pytest.mark.slow
def test_constant_pitch_law_is_below_the_optimum_and_free_of_its_gain():
    law = simulate_pitch_attitude_law(1.0)
    stiffer = simulate_pitch_attitude_law(1.0, gain_1_s=20.0)
    finer = simulate_pitch_attitude_law(1.0, time_step_s=0.005)
    optimum = solve_abort_landing(1.0, intervals=50)
    assert abs(law["h_min_ft"] - stiffer["h_min_ft"]) < 1.0
    assert abs(law["h_min_ft"] - finer["h_min_ft"]) < 0.01
    assert law["h_min_ft"] < optimum.h_min_between_nodes_ft - 50.0
    # the law keeps alpha within its limit and follows 15 deg pitch once the rate allows
    assert law["states"][4].max() <= math.radians(17.2) + 1e-9
    pitch = law["states"][3] + law["states"][4]
    assert abs(math.degrees(pitch[-1]) - 15.0) < 0.5 or law["states"][4, -1] >= math.radians(17.19)


@pytest.mark.slow
def test_stronger_wind_lowers_the_optimum():
    weaker, stronger = (solve_abort_landing(k, intervals=40).h_min_ft for k in (0.95, 1.05))
    assert stronger < weaker


@pytest.mark.slow
def test_table_example_runs():
    import subprocess
    import sys
    from pathlib import Path

    script = Path(__file__).parent.parent / "examples" / "abort_landing_table.py"
    out = subprocess.run([sys.executable, str(script), "--k", "1.0", "--intervals", "20", "40"],
                         capture_output=True, text=True, check=True).stdout
    row = out.strip().splitlines()[-1].split("|")
    # the table prints the library's optimum at each mesh, to the 0.1 ft it shows
    assert row[1].strip() == "1.00"
    for column, intervals in ((2, 20), (3, 40)):
        expected = solve_abort_landing(1.0, intervals=intervals).h_min_ft
        assert float(row[column]) == pytest.approx(expected, abs=0.051)
    assert float(row[7]) == pytest.approx(simulate_pitch_attitude_law(1.0)["h_min_ft"], abs=0.051)
