import math

import numpy as np
import pytest

from windshear.symbolic.airframe import (
    AirframeError,
    airframe_from_dict,
    default_airframe_path,
    load_airframe,
)

try:
    import tomllib
except ImportError:  # pragma: no cover
    import tomli as tomllib


def raw_default():
    with open(default_airframe_path(), "rb") as stream:
        return tomllib.load(stream)


def test_default_loads_in_si():
    a = load_airframe()
    assert a.mass_kg == pytest.approx(564032 * 0.45359237, rel=1e-6)
    assert a.wing_area_m2 == pytest.approx(5500 * 0.3048**2, rel=1e-5)
    assert a.elevator_max_rad == pytest.approx(math.radians(20.0))
    assert a.alpha_star_rad == pytest.approx(math.radians(12.0))


def test_stall_break_peaks_at_alpha_stall_with_the_sheet_values():
    a = load_airframe()
    assert a.lift_max == pytest.approx(2.37, abs=0.01)  # CL_max of the stall break, 2.37 (docs/model.md)
    assert a.stall_speed_m_s() == pytest.approx(58.0, abs=0.5)


def test_principal_x_axis_points_nose_down():
    a = load_airframe()
    tensor = np.array([[a.ixx_kg_m2, -a.ixz_kg_m2], [-a.ixz_kg_m2, a.izz_kg_m2]])
    values, vectors = np.linalg.eigh(tensor)
    axis = vectors[:, np.argmin(values)]
    axis = axis if axis[0] > 0 else -axis  # forward end; body z is down
    assert axis[1] > 0.0


@pytest.mark.parametrize("section, field", [("mass", "mass_kg"), ("geometry", "chord_m"),
                                            ("propulsion", "engine_time_constant_s")])
def test_missing_field_is_named(section, field):
    raw = raw_default()
    del raw[section][field]
    with pytest.raises(AirframeError, match=f"missing field '{field}'"):
        airframe_from_dict(raw)


def test_non_physical_fields_are_named():
    raw = raw_default()
    raw["mass"]["mass_kg"] = -1.0
    with pytest.raises(AirframeError, match=r"'mass_kg' must lie in \(0, 2e\+06\], got -1"):
        airframe_from_dict(raw)
    raw = raw_default()
    raw["aerodynamics"]["alpha_star_deg"] = 19.0
    with pytest.raises(AirframeError, match="alpha_star_deg"):
        airframe_from_dict(raw)
    raw = raw_default()
    raw["mass"]["izz_kg_m2"] = 1e9
    with pytest.raises(AirframeError, match="izz_kg_m2"):
        airframe_from_dict(raw)


def test_unknown_and_mistyped_fields():
    raw = raw_default()
    raw["mass"]["mass_lb"] = 5.0
    with pytest.raises(AirframeError, match="unknown field 'mass_lb'"):
        airframe_from_dict(raw)
    raw = raw_default()
    raw["geometry"]["span_m"] = "wide"
    with pytest.raises(AirframeError, match="'span_m' must be a number"):
        airframe_from_dict(raw)


def test_unreadable_file(tmp_path):
    with pytest.raises(AirframeError, match="cannot read"):
        load_airframe(tmp_path / "nope.toml")
    bad = tmp_path / "bad.toml"
    bad.write_text("[mass\n")
    with pytest.raises(AirframeError, match="not valid TOML"):
        load_airframe(bad)


def test_trimmed_stall_speed_is_an_equilibrium_of_the_full_model():
    import casadi as ca
    import numpy as np

    from windshear.symbolic.aircraft import Aircraft
    from windshear.symbolic.airframe import airframe_with_overrides
    from windshear.symbolic.kinematics import body_to_ned
    from windshear.symbolic.propulsion import thrust_limits_n
    from windshear.symbolic.stall_speed import trimmed_stall_speed_m_s

    # at sea-level density, out of ground effect (the state below sits at h = 0)
    a = airframe_with_overrides({"ground_effect_scale": 0.0})
    speed = trimmed_stall_speed_m_s(a)
    # the stabilizer and the trimming elevator take lift away: above the untrimmed CL_max speed
    assert a.stall_speed_m_s() < speed < 1.05 * a.stall_speed_m_s()
    alpha = a.alpha_stall_rad
    idle = float(ca.evalf(thrust_limits_n(a, speed / 340.294, 1.225)[0]))
    elevator = -(a.pitch_0 + a.pitch_flap + a.pitch_alpha * alpha + a.pitch_stabilizer
                 * a.stabilizer_rad + idle * a.thrust_line_below_cg_m
                 / (0.5 * 1.225 * speed**2 * a.wing_area_m2 * a.chord_m)) / a.pitch_elevator
    x = np.zeros(13)
    x[0], x[2], x[7], x[12] = speed * math.cos(alpha), speed * math.sin(alpha), alpha, idle
    u = np.array([elevator, 0.0, 0.0, 0.0])
    x_dot = np.array(ca.evalf(Aircraft(a).derivatives(ca.DM(x), ca.DM(u), ca.DM.zeros(3),
                                                      ca.DM.zeros(3, 3), saturate=False))).ravel()
    acceleration_ned = np.array(ca.evalf(body_to_ned(0.0, alpha, 0.0))) @ x_dot[0:3]
    assert abs(acceleration_ned[2]) < 1e-6 * 9.81  # level: lift + thrust sin(alpha) = weight
    assert abs(x_dot[4]) < 1e-9  # trimmed in pitch
    assert acceleration_ned[0] < 0.0  # at idle it decelerates: a stall, not a cruise


def test_ground_effect_factors_by_hand():
    import casadi as ca

    from windshear.symbolic.aerodynamics import data_lift_drag, ground_effect_factors
    from windshear.symbolic.airframe import airframe_with_overrides

    a = load_airframe()

    def factors(height_m, airframe=a):
        return tuple(float(ca.evalf(v)) for v in ground_effect_factors(airframe, height_m))

    # the data sheet's points: 8 ft and 24 ft, and halfway between 32 and 40 ft (linear)
    assert factors(8 * 0.3048) == pytest.approx((1.127, 0.515))
    assert factors(24 * 0.3048) == pytest.approx((1.046, 0.815))
    assert factors(36 * 0.3048) == pytest.approx(((1.025 + 1.019) / 2, (0.882 + 0.928) / 2))
    assert factors(30.0) == (1.0, 1.0)  # 98 ft: no ground effect
    # it acts on the alpha lift and the flap and alpha drag terms only
    alpha = math.radians(6.0)
    lift_free, drag_free = (float(ca.evalf(v)) for v in data_lift_drag(a, alpha))
    lift_low, drag_low = (float(ca.evalf(v)) for v in data_lift_drag(
        a, alpha, ground_effect_factors(a, 8 * 0.3048)))
    assert lift_low - lift_free == pytest.approx(0.127 * a.lift_alpha * alpha)
    assert drag_low - drag_free == pytest.approx(-0.485 * (a.drag_flap + a.drag_alpha * alpha))
    off = airframe_with_overrides({"ground_effect_scale": 0.0})
    assert factors(1.0, off) == (1.0, 1.0)
    with pytest.raises(AirframeError, match="ground_effect_scale"):
        airframe_with_overrides({"ground_effect_scale": 2.0})
    with pytest.raises(AirframeError, match="airframe.no_such_field"):
        airframe_with_overrides({"no_such_field": 1.0})
