"""The CR-2144 airliners (issue 34): each field of cv880m.toml and c5a.toml that the report gives
is recomputed from the report's own tables (cr2144_*.toml), and each assumption follows the rule
the files state; our nonlinear model flies the report's modes at the report's condition."""

import math

import numpy as np
import pytest

from windshear.analyses.modal_comparison import modal_attribution, modal_comparison
from windshear.base.units import FOOT_M, POUND_FORCE_N, SLUG_FT2_KG_M2, STANDARD_GRAVITY_M_S2
from windshear.cli.common import airframe_file
from windshear.symbolic.aircraft import Aircraft
from windshear.symbolic.airframe import (
    PACKAGED_AIRFRAMES,
    airframe_path,
    airframe_with_overrides,
    default_airframe,
    load_airframe,
)
from windshear.symbolic.modal_reference import _read
from windshear.symbolic.trim import trim_glide_path

AIRLINERS = ("cv880m", "c5a")


def _report(name: str) -> dict:
    return _read(f"cr2144_{name}.toml")["conditions"]["fc1"]


def _converted(name: str) -> dict:
    """The coefficients of the report's condition 1, from its dimensional derivatives (the
    conversions the airframe files' comments name)."""
    data = _report(name)
    airframe = load_airframe(name)
    q_s = data["dynamic_pressure_psf"] * airframe.wing_area_m2 / FOOT_M**2  # lbf
    b, c = airframe.span_m / FOOT_M, airframe.chord_m / FOOT_M
    mass_slug = data["weight_lb"] / (STANDARD_GRAVITY_M_S2 / FOOT_M)
    u = data["airspeed_ft_s"]
    ix, iy, iz, ixz = (data[f"{k}_slug_ft2"] for k in ("ixx", "iyy", "izz", "ixz"))
    lon, lat = data["longitudinal"], data["lateral"]
    g = 1.0 - ixz**2 / (ix * iz)
    unprimed = {key: np.linalg.solve([[1.0, ixz / ix], [ixz / iz, 1.0]],
                                     np.array([lat[f"l_{key}"], lat[f"n_{key}"]]) * g)
                for key in ("beta", "p", "r")}
    return {
        "pitch_alpha": lon["m_w"] * u * iy / (q_s * c),
        "pitch_pitch_rate": lon["m_q"] * 2 * u * iy / (q_s * c * c),
        "lift_pitch_rate": -lon["z_q"] * 2 * u * mass_slug / (q_s * c),
        "side_beta": lat["y_v"] * u * mass_slug / q_s,
        "roll_beta": unprimed["beta"][0] * ix / (q_s * b),
        "yaw_beta": unprimed["beta"][1] * iz / (q_s * b),
        "roll_roll_rate": unprimed["p"][0] * ix * 2 * u / (q_s * b * b),
        "yaw_roll_rate": unprimed["p"][1] * iz * 2 * u / (q_s * b * b),
        "roll_yaw_rate": unprimed["r"][0] * ix * 2 * u / (q_s * b * b),
        "yaw_yaw_rate": unprimed["r"][1] * iz * 2 * u / (q_s * b * b),
    }


def test_the_packaged_airframes_load_by_name_as_by_path():
    assert set(AIRLINERS) | {"b747"} == set(PACKAGED_AIRFRAMES)
    assert load_airframe("b747") == default_airframe()
    for name in AIRLINERS:
        assert load_airframe(name) == load_airframe(airframe_path(name))
        assert airframe_file(name) == name
    packaged = str(airframe_path("cv880m"))
    assert airframe_file(packaged) == packaged  # a path is a path


@pytest.mark.parametrize("name", AIRLINERS)
def test_mass_and_inertia_are_the_reports(name):
    data, airframe = _report(name), load_airframe(name)
    assert airframe.mass_kg * STANDARD_GRAVITY_M_S2 == pytest.approx(
        data["weight_lb"] * POUND_FORCE_N, rel=1e-5)
    for axis in ("ixx", "iyy", "izz", "ixz"):
        assert getattr(airframe, f"{axis}_kg_m2") == pytest.approx(
            data[f"{axis}_slug_ft2"] * SLUG_FT2_KG_M2, rel=1e-5, abs=1e-6)


