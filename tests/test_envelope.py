"""The validity envelope: its bounds, and a real run that leaves it is a lost aircraft."""

import math

import numpy as np
import pytest

from windshear.guidance.simulate import simulate
from windshear.symbolic.envelope import Envelope, beyond_aerodynamic_data_rad

INSIDE = dict(phi_rad=0.1, theta_rad=0.2, alpha_rad=0.1, beta_rad=0.0, airspeed_m_s=70.0,
              mach=0.2)


@pytest.mark.parametrize("name, value", [
    ("theta_rad", math.radians(86.0)), ("theta_rad", -math.radians(86.0)),
    ("phi_rad", math.radians(91.0)), ("alpha_rad", math.radians(95.0)),
    ("alpha_rad", -math.radians(95.0)), ("beta_rad", math.radians(50.0)),
    ("airspeed_m_s", 5.0), ("mach", 0.95),
])
def test_each_bound_is_checked(name, value):
    envelope = Envelope()
    assert not bool(envelope.outside(**INSIDE))
    assert bool(envelope.outside(**{**INSIDE, name: value}))


def test_deep_stall_is_inside_but_beyond_the_aerodynamic_data():
    assert not bool(Envelope().outside(**{**INSIDE, "alpha_rad": math.radians(30.0)}))
    assert beyond_aerodynamic_data_rad(math.radians(12.0), math.radians(18.0)) == \
        pytest.approx(math.radians(24.0))


def test_a_tumbling_escape_is_a_loss_of_control_frozen_where_it_left():
    # sample 194 of the paper study (seed 20070301): a strong outflow, f_r = 4, flips the
    # aircraft under pitch guidance (alpha reaches 174 deg)
    theta = (4.006709789541245, 0.24472024932547243, 1451.4276652789351, -928.9826982775662,
             -72.33621650483678)
    result = simulate("pitch", microburst=theta, pilot=None, history=True)
    assert result.summary["status"] == "ok"
    assert result.summary["outcome"] == "loss_of_control" and result.summary["loss_of_control"]
    history = result.history
    leaves = (np.abs(history["theta_rad"]) >= math.radians(85.0)) | \
        (np.abs(history["alpha_rad"]) >= math.pi / 2) | (np.abs(history["phi_rad"]) >= math.pi / 2)
    assert leaves.any()
    # frozen: after the step that left the envelope the state no longer changes
    first = int(np.argmax(leaves))
    assert np.all(history["h_m"][first + 1:] == history["h_m"][first + 1])
    assert np.all(np.isfinite(history["h_m"]))
    # the default encounter stays inside
    assert simulate("pitch").summary["outcome"] == "survived"
