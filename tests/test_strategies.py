"""Mode logic of the three strategies (Fig. 3), one transition at a time."""

import casadi as ca
import pytest

from windshear.guidance.strategies import Strategy, next_mode

QUIET = dict(escaped=1, just_escaped=0, below_h_c=0, reached=0, shear_exited=0, stall_now=0,
             stall_falling=0, below_band=0)


def step(strategy, mode, **flags):
    values = {**QUIET, **flags}
    return float(ca.evalf(next_mode(mode, values["escaped"], values["just_escaped"],
                                    float(strategy == Strategy.DIVE),
                                    float(strategy == Strategy.ALTITUDE), values["below_h_c"],
                                    values["reached"], values["shear_exited"], values["stall_now"],
                                    values["stall_falling"], values["below_band"])))


@pytest.mark.parametrize("strategy", list(Strategy))
def test_alarm_starts_mode_1_and_approach_stays_0(strategy):
    assert step(strategy, 0.0, escaped=1, just_escaped=1) == 1.0
    assert step(strategy, 0.0, escaped=0) == 0.0


def test_dive_climbs_once_below_h_c():
    assert step(Strategy.DIVE, 1.0) == 1.0
    assert step(Strategy.DIVE, 1.0, below_h_c=1) == 2.0
    assert step(Strategy.PITCH, 1.0, below_h_c=1, reached=1, shear_exited=1) == 1.0


def test_altitude_guidance_rate_hold_climb():
    assert step(Strategy.ALTITUDE, 1.0, reached=1) == 2.0
    assert step(Strategy.ALTITUDE, 1.0, reached=1, stall_now=1) == 1.0   # waits for stall recovery
    assert step(Strategy.ALTITUDE, 2.0, stall_falling=1, below_band=1) == 1.0
    assert step(Strategy.ALTITUDE, 2.0, stall_falling=1) == 2.0
    assert step(Strategy.ALTITUDE, 1.0, shear_exited=1) == 3.0
    assert step(Strategy.ALTITUDE, 2.0, shear_exited=1) == 3.0
    assert step(Strategy.ALTITUDE, 3.0, reached=1, below_band=1, stall_falling=1) == 3.0
