"""The one-property swaps (windshear.analyses.airframe_swaps) and the counterfactual study of
examples/airliners/counterfactuals_747.toml: each variant has the donor's property, keeps the
base's others and, where the rule says so, the base's trim."""

import math
from pathlib import Path

import pytest

from windshear.analyses.airframe_swaps import (
    SWAPPED_PROPERTIES,
    property_swaps,
    property_table,
    property_values,
    static_margin,
    trim_angle_of_attack_rad,
)
from windshear.analyses.robustness import robustness_variants
from windshear.study.config import load_config
from windshear.symbolic.aircraft import Aircraft
from windshear.symbolic.airframe import airframe_with_overrides, load_airframe
from windshear.symbolic.trim import trim_glide_path

EXAMPLE = Path(__file__).parent.parent / "examples" / "airliners" / "counterfactuals_747.toml"
BASE_SPEED, DONOR_SPEED = 75.0, 68.88


@pytest.fixture(scope="module")
def swaps():
    return property_swaps(load_airframe("b747"), load_airframe("cv880m"), BASE_SPEED, DONOR_SPEED)


@pytest.fixture(scope="module")
def variants():
    config = load_config(EXAMPLE)
    return {name: (variant.airframe, variant.settings.approach_airspeed_m_s)
            for name, variant in robustness_variants(config)}


def _properties(airframe, speed):
    # by hand, not by property_values: the test of both
    return {"wing_loading": airframe.mass_kg * 9.80665 / airframe.wing_area_m2,
            "thrust_to_weight": airframe.engine_count * airframe.static_thrust_per_engine_n
            / (airframe.mass_kg * 9.80665),
            "pitch_stiffness": -airframe.pitch_alpha / airframe.lift_alpha,
            "lift_slope": airframe.lift_alpha,
            "inertia": math.sqrt(airframe.iyy_kg_m2 / airframe.mass_kg) / airframe.chord_m,
            "approach_speed": speed / airframe.stall_speed_m_s()}


def test_the_property_values_are_the_hand_computed_ones(variants):
    for name, pair in variants.items():
        assert property_values(*pair) == pytest.approx(_properties(*pair), rel=1e-12), name
    table = property_table({"747": variants["base"]})
    assert "| static margin -Cm_alpha / CL_alpha | chords | 0.252 |" in table


def _check_declared(config, swaps):
    for name in config.robustness:
        tables = swaps[name]
        declared = config.robustness[name]
        assert set(declared) == set(tables), name
        for table, fields in tables.items():
            assert set(declared[table]) == set(fields), (name, table)
            for key, value in fields.items():
                assert declared[table][key] == pytest.approx(value, rel=1e-6, abs=1e-8), (name, key)


def test_the_examples_hold_the_rules_numbers(swaps):
    config = load_config(EXAMPLE)
    assert list(config.robustness) == list(SWAPPED_PROPERTIES)
    _check_declared(config, swaps)
    alone = load_config(EXAMPLE.with_name("counterfactuals_747_no_pilot.toml"))
    assert list(alone.robustness) == ["pitch_stiffness"] and alone.pilot_cases == (False,)
    _check_declared(alone, swaps)
    # the way back: the CV-880M with the 747's property, for the swaps that turned the verdict
    back = load_config(EXAMPLE.with_name("counterfactuals_cv880m.toml"))
    assert back.airframe == load_airframe("cv880m")
    assert back.settings.approach_airspeed_m_s == DONOR_SPEED
    _check_declared(back, property_swaps(load_airframe("cv880m"), load_airframe("b747"),
                                         DONOR_SPEED, BASE_SPEED))


def test_each_variant_has_the_donors_property_and_the_bases_others(variants):
    base = _properties(*variants["base"])
    donor = _properties(load_airframe("cv880m"), DONOR_SPEED)
    for name in SWAPPED_PROPERTIES:
        swapped = _properties(*variants[name])
        assert swapped[name] == pytest.approx(donor[name], rel=1e-5), name
        assert swapped[name] != pytest.approx(base[name], rel=1e-3), name
        for other in SWAPPED_PROPERTIES:
            if other != name:
                assert swapped[other] == pytest.approx(base[other], rel=1e-5), (name, other)