@pytest.mark.parametrize("name", AIRLINERS)
def test_every_converted_coefficient_is_the_reports_dimensional_derivative(name):
    airframe = load_airframe(name)
    for field, value in _converted(name).items():
        assert getattr(airframe, field) == pytest.approx(value, rel=2e-3, abs=1e-4), field


@pytest.mark.parametrize("name", AIRLINERS)
def test_the_report_condition_trims_at_its_alpha_with_the_elevator_at_zero(name):
    """The rule for Cm_0 (pitch_0): the report's condition, level in free air, trims at zero
    elevator; and our lift and drag give the report's angle of attack there."""
    data = _report(name)
    aircraft = Aircraft(airframe_with_overrides({"ground_effect_scale": 0.0}, name))
    trim = trim_glide_path(aircraft, data["airspeed_ft_s"] * FOOT_M, 0.0)
    assert math.degrees(trim.alpha_rad) == pytest.approx(data["alpha_deg"], abs=0.15)
    assert abs(math.degrees(trim.elevator_rad)) < 0.2


@pytest.mark.parametrize("name", AIRLINERS)
def test_the_stall_makes_the_reports_speed_the_approach_at_1_3_stall_speeds(name):
    data, airframe = _report(name), load_airframe(name)
    assert data["airspeed_ft_s"] * FOOT_M / airframe.stall_speed_m_s() == pytest.approx(1.3,
                                                                                        abs=0.01)
    # the 747's 6 deg quadratic break
    assert math.degrees(airframe.alpha_stall_rad - airframe.alpha_star_rad) == pytest.approx(6.0)


@pytest.mark.parametrize("name", AIRLINERS)
def test_unknowns_take_the_747s_values_scaled_where_they_have_a_dimension(name):
    airframe, b747 = load_airframe(name), default_airframe()
    span = airframe.span_m / b747.span_m
    assert np.allclose(airframe.ground_effect_height_ft,
                       np.asarray(b747.ground_effect_height_ft) * span, atol=0.051)
    assert airframe.ground_effect_lift == b747.ground_effect_lift
    assert airframe.thrust_line_below_cg_m / airframe.chord_m == pytest.approx(
        b747.thrust_line_below_cg_m / b747.chord_m, rel=1e-3)
    assert airframe.lift_flap / (airframe.lift_0 + airframe.lift_flap) == pytest.approx(
        b747.lift_flap / (b747.lift_0 + b747.lift_flap), rel=1e-3)
    assert airframe.drag_flap / (airframe.drag_0 + airframe.drag_flap) == pytest.approx(
        b747.drag_flap / (b747.drag_0 + b747.drag_flap), rel=2e-3)
    for field in ("engine_time_constant_s", "max_thrust_fraction", "idle_thrust_fraction",
                  "elevator_max_rad", "post_stall_blend_rad"):
        assert getattr(airframe, field) == getattr(b747, field), field


@pytest.mark.parametrize("name", AIRLINERS)
def test_our_modes_at_the_reports_condition_are_the_reports_but_the_pitch_damping(name):
    """Every mode within 2.5 % of the report's frequency or time constant; the short period's
    and the phugoid's damping lower, and the row swap says why: the pitching-moment row (no
    alpha-dot derivatives in our model) alone takes the source's short-period damping most of
    the way to ours."""
    comparison = modal_comparison(f"{name}-fc1", Aircraft(load_airframe(name)))
    rows = {(r["mode"], r["quantity"]): r["relative_difference"] for r in comparison["rows"]}
    for (mode, quantity), difference in rows.items():
        if quantity != "zeta":
            assert abs(difference) < 0.025, (mode, quantity)
    assert -0.2 < rows[("short period", "zeta")] < -0.05
    swaps = {row["swapped"]: row["modes"] for row in modal_attribution(comparison)}
    source = swaps["nothing (the source's linear model)"]
    ours = comparison["ours"]
    pitch_row, side_row = swaps["pitching moment M"], swaps["side force Y"]
    assert abs(pitch_row.short_period.zeta - ours.short_period.zeta) < 0.05 * abs(
        source.short_period.zeta - ours.short_period.zeta)
    assert abs(pitch_row.phugoid.zeta - ours.phugoid.zeta) < 0.2 * abs(
        source.phugoid.zeta - ours.phugoid.zeta)
    assert abs(side_row.dutch_roll.zeta - ours.dutch_roll.zeta) < 0.2 * abs(
        source.dutch_roll.zeta - ours.dutch_roll.zeta)


