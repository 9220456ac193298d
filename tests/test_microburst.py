"""The microburst of eqs. (17)-(20) against values computed by hand from the paper's formulas."""

import math

import numpy as np
import pytest

from windshear.symbolic.microburst import microburst_function

MICROBURST = [2.0, 2.0, 2000.0, -1500.0, 0.0]


def hand_wind(x, y, h, f_r, f_h, d, x_c, y_c):
    """Eqs. (17)-(20) typed straight from the paper (cos/sin of the radial direction)."""
    r = math.hypot(x - x_c, y - y_c)
    w_r = f_r * (100.0 / (((r - d / 2) / 200.0) ** 2 + 10.0)
                 - 100.0 / (((r + d / 2) / 200.0) ** 2 + 10.0))
    w_h = -f_h * 0.4 * h / ((r / 400.0) ** 4 + 10.0)
    psi = math.atan2(y - y_c, x - x_c)
    return np.array([math.cos(psi) * w_r, math.sin(psi) * w_r, -w_h])


@pytest.fixture(scope="module")
def wind():
    return microburst_function()


def evaluate(wind, x, y, h, microburst=MICROBURST):
    w, j = wind([x, y, -h], microburst)
    return np.array(w).ravel(), np.array(j)


def test_hand_values_at_the_peak_outflow_ring(wind):
    # r = D/2 = 1000 m ahead of the centre: W_r = 2 (100/10 - 100/110) = 18.1818 m/s
    w, _ = evaluate(wind, -2500.0, 0.0, 100.0)
    assert w[0] == pytest.approx(-2.0 * (10.0 - 100.0 / 110.0), rel=1e-12)  # headwind
    assert w[1] == pytest.approx(0.0, abs=1e-12)
    # W_h = -2 * 0.4 * 100 / ((1000/400)^4 + 10) = -80 / 49.0625; NED down = +1.6306
    assert w[2] == pytest.approx(80.0 / 49.0625, rel=1e-12)


@pytest.mark.parametrize("point", [(-2200.0, 300.0, 150.0), (-300.0, -450.0, 40.0),
                                   (700.0, 20.0, 5.0), (-1500.0, 800.0, 80.0)])
@pytest.mark.parametrize("microburst", [MICROBURST, [3.1, 0.7, 1200.0, -900.0, 250.0]])
def test_matches_paper_formula(wind, point, microburst):
    w, _ = evaluate(wind, *point, microburst)
    np.testing.assert_allclose(w, hand_wind(*point, *microburst), rtol=1e-12, atol=1e-12)


def test_centre_is_smooth_calm_horizontally_and_strongest_downdraft(wind):
    w, j = evaluate(wind, -1500.0, 0.0, 100.0)
    assert np.all(np.isfinite(j))
    np.testing.assert_allclose(w[:2], 0.0, atol=1e-14)
    assert w[2] == pytest.approx(2.0 * 0.4 * 100.0 / 10.0)  # 8 m/s downdraft


def test_no_vertical_wind_at_the_ground(wind):
    for x in (-3000.0, -1500.0, -700.0, 400.0):
        w, _ = evaluate(wind, x, 120.0, 0.0)
        assert w[2] == 0.0


def test_axisymmetry(wind):
    x_c, y_c = MICROBURST[3], MICROBURST[4]
    r, h = 850.0, 60.0
    reference = None
    for angle in np.linspace(0.0, 2.0 * math.pi, 7, endpoint=False):
        w, _ = evaluate(wind, x_c + r * math.cos(angle), y_c + r * math.sin(angle), h)
        radial = w[0] * math.cos(angle) + w[1] * math.sin(angle)
        tangential = -w[0] * math.sin(angle) + w[1] * math.cos(angle)
        assert tangential == pytest.approx(0.0, abs=1e-12)
        if reference is None:
            reference = (radial, w[2])
        assert radial == pytest.approx(reference[0], rel=1e-12)
        assert w[2] == pytest.approx(reference[1], rel=1e-12)
    assert reference[0] > 0.0  # outflow points away from the centre


@pytest.mark.parametrize("point", [(-2600.0, 150.0, 120.0), (-1500.0, 0.0, 50.0),
                                   (-400.0, -300.0, 20.0)])
def test_symbolic_jacobian_against_central_differences(wind, point):
    x, y, h = point
    _, jacobian = evaluate(wind, x, y, h)
    step = 1e-3
    numeric = np.zeros((3, 3))
    base = np.array([x, y, -h])
    for k in range(3):
        dp = np.zeros(3)
        dp[k] = step
        plus = np.array(wind(base + dp, MICROBURST)[0]).ravel()
        minus = np.array(wind(base - dp, MICROBURST)[0]).ravel()
        numeric[:, k] = (plus - minus) / (2 * step)
    np.testing.assert_allclose(jacobian, numeric, rtol=1e-6, atol=1e-9)
