"""The airframe's modes (symbolic/modes.py), the source's tabulated modes and their comparison."""

import math

import numpy as np
import pytest

from windshear.analyses.modal_comparison import (
    attribution_table,
    modal_attribution,
    modal_comparison,
    modes_table,
    with_source_inertia,
)
from windshear.base.units import STANDARD_GRAVITY_M_S2
from windshear.symbolic.aircraft import Aircraft
from windshear.symbolic.atmosphere import density_kg_m3
from windshear.symbolic.modal_reference import (
    ReferenceConditionError,
    reference_condition,
    reference_names,
)
from windshear.symbolic.modes import ModeError, airframe_modes, modes_from_blocks


@pytest.fixture(scope="module")
def fc1():
    return modal_comparison("b747-fc1")


@pytest.mark.parametrize("name", reference_names())
def test_the_sources_derivatives_give_the_modes_it_tabulates(name):
    # Tables IX-4/IX-8 (derivatives) against IX-5/IX-9 (modes): two independent tables of the
    # report, so this checks the transcription and our reading of its equations
    condition = reference_condition(name)
    computed = modes_from_blocks(condition.longitudinal, condition.lateral)
    tabulated = condition.modes
    pairs = [(computed.short_period.omega_rad_s, tabulated.short_period.omega_rad_s),
             (computed.short_period.zeta, tabulated.short_period.zeta),
             (computed.phugoid.omega_rad_s, tabulated.phugoid.omega_rad_s),
             (computed.dutch_roll.omega_rad_s, tabulated.dutch_roll.omega_rad_s),
             (computed.dutch_roll.zeta, tabulated.dutch_roll.zeta),
             (computed.roll_1_s, tabulated.roll_1_s), (computed.spiral_1_s, tabulated.spiral_1_s)]
    for ours, printed in pairs:
        assert ours == pytest.approx(printed, rel=0.015)
    # the phugoid's damping is a small difference of large terms (ill-conditioned)
    assert computed.phugoid.zeta == pytest.approx(tabulated.phugoid.zeta, rel=0.10)


def _pair_block(first: complex, second) -> np.ndarray:
    """A real 4x4 block with the eigenvalues first, conj(first) and second (a pair or two reals)."""
    def rotation(value):
        return np.array([[value.real, value.imag], [-value.imag, value.real]])

    lower = rotation(second) if isinstance(second, complex) else np.diag(second)
    block = np.zeros((4, 4))
    block[:2, :2], block[2:, 2:] = rotation(first), lower
    q = np.linalg.qr(np.arange(16.0).reshape(4, 4) + np.eye(4) * 7)[0]
    return q @ block @ q.T


def test_the_eigenvalues_are_named_by_the_pattern_of_the_modes():
    short, phugoid, dutch = -0.4 + 0.6j, -0.005 + 0.15j, -0.07 + 0.55j
    modes = modes_from_blocks(_pair_block(short, phugoid), _pair_block(dutch, (-0.6, -0.01)))
    assert modes.short_period.omega_rad_s == pytest.approx(abs(short))
    assert modes.short_period.zeta == pytest.approx(0.4 / abs(short))
    assert modes.phugoid.omega_rad_s == pytest.approx(abs(phugoid))
    assert modes.dutch_roll.zeta == pytest.approx(0.07 / abs(dutch))
    assert (modes.roll_1_s, modes.spiral_1_s) == pytest.approx((0.6, 0.01))
    assert modes.short_period.period_s == pytest.approx(2 * math.pi / 0.6)
    split = modes_from_blocks(_pair_block(short, (-0.02, 0.003)), _pair_block(dutch, (-0.6, 0.01)))
    assert split.phugoid is None and split.phugoid_roots_1_s == pytest.approx((-0.003, 0.02))
    assert split.spiral_1_s == pytest.approx(-0.01)  # a divergent spiral is negative
    with pytest.raises(ModeError, match="Dutch roll"):
        modes_from_blocks(_pair_block(short, phugoid), _pair_block(dutch, -0.2 + 0.1j))