@pytest.mark.parametrize("name", ["thrust_to_weight", "pitch_stiffness", "lift_slope", "inertia"])
def test_the_swap_keeps_the_trim_angle_of_attack_and_elevator(variants, name):
    def trim(airframe, speed):
        return trim_glide_path(Aircraft(airframe), speed, math.radians(-3.0), 180.0)

    base, swapped = trim(*variants["base"]), trim(*variants[name])
    assert math.degrees(swapped.alpha_rad) == pytest.approx(math.degrees(base.alpha_rad), abs=1e-4)
    assert math.degrees(swapped.elevator_rad) == pytest.approx(math.degrees(base.elevator_rad),
                                                               abs=1e-4)


def test_the_lift_slope_swap_keeps_the_stall(variants):
    base, swapped = variants["base"][0], variants["lift_slope"][0]
    assert swapped.lift_max == pytest.approx(base.lift_max, rel=1e-6)
    assert (swapped.alpha_stall_rad - swapped.alpha_star_rad) == pytest.approx(
        base.alpha_stall_rad - base.alpha_star_rad, rel=1e-9)
    assert swapped.alpha_stall_rad > base.alpha_stall_rad  # a shallower slope stalls later


def test_a_donor_equal_to_the_base_changes_nothing():
    base = load_airframe("b747")
    for name, tables in property_swaps(base, base, BASE_SPEED, BASE_SPEED).items():
        changed = airframe_with_overrides(tables.get("airframe", {}), "b747")
        speed = tables.get("simulation", {}).get("approach_airspeed_m_s", BASE_SPEED)
        assert speed == pytest.approx(BASE_SPEED, rel=1e-12), name
        for field in ("mass_kg", "iyy_kg_m2", "static_thrust_per_engine_n", "pitch_alpha",
                      "pitch_0", "lift_alpha", "lift_0", "alpha_star_rad", "alpha_stall_rad"):
            assert getattr(changed, field) == pytest.approx(getattr(base, field), rel=1e-9,
                                                            abs=1e-12), (name, field)


def test_the_trim_angle_of_attack_is_the_trims():
    base = load_airframe("b747")
    trim = trim_glide_path(Aircraft(base), BASE_SPEED, math.radians(-3.0), 180.0)
    assert trim_angle_of_attack_rad(base, BASE_SPEED) == trim.alpha_rad


DATA = Path(__file__).parent.parent / "docs" / "data" / "airliners"
VARIANT_LABELS = {"base": "747-100 (base)", "wing_loading": "CV-880M's wing loading",
                  "thrust_to_weight": "CV-880M's T/W", "pitch_stiffness": "CV-880M's static margin",
                  "lift_slope": "CV-880M's lift slope", "inertia": "CV-880M's radii of gyration",
                  "approach_speed": "CV-880M's approach over stall speed"}
PART = "altitude guidance crashes more often than pitch guidance"


def _json(*parts):
    import json

    return json.loads(DATA.joinpath(*parts).read_text())


def _cells(conclusions):
    (part,) = [p for c in conclusions["conclusions"] if c["id"] == "a"
               for p in c["pooled"]["parts"] if p["description"] == PART]
    return {cell["h_c_m"]: cell["verdict"] for cell in part["cells"]}