def test_the_airliners_page_shows_todays_model():
    """docs/airliners.md's tables are rendered from today's airframes and model, and its
    comparisons are the numbers'."""
    from pathlib import Path

    from windshear.analyses.modal_comparison import attribution_table, modes_table
    from windshear.symbolic.airframe_characteristics import (
        airframe_characteristics,
        characteristics_table,
    )
    from windshear.symbolic.modal_reference import reference_condition

    page = (Path(__file__).resolve().parents[1] / "docs" / "airliners.md").read_text()
    rows = {"Boeing 747-100, landing (base)": (default_airframe(), 75.0),
            "Convair 880M, landing": (load_airframe("cv880m"),
                                      reference_condition("cv880m-fc1").airspeed_m_s),
            "Lockheed C-5A, power approach": (load_airframe("c5a"),
                                              reference_condition("c5a-fc1").airspeed_m_s)}
    assert characteristics_table(rows) in page
    largest, lateral, pitch_damping = 0.0, 0.0, []
    for name in AIRLINERS:
        comparison = modal_comparison(f"{name}-fc1", Aircraft(load_airframe(name)))
        assert modes_table(comparison) in page and attribution_table(comparison) in page
        largest = max([largest] + [abs(r["relative_difference"]) for r in comparison["rows"]
                                   if r["quantity"] != "zeta"])
        pitch_damping += [r["relative_difference"] for r in comparison["rows"]
                          if r["quantity"] == "zeta" and r["mode"] in ("short period", "phugoid")]
        lateral = max([lateral] + [abs(r["relative_difference"]) for r in comparison["rows"]
                                   if r["quantity"] != "zeta"
                                   and r["mode"] in ("Dutch roll", "roll subsidence", "spiral")])
    readme = (Path(__file__).resolve().parents[1] / "README.md").read_text()
    for text in (page, readme):
        assert "within 2.1 %" in text
    assert 0.020 < largest < 0.021
    assert f"match it (within {100 * lateral:.1f} %)" in " ".join(page.split())
    low, high = round(-100 * max(pitch_damping)), round(-100 * min(pitch_damping))
    assert f"pitch damping {low}-{high} % lower" in " ".join(readme.split())
    b747, cv, c5 = (airframe_characteristics(a, v) for a, v in rows.values())
    assert round(100 * cv["wing_loading_n_m2"] / b747["wing_loading_n_m2"]) == 61
    assert round(100 * (cv["static_thrust_to_weight"] / b747["static_thrust_to_weight"] - 1)) == 20
    assert round(100 * (1 - c5["static_thrust_to_weight"] / b747["static_thrust_to_weight"])) == 9
    margins = [-a.pitch_alpha / a.lift_alpha for a, _ in rows.values()]
    assert [round(m, 2) for m in margins] == [0.25, 0.08, 0.14]


def test_the_approach_trim_table_is_todays():
    from pathlib import Path

    from windshear.study.config import load_config, paper_study
    from windshear.symbolic.airframe_characteristics import approach_trim_table

    root = Path(__file__).resolve().parents[1]
    rows = {}
    airliners = root / "examples" / "airliners"
    for label, config in (("Boeing 747-100, landing (base)", paper_study()),
                          ("Convair 880M, landing", load_config(airliners / "cv880m.toml")),
                          ("Lockheed C-5A, power approach", load_config(airliners / "c5a.toml"))):
        rows[label] = (config.airframe, config.settings.approach_airspeed_m_s)
    table = approach_trim_table(rows, paper_study().settings.start_altitude_m)
    assert table in (root / "docs" / "airliners.md").read_text()


def _stored(*parts):
    import json
    from pathlib import Path

    return json.loads(Path(__file__).resolve().parents[1].joinpath("docs", "data", *parts)
                      .read_text())


