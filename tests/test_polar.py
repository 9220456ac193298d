"""The post-stall aerodynamics: the data to the stall, bounded and smooth beyond, flat plate at 90."""

import math

import casadi as ca
import numpy as np
import pytest

from windshear.cli.main import main
from windshear.symbolic.aerodynamics import data_lift_drag, viterna_lift_drag, wing_lift_drag
from windshear.symbolic.airframe import airframe_record, airframe_with_overrides, load_airframe
from windshear.symbolic.polar import polar_table

AIRFRAME = load_airframe()


def _wing(alpha_deg, airframe=AIRFRAME):
    alpha = ca.SX.sym("a")
    lift, drag = wing_lift_drag(airframe, alpha)
    data_lift, data_drag = data_lift_drag(airframe, alpha)
    f = ca.Function("f", [alpha], [lift, drag, data_lift, data_drag,
                                   ca.jacobian(lift, alpha), ca.jacobian(drag, alpha)])
    return [np.array(v).ravel() for v in f.map(len(alpha_deg))(np.radians(alpha_deg)[None, :])]


def test_the_data_sheet_holds_up_to_the_stall():
    alpha = np.linspace(-18.0, 18.0, 73)
    lift, drag, data_lift, data_drag, _, _ = _wing(alpha)
    np.testing.assert_allclose(lift, data_lift, atol=1e-12)
    np.testing.assert_allclose(drag, data_drag, atol=1e-12)
    # the tabulated 747 data (CL0 + flap + CL_alpha alpha) at 5 deg, by hand
    assert lift[np.argmin(abs(alpha - 5))] == pytest.approx(0.18 + 0.78 + 5.4 * math.radians(5))


def test_bounded_past_the_stall_and_flat_plate_at_90_deg():
    alpha = np.linspace(-89.0, 90.0, 1791)
    lift, drag, *_ = _wing(alpha)
    assert lift.max() == pytest.approx(AIRFRAME.lift_max, abs=1e-9)  # the peak is the data's
    assert lift.min() > -1.0 and drag.min() > 0.0  # no negative drag anywhere
    assert drag.max() < 1.1 * AIRFRAME.flat_plate_drag
    # at 90 deg a flat plate has no lift and its full normal-force drag (Viterna's B2 cos a -> 0)
    assert lift[-1] == pytest.approx(0.0, abs=1e-12)
    assert drag[-1] == pytest.approx(AIRFRAME.flat_plate_drag, abs=1e-12)
    # Viterna-Corrigan's CD_max = 1.11 + 0.018 AR for the 747's aspect ratio b^2 / S
    aspect = AIRFRAME.span_m**2 / AIRFRAME.wing_area_m2
    assert AIRFRAME.flat_plate_drag == pytest.approx(1.11 + 0.018 * aspect, abs=5e-4)


def test_a_lift_drop_lowers_only_the_post_stall_lift():
    dropped = airframe_with_overrides({"post_stall_lift_drop": 0.25, "post_stall_blend_deg": 2.0})
    alpha = np.array([5.0, 15.0, 18.0, 20.0, 30.0, 60.0, -20.0])
    lift, drag, data_lift, data_drag, *_ = _wing(alpha, dropped)
    np.testing.assert_allclose(lift[:3], data_lift[:3], atol=1e-12)  # the data up to the stall
    np.testing.assert_allclose(drag[:3], data_drag[:3], atol=1e-12)
    # past the blend: Viterna-Corrigan through (alpha_stall, 0.75 CL_max), the drag unchanged
    stall = dropped.alpha_stall_rad
    stall_lift, stall_drag = (float(v) for v in data_lift_drag(dropped, stall))
    for k, a in enumerate(np.radians(alpha[3:6]), start=3):
        v_lift, v_drag = (float(v) for v in viterna_lift_drag(
            a, stall, 0.75 * stall_lift, stall_drag, dropped.flat_plate_drag))
        assert lift[k] == pytest.approx(v_lift, rel=1e-12)
        assert drag[k] == pytest.approx(v_drag, rel=1e-12)
    assert lift[3] < 0.8 * dropped.lift_max  # a quarter of the lift lost within 2 deg
    neg_lift, neg_drag = (float(v) for v in data_lift_drag(dropped, -stall))
    v_lift, _ = viterna_lift_drag(math.radians(-20.0), -stall, 0.75 * neg_lift, neg_drag,
                                  dropped.flat_plate_drag)
    assert lift[6] == pytest.approx(float(v_lift), rel=1e-12)  # the negative stall alike


def test_the_airframe_record_holds_the_lift_drop_only_when_set():
    # at its default of 0 the field leaves the model and the record as before it existed
    assert airframe_record(airframe_with_overrides({"post_stall_lift_drop": 0.0})) == \
        airframe_record(AIRFRAME)
    assert airframe_record(airframe_with_overrides({"post_stall_lift_drop": 0.1})) != \
        airframe_record(AIRFRAME)


def test_lift_and_drag_are_c1_through_every_junction():
    # finite differences of the symbolic derivative across stall, blend end and the alpha = 0
    # drag corner: a jump in the derivative would show as a large difference
    step = 1e-6
    for junction_deg in (-24.0, -18.0, 12.0, 18.0, 24.0):
        a = np.array([junction_deg - 1e-4, junction_deg + 1e-4])
        *_, d_lift, d_drag = _wing(a)
        assert abs(d_lift[1] - d_lift[0]) < 1e-2 and abs(d_drag[1] - d_drag[0]) < 1e-2, junction_deg
    alpha = np.radians(np.array([20.0, 30.0, 60.0]))
    lift_plus, drag_plus, *_ = _wing(np.degrees(alpha + step))
    lift_minus, drag_minus, *_ = _wing(np.degrees(alpha - step))
    *_, d_lift, d_drag = _wing(np.degrees(alpha))
    np.testing.assert_allclose((lift_plus - lift_minus) / (2 * step), d_lift, rtol=1e-5)
    np.testing.assert_allclose((drag_plus - drag_minus) / (2 * step), d_drag, rtol=1e-5)


def test_polar_command_prints_a_bounded_polar(capsys, tmp_path):
    import json

    assert main(["airframe", "polar", "--json", "--plot", str(tmp_path / "polar.png")]) == 0
    payload = json.loads(capsys.readouterr().out)
    assert payload["alpha_deg"][0] == -10.0 and payload["alpha_deg"][-1] == 90.0
    assert max(payload["CL"]) < 2.4 and min(payload["CD"]) > 0.0
    assert (tmp_path / "polar.png").stat().st_size > 10_000
    table = polar_table(AIRFRAME, [5.0])
    assert table["CL"][0] == pytest.approx(payload["CL"][15])
    with pytest.raises(SystemExit) as exit_info:  # argparse refuses the format before any work
        main(["airframe", "polar", "--plot", str(tmp_path / "p.nope")])
    assert exit_info.value.code == 2 and "p.nope" in capsys.readouterr().err


def test_polar_rejects_a_bad_range(capsys):
    assert main(["airframe", "polar", "--from", "50", "--to", "20"]) == 2
    assert "--to" in capsys.readouterr().err
