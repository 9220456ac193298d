import itertools

import casadi as ca
import numpy as np
import pytest

from windshear.guidance.discrete_delay import (
    delay_selector,
    delayed,
    pack_flags,
    push,
    unpack_flags,
)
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


def test_packed_flags_come_back_unchanged():
    flags = [ca.SX.sym(name) for name in "abc"]
    g = ca.Function("g", flags, unpack_flags(pack_flags(flags), 3))
    for bits in itertools.product([0.0, 1.0], repeat=3):
        assert [float(v) for v in g(*bits)] == list(bits)


@pytest.mark.parametrize("delay_steps", [0, 3, 8])
def test_one_packed_register_delays_each_flag_like_its_own_register(delay_steps):
    flags, n = [ca.SX.sym(name) for name in "abc"], ca.SX.sym("n")
    packed, own = ca.SX.sym("packed", 9), [ca.SX.sym(f"own{i}", 9) for i in range(3)]
    packed_next = push(packed, pack_flags(flags))
    own_next = [push(r, f) for r, f in zip(own, flags)]
    g = ca.Function("g", [packed, *own, *flags, n],
                    [packed_next, *own_next,
                     ca.vertcat(*unpack_flags(delayed(packed_next, n), 3)),
                     ca.vertcat(*(delayed(r, n) for r in own_next))])
    rng = np.random.default_rng(delay_steps)
    state = [np.zeros(9) for _ in range(4)]
    for values in (rng.random((30, 3)) < 0.4).astype(float):
        *state, from_packed, from_own = (np.array(v).ravel() for v in g(*state, *values, delay_steps))
        assert np.array_equal(from_packed, from_own)