def _pooled_crash(studies, strategy, h_c_m=None):
    cases = [c for seed in studies for c in seed["cases"] if c["strategy"] == strategy
             and c["pilot"] and (h_c_m is None or c["h_c_m"] == h_c_m)]
    return sum(c["crashes"] for c in cases) / sum(c["n"] for c in cases)


def test_the_airliner_verdicts_on_the_page_are_the_stored_conclusions():
    """docs/airliners.md's verdict tables and sentences come from the stored pooled
    conclusions and per-seed summaries of today's model."""
    from pathlib import Path

    from windshear.analyses.airliner_tables import (
        beyond_data_table,
        part_verdict_table,
        verdict_table,
    )
    from windshear.study.fingerprint import model_fingerprint

    conclusions = {"747-100": _stored("conclusions", "conclusions.json"),
                   "CV-880M": _stored("airliners", "cv880m", "conclusions.json"),
                   "C-5A": _stored("airliners", "c5a", "conclusions.json")}
    studies = {"747-100": _stored("paper", "studies.json"),
               "CV-880M": _stored("airliners", "cv880m", "studies.json"),
               "C-5A": _stored("airliners", "c5a", "studies.json")}
    page = (Path(__file__).resolve().parents[1] / "docs" / "airliners.md").read_text()
    for table in (verdict_table(conclusions), part_verdict_table(conclusions),
                  beyond_data_table(studies)):
        assert table in page
    assert all(c["model_fingerprint"] == model_fingerprint() for c in conclusions.values())
    assert all(c["seeds"] == conclusions["747-100"]["seeds"] for c in conclusions.values())
    text = " ".join(page.split())
    pitch = [_pooled_crash(s, "pitch") for s in studies.values()]
    altitude = [_pooled_crash(s, "altitude", 50.0) for s in studies.values()]
    assert (f"it crashes in {pitch[0]:.3f} of the escapes with the pilot, against {pitch[1]:.3f} "
            f"for the CV-880M and {pitch[2]:.3f} for the C-5A, while altitude guidance at 50 m "
            f"crashes in {altitude[0]:.3f}, {altitude[1]:.3f} and {altitude[2]:.3f}") in text
    part = next(p for c in conclusions["747-100"]["conclusions"] if c["id"] == "a"
                for p in c["pooled"]["parts"] if "than pitch" in p["description"])
    verdicts = {cell["h_c_m"]: cell["verdict"] for cell in part["cells"]}
    assert [h for h, v in verdicts.items() if v == "holds"] == [10.0, 20.0]
    assert [h for h, v in verdicts.items() if v == "contradicted"] == [40.0, 50.0, 60.0, 70.0,
                                                                       80.0]
    # (f): the 747's and the C-5A's cells contradicted at 80-100 m, the CV-880M's split
    stall = {label: [cell["verdict"] for c in data["conclusions"] if c["id"] == "f"
                     for p in c["pooled"]["parts"] if "than dive" in p["description"]
                     for cell in p["cells"]] for label, data in conclusions.items()}
    assert stall["747-100"] == stall["C-5A"] == ["contradicted"] * 3
    assert stall["CV-880M"] == ["inconclusive", "inconclusive", "holds"]
    assert "(inconclusive at 80 and 90 m, holding at 100 m)" in text


def test_the_results_page_says_which_verdicts_are_the_747s():
    from pathlib import Path

    from windshear.analyses.airliner_tables import verdict_rows

    rows = verdict_rows({"747-100": _stored("conclusions", "conclusions.json"),
                         "CV-880M": _stored("airliners", "cv880m", "conclusions.json"),
                         "C-5A": _stored("airliners", "c5a", "conclusions.json")})
    changed = [r["id"] for r in rows if r["changes"]]
    assert changed == ["a"]
    assert rows[0]["verdicts"] == {"747-100": "partly", "CV-880M": "reproduced",
                                   "C-5A": "reproduced"}
    page = " ".join((Path(__file__).resolve().parents[1] / "docs" / "results.md").read_text()
                    .split())
    assert "(a) is *reproduced*" in page and "the other verdicts are the 747's" in page
    readme = " ".join((Path(__file__).resolve().parents[1] / "README.md").read_text().split())
    assert ("conclusion (a) is *reproduced* (on the 747 only *partly*); every other verdict is "
            "the 747's") in readme


