"""The rounded |beta| of the drag: exact at zero, within its width everywhere, smooth."""

import casadi as ca
import numpy as np
import pytest

from windshear.symbolic.aerodynamics import SMOOTH_ABS_WIDTH_RAD, smooth_abs


@pytest.mark.parametrize("beta", [-0.3, -1e-2, -1e-4, 0.0, 1e-4, 1e-2, 0.3])
def test_close_to_abs_and_symmetric(beta):
    value = float(smooth_abs(beta))
    assert 0.0 <= abs(beta) - value <= SMOOTH_ABS_WIDTH_RAD
    assert value == pytest.approx(float(smooth_abs(-beta)), abs=0.0)


def test_twice_differentiable_at_zero():
    beta = ca.SX.sym("beta")
    f = smooth_abs(beta)
    gradient, hessian = ca.Function("d", [beta], [ca.gradient(f, beta), ca.hessian(f, beta)[0]])(0.0)
    assert float(gradient) == 0.0
    assert float(hessian) == pytest.approx(1.0 / SMOOTH_ABS_WIDTH_RAD)
    # the slope approaches +-1 away from the corner, as |beta| does
    slope = ca.Function("s", [beta], [ca.gradient(f, beta)])
    assert float(slope(0.05)) == pytest.approx(1.0, abs=1e-3)
    assert float(slope(-0.05)) == pytest.approx(-1.0, abs=1e-3)
    assert np.isfinite(float(hessian))
