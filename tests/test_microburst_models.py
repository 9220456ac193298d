"""The Oseguera-Bowles and Vicroy microbursts: mass conservation, their published shape
constants, hand values on the peak-outflow ring and on the axis, the mapping from the paper's
parameters, finite differences against the symbolic Jacobian, no NaN at the centre or ground."""

import math

import numpy as np
import pytest

from windshear.symbolic import oseguera_bowles, vicroy
from windshear.symbolic.microburst_models import MATCHES, MicroburstModel, model_function

MICROBURST = [2.0, 2.0, 2000.0, -1500.0, 0.0]
MODELS = [MicroburstModel(name, match) for name in ("oseguera-bowles", "vicroy")
          for match in MATCHES]
RNG_POINTS = np.random.default_rng(7).uniform([-4000.0, -1500.0, 1.0], [1000.0, 1500.0, 600.0],
                                              (40, 3))


def evaluate(model, x, y, h, microburst=MICROBURST):
    w, j = model_function(model)([x, y, -h], microburst)
    return np.array(w).ravel(), np.array(j)


def test_published_oseguera_bowles_shape_constants():
    # TM-100632: peak outflow at r/R = 1.1212 and z_m/z* = 0.22, u_max = 0.2357 lambda R with
    # z*/eps = 12.5; ours are derived from the model's equations (the report rounds)
    assert oseguera_bowles.PEAK_RADIUS_RATIO == pytest.approx(1.1212, abs=5e-4)
    assert oseguera_bowles.PEAK_HEIGHT_RATIO == pytest.approx(0.22, abs=5e-3)
    assert oseguera_bowles.PEAK_OUTFLOW_COEFFICIENT == pytest.approx(0.2357, abs=1e-4)
    x = oseguera_bowles.PEAK_RADIUS_RATIO
    assert 2 * x * x * math.exp(-x * x) == pytest.approx(1 - math.exp(-x * x), abs=1e-14)


def test_vicroy_height_profile_peaks_at_z_m():
    assert vicroy.PEAK_HEIGHT_RATIO == pytest.approx(1.0, abs=1e-3)
    t = np.linspace(0.5, 1.5, 100001)
    profile = np.exp(vicroy.C1 * t) - np.exp(vicroy.C2 * t)
    assert t[np.argmax(profile)] == pytest.approx(vicroy.PEAK_HEIGHT_RATIO, abs=2e-5)


@pytest.mark.parametrize("model", MODELS, ids=lambda m: f"{m.name}-{m.match}")
@pytest.mark.parametrize("microburst", [MICROBURST, [3.1, 0.7, 1200.0, -900.0, 250.0]])
def test_divergence_is_zero(model, microburst):
    # mass conservation of an incompressible field: the trace of the Jacobian
    for x, y, h in RNG_POINTS:
        _, j = evaluate(model, x, y, h, microburst)
        assert abs(np.trace(j)) <= 1e-12 * np.abs(j).max() + 1e-15


def test_the_paper_field_is_not_mass_conserving():
    # the reason only one intensity can be matched (docs/robustness.md): on the axis the
    # paper's outflow diverges at 2 W_r/r and its downdraft converges at 0.04 f_h; at the means
    # the convergence is 2.4 times the divergence
    _, j = evaluate(MicroburstModel(), -1500.0, 0.0, 100.0)
    horizontal = j[0, 0] + j[1, 1]
    vertical = j[2, 2]
    assert vertical == pytest.approx(-0.08, rel=1e-12)
    a = (1000.0 / 200.0) ** 2 + 10.0
    assert horizontal == pytest.approx(2 * 2.0 * 2000.0 / (200.0 * a * a), rel=1e-12)
    assert -vertical / horizontal == pytest.approx(2.45, abs=0.01)


@pytest.mark.parametrize("name", ["oseguera-bowles", "vicroy"])
def test_outflow_match_puts_the_paper_ring_outflow_at_the_peak(name):
    model = MicroburstModel(name, "outflow", peak_outflow_height_m=75.0)
    ring = 2.0 * (10.0 - 100.0 / 110.0)  # the paper's (17) at r = D/2 = 1000 m
    # Oseguera-Bowles peaks at z_m by construction of z*; Vicroy's profile at t = 0.99942
    z_peak = 75.0 if name == "oseguera-bowles" else 75.0 * vicroy.PEAK_HEIGHT_RATIO
    w, _ = evaluate(model, -2500.0, 0.0, z_peak)
    assert -w[0] == pytest.approx(ring, rel=1e-12)  # a headwind of that size
    # and it is the largest horizontal wind anywhere
    radii = np.linspace(200.0, 3000.0, 141)
    heights = np.linspace(5.0, 400.0, 80)
    largest = max(abs(evaluate(model, -1500.0 - r, 0.0, h)[0][0]) for r in radii for h in heights)
    assert largest <= ring * (1 + 1e-9)