def test_the_thrust_lapse_section_is_the_stored_variant():
    from pathlib import Path

    import numpy as np

    from windshear.analyses.airliner_tables import (
        part_verdict_table,
        pooled_crash_table,
        verdict_rows,
        verdict_table,
    )
    from windshear.study.config import load_config
    from windshear.symbolic.atmosphere import speed_of_sound_m_s

    root = Path(__file__).resolve().parents[1]
    conclusions = {"747-100": _stored("conclusions", "conclusions.json"),
                   "747-100, Mattingly's lapse": _stored("thrust_lapse", "conclusions.json")}
    studies = {"747-100": _stored("paper", "studies.json"),
               "747-100, Mattingly's lapse": _stored("thrust_lapse", "studies.json")}
    page = (root / "docs" / "airliners.md").read_text()
    cases = (("pitch", None), ("dive", 10.0), ("dive", 40.0), ("altitude", 10.0),
             ("altitude", 50.0), ("altitude", 100.0))
    table = pooled_crash_table(studies, cases)
    for text in (verdict_table(conclusions), part_verdict_table(conclusions), table):
        assert text in page
    assert not any(row["changes"] for row in verdict_rows(conclusions))
    homogeneity = [float(cell.split("p = ")[1]) for row in table.splitlines()[2:]
                   for cell in row.strip("| ").split(" | ")[1:]]
    assert min(homogeneity) > 0.05 / len(homogeneity)
    variant = load_config(root / "examples" / "thrust_lapse_mattingly.toml").airframe
    base = load_config(root / "examples" / "paper.toml").airframe
    mach = 75.0 / float(speed_of_sound_m_s(0.0))
    thrust = [np.interp(mach, a.max_thrust_mach, a.max_thrust_fraction) for a in (base, variant)]
    assert round(100 * (1 - thrust[1] / thrust[0])) == 15 and round(mach, 2) == 0.22
    assert "removes 15 % of the escape thrust at the approach's Mach 0.22" in " ".join(page.split())


@pytest.mark.parametrize("name", ["cv880m", "c5a"])
def test_the_airliners_design_problem_is_the_747s(name):
    from pathlib import Path

    from windshear.base.toml_file import read_toml
    from windshear.study.config import load_config

    examples = Path(__file__).parent.parent / "examples"
    design, base = (read_toml(path, ValueError, "configuration") for path in
                    (examples / "airliners" / f"design_{name}.toml", examples / "design.toml"))
    airliner = read_toml(examples / "airliners" / f"{name}.toml", ValueError, "configuration")
    assert {k: v for k, v in design.items() if k not in ("airframe", "simulation")} == base
    assert design["airframe"] == airliner["airframe"]
    assert design["simulation"] == airliner["simulation"]
    config = load_config(examples / "airliners" / f"design_{name}.toml")
    assert config.design["strategy"] == "pitch" and config.airframe == load_airframe(name)


def test_the_airliners_pitch_target_sweeps_differ_only_in_the_airliner():
    from pathlib import Path

    from windshear.base.toml_file import read_toml

    folder = Path(__file__).parent.parent / "examples" / "airliners"
    sweeps = {name: read_toml(folder / f"pitch_target_sweep_{name}.toml", ValueError, "sweep")
              for name in ("b747", "cv880m", "c5a")}
    for name in AIRLINERS:
        airliner = read_toml(folder / f"{name}.toml", ValueError, "configuration")
        assert sweeps[name].pop("airframe") == airliner["airframe"]
        assert sweeps[name].pop("simulation") == airliner["simulation"]
        assert sweeps[name] == sweeps["b747"]