def test_the_jacobian_has_the_small_perturbation_equations_kinematics(fc1):
    # the gravity and kinematic terms every textbook's body-axis linear model has, from our trim
    lon, lat = fc1["blocks"]["ours"]
    alpha = math.radians(fc1["trim"]["alpha_deg"])
    g = STANDARD_GRAVITY_M_S2
    assert lon[0, 3] == pytest.approx(-g * math.cos(alpha))
    assert lon[1, 3] == pytest.approx(-g * math.sin(alpha)) and lon[3].tolist() == [0, 0, 1, 0]
    assert lat[0, 3] == pytest.approx(g * math.cos(alpha))
    assert lat[3].tolist() == pytest.approx([0, 1, math.tan(alpha), 0])


def test_the_pitch_rate_terms_are_the_textbook_derivatives(fc1):
    # by hand: M_q = rho V S c^2 Cm_q / (4 Iyy); the pitch rate's lift CL_q q c / (2 V) leans
    # forward by alpha in body axes, so du/dt gets -W0 + (qbar S / m) CL_q c / (2 V) sin(alpha)
    a = Aircraft().airframe
    speed = fc1["trim"]["airspeed_m_s"]
    alpha = math.radians(fc1["trim"]["alpha_deg"])
    rho = float(density_kg_m3(0.0))
    lon = fc1["blocks"]["ours"][0]
    m_q = rho * speed * a.wing_area_m2 * a.chord_m**2 * a.pitch_pitch_rate / (4 * a.iyy_kg_m2)
    assert lon[2, 2] == pytest.approx(m_q, rel=1e-9)
    x_q = 0.5 * rho * speed**2 * a.wing_area_m2 / a.mass_kg * a.lift_pitch_rate * a.chord_m \
        / (2 * speed) * math.sin(alpha)
    assert lon[0, 2] == pytest.approx(-speed * math.sin(alpha) + x_q, rel=1e-9)


def test_the_747s_modes_are_bounded_against_cr2144(fc1):
    rows = {(r["mode"], r["quantity"]): r["relative_difference"] for r in fc1["rows"]}
    # longitudinal: the same equations and near the source's derivatives (docs/model.md)
    for key in [("short period", "omega_rad_s"), ("short period", "zeta"),
                ("phugoid", "omega_rad_s")]:
        assert abs(rows[key]) < 0.08, key
    assert abs(rows[("phugoid", "zeta")]) < 0.40
    # lateral: the rolling and yawing derivatives of [H] are not the report's; every mode is
    # stable, of the right kind and within these bounds of the source
    for key, bound in [(("Dutch roll", "omega_rad_s"), 0.30), (("Dutch roll", "zeta"), 0.60),
                       (("roll subsidence", "inverse_time_constant_1_s"), 0.55)]:
        assert abs(rows[key]) < bound, key
    assert 0.0 < fc1["ours"].spiral_1_s < fc1["source"].spiral_1_s


def test_the_lateral_difference_is_the_moment_derivatives(fc1):
    """Swapping our rolling-moment row into the source's model takes its roll subsidence most of
    the way to ours; the kinematics and the side force move it by under 2 %."""
    rows = {a["swapped"]: a["modes"] for a in modal_attribution(fc1)}
    source, ours = fc1["source"].roll_1_s, fc1["ours"].roll_1_s
    assert rows["rolling moment L'"].roll_1_s == pytest.approx(ours, rel=0.2)
    assert rows["side force Y"].roll_1_s == pytest.approx(source, rel=0.02)
    # the yawing-moment row takes the Dutch roll's damping nearly to ours; the side force moves
    # only the damping by more than 2 % (docs/model.md)
    ours_dr, source_dr = fc1["ours"].dutch_roll, fc1["source"].dutch_roll
    assert rows["yawing moment N'"].dutch_roll.zeta == pytest.approx(ours_dr.zeta, rel=0.05)
    side = rows["side force Y"]
    assert side.dutch_roll.zeta > 1.15 * source_dr.zeta
    assert side.dutch_roll.omega_rad_s == pytest.approx(source_dr.omega_rad_s, rel=0.02)
    assert side.spiral_1_s == pytest.approx(fc1["source"].spiral_1_s, rel=0.02)
    every = rows["every row (our linearised model)"]
    assert every.dutch_roll.omega_rad_s == pytest.approx(fc1["ours"].dutch_roll.omega_rad_s)