def test_the_counterfactual_section_is_the_stored_data_of_todays_model():
    from windshear.analyses.airliner_tables import part_table
    from windshear.analyses.variant_digest import against_base_table, pooled_against_base
    from windshear.study.fingerprint import model_fingerprint

    digests = _json("counterfactuals", "robustness.json")["seeds"]
    conclusions = {label: _json("counterfactuals", name, "conclusions.json")
                   for name, label in VARIANT_LABELS.items()}
    page = (DATA.parents[1] / "airliners.md").read_text()
    assert property_table({"747-100": (load_airframe("b747"), 75.0),
                           "CV-880M": (load_airframe("cv880m"), 68.88),
                           "C-5A": (load_airframe("c5a"), 74.98)}) in page
    assert part_table(conclusions, "a", PART) in page
    cases = (("pitch", None), ("altitude", 40.0), ("altitude", 60.0), ("altitude", 80.0))
    assert against_base_table(digests, list(VARIANT_LABELS.items())[1:], cases) in page
    assert all(d["model_fingerprint"] == model_fingerprint() for d in digests)
    assert [d["seed"] for d in digests] == [555, 1618033, 2718281, 1414213, 4669201]
    assert all(c["model_fingerprint"] == model_fingerprint() for c in conclusions.values())
    # the sentences: the static margin turns every cell, T/W removes every contradiction
    verdicts = {name: _cells(c) for name, c in zip(VARIANT_LABELS, conclusions.values())}
    assert set(verdicts["pitch_stiffness"].values()) == {"holds"}
    assert "contradicted" not in verdicts["thrust_to_weight"].values()
    assert verdicts["approach_speed"] == verdicts["base"]
    text = " ".join(page.split())

    def difference(name, strategy, h_c):
        return pooled_against_base(digests, name, strategy, h_c)["difference"]

    stiff = [difference("pitch_stiffness", "altitude", h) for h in (40.0, 50.0, 60.0, 70.0, 80.0)]
    assert (f"it crashes {min(stiff):.3f}-{max(stiff):.3f} more often at 40-80 m, the pitch "
            f"guidance {-difference('pitch_stiffness', 'pitch', None):.3f} less") in text
    thrust = [-difference("thrust_to_weight", "altitude", h) for h in (40.0, 50.0, 60.0, 70.0, 80.0)]
    assert (f"({-difference('thrust_to_weight', 'pitch', None):.3f} fewer crashes, against "
            f"{min(thrust):.3f}-{max(thrust):.3f} for altitude guidance at 40-80 m)") in text
    margins = [static_margin(load_airframe(name)) for name in ("cv880m", "b747")]
    results = " ".join((DATA.parents[1] / "results.md").read_text().split())
    assert (f"the 747 given the CV-880M's static margin ({margins[0]:.3f} chords instead of "
            f"{margins[1]:.3f}), and nothing else, reproduces (a)'s order at every commanded "
            f"altitude") in results
    smallest = min(pooled_against_base(digests, name, s, h)["heterogeneity"]["p"]
                   for name in list(VARIANT_LABELS)[1:] for s, h in cases)
    assert smallest > 0.05 / 24 and f"the smallest, {smallest:.2g} at 60 m" in text


def test_the_counterfactual_base_is_the_paper_study_case_for_case():
    paper = {s["seed"]: s for s in _json("..", "paper", "studies.json")}
    for digest in _json("counterfactuals", "robustness.json")["seeds"]:
        flown = {(c["strategy"], c["h_c_m"], c["pilot"]): (c["crashes"], c["n"])
                 for c in paper[digest["seed"]]["cases"]}
        base = digest["variants"]["base"]["cases"]
        assert len(base) == 11
        for case in base:
            assert (case["crashes"], case["n"]) == flown[(case["strategy"], case["h_c_m"],
                                                          case["pilot"])]


def test_the_way_back_is_the_stored_data():
    from windshear.analyses.airliner_tables import part_table, pooled_crash_table
    from windshear.analyses.variant_digest import variant_studies
    from windshear.study.fingerprint import model_fingerprint

    labels = {"base": "CV-880M (base)", "thrust_to_weight": "747's T/W",
              "pitch_stiffness": "747's static margin"}
    digests = _json("counterfactuals_cv880m", "robustness.json")["seeds"]
    conclusions = {label: _json("counterfactuals_cv880m", name, "conclusions.json")
                   for name, label in labels.items()}
    studies = {label: variant_studies(digests, name) for name, label in labels.items()}
    page = (DATA.parents[1] / "airliners.md").read_text()
    assert part_table(conclusions, "a", PART) in page
    assert pooled_crash_table(studies, (("pitch", None), ("altitude", 40.0), ("altitude", 60.0),
                                        ("altitude", 80.0))) in page
    assert all(d["model_fingerprint"] == model_fingerprint() for d in digests)
    verdicts = {name: _cells(c) for name, c in zip(labels, conclusions.values())}
    assert set(verdicts["base"].values()) == set(verdicts["thrust_to_weight"].values()) == {"holds"}
    contradicted = [h for h, v in verdicts["pitch_stiffness"].items() if v == "contradicted"]
    assert contradicted == [30.0, 40.0, 50.0, 60.0, 70.0, 80.0, 90.0]

    def crash(name, strategy, h_c):
        cases = [c for s in studies[labels[name]] for c in s["cases"]
                 if c["strategy"] == strategy and c["h_c_m"] == h_c]
        return sum(c["crashes"] for c in cases) / sum(c["n"] for c in cases)

    soft = [crash("pitch_stiffness", "altitude", h) for h in (40.0, 50.0, 60.0, 70.0, 80.0)]
    text = " ".join(page.split())
    assert (f"(P(crash) {min(soft):.3f}-{max(soft):.3f} at 40-80 m against "
            f"{crash('pitch_stiffness', 'pitch', None):.3f} for its pitch guidance) and (a)'s part "
            f"is contradicted at 30-90 m") in text
    # the base is the CV-880M's paper study, case for case
    flown = {s["seed"]: {(c["strategy"], c["h_c_m"], c["pilot"]): (c["crashes"], c["n"])
                         for c in s["cases"]} for s in _json("cv880m", "studies.json")}
    for digest in digests:
        for case in digest["variants"]["base"]["cases"]:
            key = (case["strategy"], case["h_c_m"], case["pilot"])
            assert (case["crashes"], case["n"]) == flown[digest["seed"]][key]