def test_the_design_section_is_the_stored_designs_of_todays_model():
    import json
    from pathlib import Path

    from windshear.analyses.design_transfer import tied_best, transfer_table
    from windshear.study.fingerprint import model_fingerprint

    data = Path(__file__).parent.parent / "docs" / "data"
    designs = {label: json.loads(path.read_text()) for label, path in (
        ("747-100", data / "design" / "design_seed1009.json"),
        ("CV-880M", data / "airliners" / "design" / "cv880m_seed1009_design.json"),
        ("C-5A", data / "airliners" / "design" / "c5a_seed1009_design.json"))}
    page = (data.parent / "airliners.md").read_text()
    assert transfer_table({k: (d, None) for k, d in designs.items()}) in page
    assert all(d["model_fingerprint"] == model_fingerprint() for d in designs.values())
    assert all(d["seed"] == 1009 and d["out_of_sample"]["seed"] == 10007 for d in designs.values())
    # the sentences: one design for all three, the lowest pitch target tried, better than 15 deg
    chosen = [d["design"] for d in designs.values()]
    assert chosen[0] == chosen[1] == chosen[2]
    lowest = min(e["values"]["escape_pitch_deg"] for d in designs.values()
                 for e in d["evaluations"])
    assert chosen[0]["escape_pitch_deg"] == lowest
    text = " ".join(page.split())
    gain = [f"{-d['out_of_sample']['vs']['pitch']['difference']:.3f}" for d in designs.values()]
    gains = f"{gain[0]}, {gain[1]} and {gain[2]}"
    assert f"on every airliner**, by {gains} in P(crash) out of sample" in text
    assert all(d["out_of_sample"]["vs"]["pitch"]["ci"][1] < 0 for d in designs.values())
    ties = tied_best(designs["CV-880M"])
    assert (f"{ties['count']} of the {ties['budget']} candidates crash in none of the "
            f"{designs['CV-880M']['in_sample']['design']['n']} in-sample escapes, with pitch "
            f"targets of {ties['low']:.1f}-{ties['high']:.1f} deg") in text and ties["objective"] == 0


PART_A = "altitude guidance crashes more often than pitch guidance"
POST_STALL = {"base": "747-100 (base)", "flat_plate_2d": "CD_max 1.98",
              "blend_2deg": "2 deg blend", "lift_drop": "lift drop 0.25"}
PAPER_SEEDS = [555, 1618033, 2718281, 1414213, 4669201]