def test_the_model_page_shows_the_computed_tables(fc1):
    from pathlib import Path

    page = (Path(__file__).parent.parent / "docs" / "model.md").read_text()
    assert modes_table(fc1) in page
    assert attribution_table(fc1, with_source_inertia()) in page


def test_a_bad_reference_is_refused_with_the_allowed_names():
    with pytest.raises(ReferenceConditionError, match="b747-fc1"):
        reference_condition("b747-fc9")


def test_modes_at_the_studys_approach_are_those_of_its_trim():
    modes, trim, _ = airframe_modes(None, 75.0, math.radians(-3.0), 0.0)
    assert trim.airspeed_m_s == pytest.approx(75.0)
    assert 0.5 < modes.short_period.zeta < 0.7 and modes.roll_1_s > 0.0


def test_the_command_prints_the_modes_beside_the_sources(capsys):
    import json

    from windshear.cli.main import main

    assert main(["airframe", "modes", "--json"]) == 0
    payload = json.loads(capsys.readouterr().out)
    assert payload["reference"]["name"] == "b747-fc1"
    assert payload["source_modes"]["short_period"]["omega_rad_s"] == 0.771
    assert payload["trim"]["airspeed_m_s"] == pytest.approx(221 * 0.3048)
    assert main(["airframe", "modes", "--reference", "none", "--speed", "75", "--gamma", "-3"]) == 0
    assert "short_period" in capsys.readouterr().out
    assert main(["airframe", "modes", "--gamma", "30"]) == 2
    assert "--gamma" in capsys.readouterr().err


def test_given_the_reports_lateral_airframe_our_model_flies_its_lateral_modes():
    """The lateral equations checked against the report: with its rolling and yawing derivatives
    and inertia (un-primed and normalised, modal_reference.lateral_overrides), our nonlinear
    model's Dutch roll, roll subsidence and spiral are the report's; the Dutch roll's damping
    keeps the side-force difference (our CY_beta and the drag's share of it)."""
    from windshear.symbolic.airframe import airframe_with_overrides, default_airframe
    from windshear.symbolic.modal_reference import lateral_overrides

    changed = airframe_with_overrides(lateral_overrides("b747-fc1", default_airframe()))
    result = modal_comparison("b747-fc1", Aircraft(changed))
    ours, source = result["ours"], result["source"]
    assert ours.dutch_roll.omega_rad_s == pytest.approx(source.dutch_roll.omega_rad_s, rel=0.02)
    assert ours.roll_1_s == pytest.approx(source.roll_1_s, rel=0.03)
    assert ours.spiral_1_s == pytest.approx(source.spiral_1_s, rel=0.05)
    swapped = {a["swapped"]: a["modes"] for a in modal_attribution(result)}
    assert ours.dutch_roll.zeta == pytest.approx(swapped["side force Y"].dutch_roll.zeta, rel=0.05)


def test_the_lateral_example_flies_the_reports_lateral_airframe():
    from pathlib import Path

    from windshear.study.config import load_config
    from windshear.symbolic.airframe import default_airframe
    from windshear.symbolic.modal_reference import lateral_overrides

    root = Path(__file__).parent.parent
    example = load_config(root / "examples" / "lateral_derivatives.toml")
    paper = load_config(root / "examples" / "paper.toml")
    assert (example.cases(), example.samples, example.seed, example.settings) == \
        (paper.cases(), paper.samples, paper.seed, paper.settings)
    written = example.raw["robustness"]["variants"]["cr2144_lateral"]["airframe"]
    assert written == pytest.approx(lateral_overrides("b747-fc1", default_airframe()), rel=1e-5)


def test_the_model_page_shows_the_lateral_check():
    from pathlib import Path

    from windshear.symbolic.airframe import airframe_with_overrides, default_airframe
    from windshear.symbolic.modal_reference import lateral_overrides

    changed = airframe_with_overrides(lateral_overrides("b747-fc1", default_airframe()))
    page = (Path(__file__).parent.parent / "docs" / "model.md").read_text()
    assert modes_table(modal_comparison("b747-fc1", Aircraft(changed))) in page