def test_oseguera_bowles_hand_values_on_the_axis():
    # lambda = U / (0.23567 R), R = 1000 / 1.12091, z* = 75 / 0.21963, eps = z*/12.5
    ring = 2.0 * (10.0 - 100.0 / 110.0)
    radius = 1000.0 / 1.1209064227785341
    z_star = 75.0 / 0.21962857776593528
    eps = z_star / 12.5
    lam = ring / (0.23567448397046759 * radius)
    h = 100.0
    w_axis = -lam * (eps * (math.exp(-h / eps) - 1) - z_star * (math.exp(-h / z_star) - 1))
    w, _ = evaluate(MicroburstModel("oseguera-bowles", "outflow"), -1500.0, 0.0, h)
    np.testing.assert_allclose(w[:2], 0.0, atol=1e-14)
    assert -w[2] == pytest.approx(w_axis, rel=1e-9)
    assert w[2] > 0.0  # a downdraft (NED down positive)


def test_vicroy_hand_values_on_the_axis_and_ring():
    # u(r = R, t) = (lambda R / 2) (e^{c1 t} - e^{c2 t}) e^{1/4}, w(0, z) = -lambda H(z) e^{1/2}
    model = MicroburstModel("vicroy", "downdraft", peak_outflow_height_m=75.0,
                            downdraft_reference_height_m=100.0)
    c1, c2, zm = -0.15, -3.2175, 75.0
    big_h = lambda z: (zm / c1) * (math.exp(c1 * z / zm) - 1) - (zm / c2) * (math.exp(c2 * z / zm) - 1)  # noqa: E731
    lam = 0.04 * 2.0 * 100.0 / (big_h(100.0) * math.exp(0.5))
    w, _ = evaluate(model, -1500.0, 0.0, 100.0)
    assert w[2] == pytest.approx(0.04 * 2.0 * 100.0, rel=1e-12)  # the paper's 8 m/s matched
    w, _ = evaluate(model, -1500.0, 0.0, 40.0)
    assert w[2] == pytest.approx(lam * big_h(40.0) * math.exp(0.5), rel=1e-12)
    w, _ = evaluate(model, -500.0, 0.0, 30.0)
    t = 30.0 / zm
    assert w[0] == pytest.approx(lam * 1000.0 / 2 * (math.exp(c1 * t) - math.exp(c2 * t))
                                 * math.exp(0.25), rel=1e-12)


@pytest.mark.parametrize("name", ["oseguera-bowles", "vicroy"])
def test_downdraft_match_gives_the_paper_axis_downdraft(name):
    for h_ref in (50.0, 100.0, 300.0):
        model = MicroburstModel(name, "downdraft", downdraft_reference_height_m=h_ref)
        for f_h in (0.5, 2.0, 4.0):
            w, _ = evaluate(model, -1500.0, 0.0, h_ref, [2.0, f_h, 2000.0, -1500.0, 0.0])
            assert w[2] == pytest.approx(0.04 * f_h * h_ref, rel=1e-12)


@pytest.mark.parametrize("model", MODELS, ids=lambda m: f"{m.name}-{m.match}")
def test_no_nan_at_the_centre_or_on_the_ground(model):
    for x, y, h in [(-1500.0, 0.0, 0.0), (-1500.0, 0.0, 100.0), (-1500.0, 1e-9, 50.0),
                    (-1500.0 + 1e-7, 0.0, 1e-12), (-800.0, 300.0, 0.0)]:
        w, j = evaluate(model, x, y, h)
        assert np.all(np.isfinite(w)) and np.all(np.isfinite(j))
        if h == 0.0:
            assert w[2] == 0.0
    # near the axis the Taylor branch and the exact branch agree
    w_in, j_in = evaluate(model, -1500.0 + 1.0, 0.0, 60.0)
    w_out, j_out = evaluate(model, -1500.0 + 12.0, 0.0, 60.0)
    assert w_out[0] / 12.0 == pytest.approx(w_in[0] / 1.0, rel=1e-3)


@pytest.mark.parametrize("model", MODELS, ids=lambda m: f"{m.name}-{m.match}")
def test_jacobian_against_central_differences(model):
    f = model_function(model)
    for x, y, h in RNG_POINTS[:12]:
        position = np.array([x, y, -h])
        _, j = f(position, MICROBURST)
        numeric = np.zeros((3, 3))
        for k in range(3):
            step = np.zeros(3)
            step[k] = 1e-3
            plus, _ = f(position + step, MICROBURST)
            minus, _ = f(position - step, MICROBURST)
            numeric[:, k] = (np.array(plus) - np.array(minus)).ravel() / 2e-3
        np.testing.assert_allclose(np.array(j), numeric, rtol=1e-6, atol=1e-9)


@pytest.mark.parametrize("model", MODELS, ids=lambda m: f"{m.name}-{m.match}")
def test_axisymmetric(model):
    for angle in (0.3, 1.9, 4.0):
        r, h = 900.0, 70.0
        w, _ = evaluate(model, -1500.0 + r * math.cos(angle), r * math.sin(angle), h)
        w0, _ = evaluate(model, -1500.0 + r, 0.0, h)
        np.testing.assert_allclose(w[:2], w0[0] * np.array([math.cos(angle), math.sin(angle)]),
                                   rtol=1e-12, atol=1e-12)
        assert w[2] == pytest.approx(w0[2], rel=1e-12)


def test_bad_model_names_and_heights_are_refused():
    with pytest.raises(ValueError, match="allowed: paper, oseguera-bowles, vicroy"):
        MicroburstModel("dryden")
    with pytest.raises(ValueError, match="match"):
        MicroburstModel("vicroy", "both")
    with pytest.raises(ValueError, match="peak_outflow_height_m"):
        MicroburstModel("vicroy", peak_outflow_height_m=5.0)