def test_the_post_stall_section_is_the_stored_variants_of_todays_model():
    from pathlib import Path

    from windshear.analyses.airliner_tables import (
        beyond_data_table,
        part_table,
        part_verdict_table,
        pooled_crash_table,
        verdict_rows,
        verdict_table,
    )
    from windshear.analyses.variant_digest import (
        against_base_table,
        against_reference_table,
        pooled_against_base,
        variant_studies,
    )
    from windshear.study.fingerprint import model_fingerprint

    digests = _stored("post_stall", "robustness.json")["seeds"]
    conclusions = {label: _stored("post_stall", name, "conclusions.json")
                   for name, label in POST_STALL.items()}
    studies = {label: variant_studies(digests, name) for name, label in POST_STALL.items()}
    against = [_stored("post_stall", "against_blend", f"seed_{s}_vs_blend_2deg.json")
               for s in PAPER_SEEDS]
    page = (Path(__file__).resolve().parents[1] / "docs" / "airliners.md").read_text()
    cases = (("pitch", None), ("dive", 40.0), ("altitude", 50.0), ("altitude", 80.0),
             ("altitude", 100.0))
    crash = pooled_crash_table(studies, cases)
    for table in (verdict_table(conclusions), beyond_data_table(studies), crash,
                  part_table(conclusions, "a", PART_A),
                  against_base_table(digests, list(POST_STALL.items())[1:], cases),
                  against_reference_table(against, [("lift_drop", "lift drop 0.25")],
                                          "2 deg blend")):
        assert table in page
    # the seeds' homogeneity: smallest at altitude guidance 50 m in every model, none
    # significant after Bonferroni over the table's cells
    rows = [row.strip("| ").split(" | ") for row in crash.splitlines()[2:]]
    pvalues = [[float(cell.split("p = ")[1]) for cell in row[1:]] for row in rows]
    cells = sum(len(row) for row in pvalues)
    assert all(min(column) == pvalues[2][k] for k, column in enumerate(zip(*pvalues)))
    assert rows[2][0] == "altitude 50 m" and min(map(min, pvalues)) > 0.05 / cells == 0.05 / 20
    fingerprints = {d["model_fingerprint"] for d in digests + against} | {
        c["model_fingerprint"] for c in conclusions.values()}
    assert fingerprints == {model_fingerprint()}
    assert [d["seed"] for d in digests] == [a["seed"] for a in against] == PAPER_SEEDS
    assert all(c["seeds"] == PAPER_SEEDS for c in conclusions.values())
    # no verdict changes, not even a part's
    assert not any(row["changes"] for row in verdict_rows(conclusions))
    assert len(part_verdict_table(conclusions).splitlines()) == 2
    # the base is the paper study, case for case
    paper = {s["seed"]: s for s in _stored("paper", "studies.json")}
    for digest in digests:
        flown = {(c["strategy"], c["h_c_m"], c["pilot"]): (c["crashes"], c["n"])
                 for c in paper[digest["seed"]]["cases"]}
        assert {(c["strategy"], c["h_c_m"], c["pilot"]): (c["crashes"], c["n"])
                for c in digest["variants"]["base"]["cases"]} == flown
    text = " ".join(page.split())
    with_pilot = [(c["strategy"], c["h_c_m"]) for c in digests[0]["variants"]["base"]["cases"]
                  if c["pilot"]]

    def extreme(variant, pick):
        differences = {case: pooled_against_base(digests, variant, *case)["difference"]
                       for case in with_pilot}
        case = pick(differences, key=differences.get)
        return differences[case], case[1]

    flat, flat_at = extreme("flat_plate_2d", min)
    blend, blend_at = extreme("blend_2deg", max)
    assert (f"CD_max 1.98 lowers P(crash) by at most {-flat:.3f} (altitude guidance at "
            f"{flat_at:g} m) and the 2 deg blend raises it by at most {blend:.3f} (at "
            f"{blend_at:g} m)") in text

    def drop(row):
        from windshear.montecarlo.pairing import pooled_paired

        return pooled_paired([a["variant_minus_base"]["lift_drop"][row]
                              for a in against])["difference"]

    assert (f"rises by {drop('altitude 80 m, with pilot'):.3f} at 80 m and "
            f"{drop('altitude 100 m, with pilot'):.3f} at 100 m over the 2 deg blend, without "
            f"the pilot by {drop('altitude 80 m, without pilot'):.3f} and "
            f"{drop('altitude 100 m, without pilot'):.3f}; pitch guidance's by "
            f"{drop('pitch, with pilot'):.3f}") in text
    beyond = {pilot: [c for s in studies["747-100 (base)"] for c in s["cases"]
                      if c["strategy"] == "altitude" and c["pilot"] == pilot]
              for pilot in (True, False)}
    share = {pilot: sum(c["n_beyond_aero_data"] for c in cs) / sum(c["n"] for c in cs)
             for pilot, cs in beyond.items()}
    assert (f"altitude guidance leaves the data in {share[True]:.3f} of its escapes, the "
            f"controller's alone in {share[False]:.3f}") in text
    cells = {label: {cell["h_c_m"]: cell["verdict"] for c in data["conclusions"]
                     if c["id"] == "a" for p in c["pooled"]["parts"]
                     if p["description"] == PART_A for cell in p["cells"]}
             for label, data in conclusions.items()}
    dropped, base = cells["lift drop 0.25"], cells["747-100 (base)"]
    assert [h for h, v in dropped.items() if v == "holds"] == [10.0, 80.0, 90.0, 100.0]
    assert [h for h, v in dropped.items() if v == "contradicted"] == [30.0, 40.0, 50.0, 60.0]
    assert (base[80.0], base[90.0], base[100.0]) == ("contradicted", "inconclusive",
                                                     "inconclusive")


