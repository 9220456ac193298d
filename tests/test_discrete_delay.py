import casadi as ca
import numpy as np
import pytest

from windshear.guidance.discrete_delay import delay_selector, delayed, push
from windshear.guidance.neuromuscular import neuromuscular_derivative
from windshear.symbolic.integrators import rk4_step


@pytest.mark.parametrize("delay_steps", [0, 1, 7, 11])
def test_flag_is_shifted_by_the_delay(delay_steps):
    register = ca.SX.sym("r", 15)
    value = ca.SX.sym("v")
    n = ca.SX.sym("n")
    g = ca.Function("g", [register, value, n],
                    [push(register, value), delayed(push(register, value), n)])
    flag = (np.arange(40) >= 5).astype(float)  # raw flag rises at step 5
    state = np.zeros(15)
    out = []
    for v in flag:
        state, d = (np.array(a).ravel() for a in g(state, v, delay_steps))
        out.append(float(d[0]))
    assert np.argmax(np.array(out) > 0.5) == 5 + delay_steps


def test_a_shared_selector_reads_every_register_at_the_same_delay():
    registers = [ca.SX.sym(name, 9) for name in "abc"]
    n = ca.SX.sym("n")
    selector = delay_selector(n, 9)
    g = ca.Function("g", [*registers, n],
                    [ca.vertcat(*(delayed(r, n, selector) for r in registers)),
                     ca.vertcat(*(delayed(r, n) for r in registers))])
    values = [np.arange(9.0) + 10 * i for i in range(3)]
    for steps in range(9):
        shared, alone = (np.array(v).ravel() for v in g(*values, steps))
        assert np.array_equal(shared, alone) and np.array_equal(shared, [steps, 10 + steps, 20 + steps])


def test_neuromuscular_lag_step_response():
    tau_n, dt = 0.15, 1e-3
    y = ca.DM(0.0)
    values = []
    for _ in range(600):
        y = rk4_step(lambda s: neuromuscular_derivative(s, 1.0, tau_n), y, dt)
        values.append(float(y))
    t = np.arange(1, 601) * dt
    np.testing.assert_allclose(values, 1.0 - np.exp(-t / tau_n), atol=1e-10)
