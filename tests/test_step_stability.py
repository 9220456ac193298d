"""The fastest modes RK4 integrates stay inside its stability region at the default step."""

import math

import numpy as np
import pytest

from windshear.analyses.step_stability import (
    RK4_REAL_AXIS_LIMIT,
    fast_modes,
    fastest_modes_table,
    rk4_amplification,
)
from windshear.guidance.settings import GuidanceSettings


def test_rk4s_amplification_is_the_exponentials_taylor_polynomial():
    z = np.array([-0.1, -0.5 + 0.3j, 0.2j])
    taylor = sum(z**k / math.factorial(k) for k in range(5))
    assert np.allclose(rk4_amplification(z), taylor, rtol=1e-15, atol=1e-15)
    # its error is the first neglected term, z^5 / 120, to leading order
    assert np.all(np.abs(rk4_amplification(z) - np.exp(z)) <= 1.1 * np.abs(z) ** 5 / 120)
    assert rk4_amplification(RK4_REAL_AXIS_LIMIT).real == pytest.approx(1.0, abs=1e-12)
    assert abs(rk4_amplification(RK4_REAL_AXIS_LIMIT - 0.01)) > 1.0  # unstable beyond


def test_every_fast_mode_is_stable_and_accurate_at_the_default_step():
    rows = fast_modes()
    assert all(r["abs_R"] <= 1.0 + 1e-12 for r in rows)
    assert max(r["relative_error"] for r in rows) < 2e-4
    # the fastest is the shortest pilot's Pade pole, -2 / 0.05 s: z = -0.4, far from -2.785
    fastest = min(rows, key=lambda r: r["z"].real)
    assert fastest["eigenvalue_1_s"].real == pytest.approx(-40.0)
    # at the coarsest step any setting allows (0.1 s) it would leave the region
    coarse = fast_modes(GuidanceSettings(time_step_s=0.1))
    assert max(r["abs_R"] for r in coarse) > 1.0


def test_the_validation_page_has_the_computed_table():
    from pathlib import Path

    page = (Path(__file__).resolve().parents[1] / "docs" / "validation.md").read_text()
    assert fastest_modes_table() in page