def test_the_readme_says_what_the_post_stall_variants_found():
    from pathlib import Path

    from windshear.analyses.airliner_tables import verdict_rows

    conclusions = {name: _stored("post_stall", name, "conclusions.json") for name in POST_STALL}
    assert not any(row["changes"] for row in verdict_rows(conclusions))
    cells = {name: {cell["h_c_m"]: cell["verdict"] for c in data["conclusions"] if c["id"] == "a"
                    for p in c["pooled"]["parts"] if p["description"] == PART_A
                    for cell in p["cells"]} for name, data in conclusions.items()}
    moved = [h for h in cells["base"] if cells["lift_drop"][h] != cells["base"][h]]
    assert {80.0, 90.0, 100.0} <= set(moved)
    readme = " ".join((Path(__file__).resolve().parents[1] / "README.md").read_text().split())
    assert ("no verdict changes; the lift loss moves (a)'s cells at 80-100 m") in readme
    results = " ".join((Path(__file__).resolve().parents[1] / "docs" / "results.md").read_text()
                       .split())
    assert "Under three other post-stall models no verdict changes" in results


SWEEP_AIRLINERS = {"b747": ("747-100", 10.0), "cv880m": ("CV-880M", 10.0), "c5a": ("C-5A", 7.5)}


def test_the_pitch_target_sweeps_on_the_page_are_the_stored_sweeps_of_todays_model():
    from pathlib import Path

    from windshear.analyses.variant_digest import (
        against_own_reference_table,
        sweep_point_name,
        sweep_table,
        variant_studies,
    )
    from windshear.montecarlo.pairing import pooled_paired
    from windshear.study.fingerprint import model_fingerprint

    sweeps = {label: _stored("airliners", "pitch_target", f"{name}.json")["seeds"]
              for name, (label, _) in SWEEP_AIRLINERS.items()}
    folder = Path(__file__).resolve().parents[1] / "docs" / "data" / "airliners" / "pitch_target"
    against = {label: [_stored("airliners", "pitch_target", f"{name}_against_{best:g}", p.name)
                       for p in sorted((folder / f"{name}_against_{best:g}").glob("seed_*.json"))]
               for name, (label, best) in SWEEP_AIRLINERS.items()}
    page = (Path(__file__).resolve().parents[1] / "docs" / "airliners.md").read_text()
    assert sweep_table(sweeps, "pitch", None) in page
    assert against_own_reference_table(against, "pitch, with pilot", "escape_pitch_deg",
                                       [5.0, 7.5, 10.0, 12.5, 15.0]) in page
    records = [s for seeds in list(sweeps.values()) + list(against.values()) for s in seeds]
    assert {r["model_fingerprint"] for r in records} == {model_fingerprint()}
    assert all(sorted(s["seed"] for s in seeds) == sorted(PAPER_SEEDS)
               for seeds in list(sweeps.values()) + list(against.values()))
    for label, best in SWEEP_AIRLINERS.values():
        seeds = sweeps[label]
        axis_values = seeds[0]["axes"]["escape_pitch_deg"]

        def crash(value, seeds=seeds):
            point = sweep_point_name({"escape_pitch_deg": value})
            point = point if point in seeds[0]["variants"] else "base"
            cases = [c for s in variant_studies(seeds, point) for c in s["cases"]]
            return sum(c["crashes"] for c in cases) / sum(c["n"] for c in cases)

        # the reference is the grid's lowest P(crash), and every other point is worse, paired
        assert min(axis_values, key=crash) == best, label
        for value in axis_values:
            if value == best:
                continue
            pooled = pooled_paired([s["variant_minus_base"][sweep_point_name(
                {"escape_pitch_deg": value})]["pitch, with pilot"] for s in against[label]])
            assert pooled["ci"][0] > 0 and pooled["mcnemar_p"] < 0.05, (label, value)
    text = " ".join(page.split())
    assert ("The best target on the grid is 10 deg for the 747 and the CV-880M, 7.5 deg for the "
            "C-5A") in text
    # the designs' common pitch target lies between the grid's two optima
    designs = [_stored("airliners", "design", f"{name}_seed1009_design.json")["design"]
               for name in ("cv880m", "c5a")] + [_stored("design", "design_seed1009.json")
                                                 ["design"]]
    assert all(7.5 < d["escape_pitch_deg"] < 10.0 for d in designs)
    assert "The design's 8.1 deg lies between the two optima." in text