def test_the_static_margin_acts_through_the_pilot():
    from windshear.analyses.variant_digest import against_base_table, pooled_against_base
    from windshear.study.fingerprint import model_fingerprint

    alone = _json("counterfactuals_no_pilot", "robustness.json")["seeds"]
    flown = _json("counterfactuals", "robustness.json")["seeds"]
    page = (DATA.parents[1] / "airliners.md").read_text()
    cases = (("pitch", None), ("altitude", 40.0), ("altitude", 60.0), ("altitude", 80.0))
    assert against_base_table(alone, [("pitch_stiffness", "CV-880M's static margin, no pilot")],
                              cases, pilot=False) in page
    assert {d["model_fingerprint"] for d in alone} == {model_fingerprint()}
    assert [d["seed"] for d in alone] == [d["seed"] for d in flown]
    # the base is the paper study without the pilot, case for case
    paper = {s["seed"]: s for s in _json("..", "paper", "studies.json")}
    for digest in alone:
        counts = {(c["strategy"], c["h_c_m"]): (c["crashes"], c["n"])
                  for c in paper[digest["seed"]]["cases"] if not c["pilot"]}
        for case in digest["variants"]["base"]["cases"]:
            assert not case["pilot"]
            assert (case["crashes"], case["n"]) == counts[(case["strategy"], case["h_c_m"])]
    heights = (40.0, 50.0, 60.0, 70.0, 80.0)
    without = [pooled_against_base(alone, "pitch_stiffness", "altitude", h, pilot=False)
               for h in heights]
    with_pilot = [pooled_against_base(flown, "pitch_stiffness", "altitude", h)["difference"]
                  for h in heights]
    decided = [h for h, p in zip(heights, without)
               if (p["ci"][0] > 0 or p["ci"][1] < 0) and p["mcnemar_p"] < 0.05]
    assert decided == [50.0] and without[1]["difference"] < 0
    low, high = sorted(p["difference"] for p in without)[::len(without) - 1]
    pitch = [pooled_against_base(d, "pitch_stiffness", "pitch", None, pilot=p)["difference"]
             for d, p in ((alone, False), (flown, True))]
    text = " ".join(page.split())
    assert (f"at 40-80 m by {high:.3f} to {low:.3f}, decided by the rule above (interval and "
            f"exact McNemar test) only at 50 m and there in the other direction, against "
            f"+{min(with_pilot):.3f} to +{max(with_pilot):.3f} with the pilot; pitch guidance's "
            f"falls by {-pitch[0]:.3f} either way") in text
    assert round(pitch[0], 3) == round(pitch[1], 3)
    results = " ".join((DATA.parents[1] / "results.md").read_text().split())
    assert max(abs(p["difference"]) for p in without) < 0.005
    assert ("without the pilot model the same swap leaves altitude guidance's P(crash) within "
            "0.005 of the 747's at 40-80 m") in results
